/*
 * cablefk.learn._fastfk: the compiled FK query (feature map + fused LoLiMoT), one sample or a batch.
 *
 * Python builds a Kernel from the arrays of cablefk.lolimot.FusedLoLiMoT and
 * cablefk.features.Trilateration (see cablefk.kernel); this file holds no model or robot
 * constant. Per sample, with f = features(L) (mode 0: L, 1: trilateration, 2: [tri, L]):
 *
 *   log mu_k = sum_i negs[i,k] (f_i - centre[i,k])^2            (negs = -1 / (2 sigma_ik^2))
 *   y_j      = sum_{k in j} exp(log mu_k - max_j) (W[0,k] + sum_i W[i+1,k] f_i)
 *              / sum_{k in j} exp(log mu_k - max_j)
 *
 * Subtracting each output's largest log-validity before exp keeps the normalisation exact
 * far outside the data too (no 0/0 from underflow). Each output's neurons are padded to a
 * multiple of 8 with neurons of log-validity -1e300 (weight exactly 0), so that every loop
 * runs on whole 4-double vectors (GCC vector extensions: AVX2 where the CPU has it, two SSE2
 * halves elsewhere); exp is fexp4 below (Taylor series after range reduction, ~1 ulp).
 * Non-finite features raise ValueError; the batch releases the GIL so that Python threads
 * can share rows.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_2_0_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
/* One build runs on any x86-64; the AVX2/FMA clone is picked at load time where it exists. */
#define CABLEFK_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define CABLEFK_CLONES
#endif

#define LANES 4
#define BLOCK (2 * LANES) /* neurons per step; each output is padded to a multiple */
#define STACK_NEURONS 1024
#define MAX_IN 64 /* cable lengths per sample; features are at most MAX_IN + 3 */
#define PAD_LOGMU (-1e300)

typedef double v4d __attribute__((vector_size(32)));
typedef int64_t v4i __attribute__((vector_size(32)));

typedef struct {
    PyObject_HEAD
    int mode;       /* 0 lengths, 1 trilateration, 2 trilateration + lengths */
    int n_in;       /* cable lengths per sample */
    int p;          /* features per sample */
    int n_out;      /* outputs (one LoLiMoT each) */
    int K;          /* real neurons of all outputs */
    int Kp;         /* neurons after padding each output to a multiple of BLOCK */
    double *tri;    /* (4, n_in) A4, then b(3), d(3), r0, g(3) */
    int *offset;    /* (n_out + 1,) first padded neuron of each output */
    double *bias;   /* (Kp,) 0 for real neurons, PAD_LOGMU for padding */
    double *centre; /* (p, Kp) */
    double *negs;   /* (p, Kp) */
    double *W;      /* (p + 1, Kp): intercept row, then one slope row per feature */
    char name[32];  /* the input's name in error messages */
    int positive;   /* 1: refuse inputs that are not > 0 (cable lengths; status -3) */
} Kernel;

static inline v4d load4(const double *a)
{
    v4d v;
    memcpy(&v, a, sizeof v);
    return v;
}

static inline v4d splat(double x) { return (v4d){x, x, x, x}; }

static inline v4d select4(v4i mask, v4d yes, v4d no)
{
    return (v4d)(((v4i)yes & mask) | ((v4i)no & ~mask));
}

/* exp(x) for x <= 0 lane-wise; exactly 0 below -700 (beside the largest term, 1, such
 * weights are negligible, and products of tiny weights would be subnormal, ~100 cycles
 * each on x86). */
static inline v4d fexp4(v4d x)
{
    const double magic = 6755399441055744.0; /* 1.5 * 2^52: adding it rounds to an integer */
    const v4i tiny = x < splat(-700.0);
    x = select4(tiny, splat(-700.0), x);
    v4d kd = x * 1.4426950408889634 + magic;
    v4d n = kd - magic;
    v4d r = (x - n * 0.6931471803691238) - n * 1.9082149292705877e-10; /* |r| <= ln2 / 2 */
    v4d s = splat(1.0 / 479001600.0); /* Taylor series to r^12: truncation < 2e-16 */
    s = s * r + 1.0 / 39916800.0;
    s = s * r + 1.0 / 3628800.0;
    s = s * r + 1.0 / 362880.0;
    s = s * r + 1.0 / 40320.0;
    s = s * r + 1.0 / 5040.0;
    s = s * r + 1.0 / 720.0;
    s = s * r + 1.0 / 120.0;
    s = s * r + 1.0 / 24.0;
    s = s * r + 1.0 / 6.0;
    s = s * r + 0.5;
    s = s * r + 1.0;
    s = s * r + 1.0;
    int64_t mbits;
    memcpy(&mbits, &magic, sizeof mbits);
    v4i ebits = ((v4i)kd - mbits + 1023) << 52; /* the integer n sits in kd's low bits */
    return (v4d)((v4i)(s * (v4d)ebits) & ~tiny);
}

static void features(const Kernel *k, const double *L, double *f)
{
    if (k->mode == 0) {
        memcpy(f, L, (size_t)k->n_in * sizeof(double));
        return;
    }
    const int n = k->n_in;
    const double *A = k->tri, *b = k->tri + 4 * n, *d = b + 3, *g = d + 4;
    const double r0 = d[3];
    double c[4] = {0.0, 0.0, 0.0, 0.0};
    for (int row = 0; row < 4; row++)
        for (int i = 0; i < n; i++)
            c[row] += A[row * n + i] * (L[i] * L[i]);
    double r2 = c[3] + r0;
    for (int a = 0; a < 3; a++) {
        c[a] += b[a];
        r2 -= (c[a] - d[a]) * (c[a] - d[a]);
    }
    double r = r2 > 0.0 ? sqrt(r2) : 0.0;
    for (int a = 0; a < 3; a++)
        f[a] = c[a] - r * g[a];
    if (k->mode == 2)
        memcpy(f + 3, L, (size_t)n * sizeof(double));
}

/* Outputs of one sample. buf: 3 Kp doubles of scratch. Returns 0; -1 for non-finite input;
 * -2 when every validity of an output overflows (input absurdly far from the data); -3 for an
 * input that is not > 0 when the kernel was built with positive=1 (one compare per length). */
CABLEFK_CLONES
static int eval_one(const Kernel *k, const double *L, double *out, double *buf)
{
    double f[MAX_IN + 3];
    const int p = k->p, Kp = k->Kp;
    if (k->positive)
        for (int i = 0; i < k->n_in; i++)
            if (!(L[i] > 0.0)) /* also false for NaN, which -1 names below */
                return isnan(L[i]) ? -1 : -3;
    features(k, L, f);
    for (int i = 0; i < p; i++)
        if (!isfinite(f[i]))
            return -1;
    double *logmu = buf, *y = buf + Kp, *shift = buf + 2 * Kp;
    for (int o = 0; o < k->n_out; o++) {
        const int a = k->offset[o], z = k->offset[o + 1];
        v4d top = splat(-INFINITY);
        /* Two vectors per step: independent FMA chains hide the latency of the sums. */
        for (int j = a; j < z; j += BLOCK) {
            v4d lm0 = load4(k->bias + j), lm1 = load4(k->bias + j + LANES);
            v4d y0 = load4(k->W + j), y1 = load4(k->W + j + LANES);
            for (int i = 0; i < p; i++) {
                const size_t at = (size_t)i * Kp + j;
                const v4d fi = splat(f[i]);
                const v4d d0 = fi - load4(k->centre + at), d1 = fi - load4(k->centre + at + LANES);
                lm0 += load4(k->negs + at) * d0 * d0;
                lm1 += load4(k->negs + at + LANES) * d1 * d1;
                y0 += load4(k->W + at + Kp) * fi;
                y1 += load4(k->W + at + Kp + LANES) * fi;
            }
            memcpy(logmu + j, &lm0, sizeof lm0);
            memcpy(logmu + j + LANES, &lm1, sizeof lm1);
            memcpy(y + j, &y0, sizeof y0);
            memcpy(y + j + LANES, &y1, sizeof y1);
            top = select4(lm0 > top, lm0, top);
            top = select4(lm1 > top, lm1, top);
        }
        double t = top[0];
        for (int l = 1; l < LANES; l++)
            t = top[l] > t ? top[l] : t;
        if (!(t > -INFINITY))
            return -2;
        for (int j = a; j < z; j++)
            shift[j] = t;
    }
    /* One flat loop over all neurons: no dependency between iterations, so the long exp
     * chains of consecutive vectors overlap. */
    for (int j = 0; j < Kp; j += LANES) {
        const v4d e = fexp4(load4(logmu + j) - load4(shift + j));
        memcpy(logmu + j, &e, sizeof e);
    }
    for (int o = 0; o < k->n_out; o++) {
        const int a = k->offset[o], z = k->offset[o + 1];
        v4d den0 = splat(0.0), num0 = splat(0.0), den1 = splat(0.0), num1 = splat(0.0);
        for (int j = a; j < z; j += BLOCK) {
            const v4d e0 = load4(logmu + j), e1 = load4(logmu + j + LANES);
            den0 += e0;
            den1 += e1;
            num0 += e0 * load4(y + j);
            num1 += e1 * load4(y + j + LANES);
        }
        const v4d den = den0 + den1, num = num0 + num1;
        out[o] = ((num[0] + num[1]) + (num[2] + num[3])) / ((den[0] + den[1]) + (den[2] + den[3]));
    }
    return 0;
}

/* ---------------------------------------------------------------- the Python type */
static void Kernel_dealloc(Kernel *self)
{
    PyMem_Free(self->tri);
    PyMem_Free(self->bias);
    PyMem_Free(self->offset);
    PyMem_Free(self->centre);
    PyMem_Free(self->negs);
    PyMem_Free(self->W);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* A C-contiguous float64 view (new reference) of obj with shape (rows, cols), rows < 0 for
 * 1-D; NULL with a Python error naming `name` otherwise. */
static PyArrayObject *as_array(PyObject *obj, const char *name, npy_intp rows, npy_intp cols)
{
    const int ndim = rows < 0 ? 1 : 2;
    PyArrayObject *arr = (PyArrayObject *)PyArray_FROMANY(obj, NPY_DOUBLE, ndim, ndim,
                                                         NPY_ARRAY_IN_ARRAY);
    if (arr == NULL)
        return NULL;
    npy_intp *dims = PyArray_DIMS(arr);
    if (dims[ndim - 1] != cols || (ndim == 2 && dims[0] != rows)) {
        PyErr_Format(PyExc_ValueError, "%s: expected shape (%zd, %zd)", name,
                     (Py_ssize_t)rows, (Py_ssize_t)cols);
        Py_DECREF(arr);
        return NULL;
    }
    return arr;
}

/* Copy (rows, K) neuron columns into (rows, Kp), each output's run of columns moved to its
 * padded offset; padding columns get `fill`. */
static double *pad_neurons(const Kernel *k, PyArrayObject *src, const int *real, npy_intp rows,
                           double fill)
{
    double *out = PyMem_Malloc((size_t)(rows * k->Kp) * sizeof(double));
    if (out == NULL) {
        PyErr_NoMemory();
        return NULL;
    }
    const double *s = PyArray_DATA(src);
    for (npy_intp r = 0; r < rows; r++) {
        double *row = out + r * k->Kp;
        for (int j = 0; j < k->Kp; j++)
            row[j] = fill;
        for (int o = 0; o < k->n_out; o++)
            memcpy(row + k->offset[o], s + r * k->K + real[o],
                   (size_t)(real[o + 1] - real[o]) * sizeof(double));
    }
    return out;
}

/* Neuron offsets (n_out + 1,) increasing from 0; sets n_out, K, Kp and the padded offsets. */
static int set_offsets(Kernel *self, PyObject *offset, int **real)
{
    PyArrayObject *off = (PyArrayObject *)PyArray_FROMANY(offset, NPY_INT, 1, 1,
                                                         NPY_ARRAY_IN_ARRAY);
    if (off == NULL)
        return -1;
    const int n_out = (int)PyArray_DIM(off, 0) - 1;
    const int *o = (const int *)PyArray_DATA(off);
    int ok = n_out >= 1 && o[0] == 0;
    for (int j = 0; ok && j < n_out; j++)
        ok = o[j + 1] > o[j];
    if (!ok) {
        Py_DECREF(off);
        PyErr_SetString(PyExc_ValueError,
                        "offset: expected increasing neuron offsets from 0, one per output + 1");
        return -1;
    }
    *real = PyMem_Malloc((size_t)(n_out + 1) * sizeof(int));
    self->offset = PyMem_Malloc((size_t)(n_out + 1) * sizeof(int));
    if (*real == NULL || self->offset == NULL) {
        Py_DECREF(off);
        PyErr_NoMemory();
        return -1;
    }
    memcpy(*real, o, (size_t)(n_out + 1) * sizeof(int));
    Py_DECREF(off);
    self->n_out = n_out;
    self->K = (*real)[n_out];
    self->offset[0] = 0;
    for (int j = 0; j < n_out; j++) {
        const int count = (*real)[j + 1] - (*real)[j];
        self->offset[j + 1] = self->offset[j] + (count + BLOCK - 1) / BLOCK * BLOCK;
    }
    self->Kp = self->offset[n_out];
    return 0;
}

static int Kernel_init(Kernel *self, PyObject *args, PyObject *kwds)
{
    static char *kwlist[] = {"mode", "n_in", "tri", "offset", "centre", "negs", "W", "name",
                             "positive", NULL};
    int mode, n_in, positive = 0, *real = NULL, status = -1;
    PyObject *tri, *offset, *centre, *negs, *W;
    const char *name = "x";
    PyArrayObject *a_tri = NULL, *a_c = NULL, *a_s = NULL, *a_w = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwds, "iiOOOOO|sp", kwlist, &mode, &n_in, &tri, &offset,
                                     &centre, &negs, &W, &name, &positive))
        return -1;
    self->positive = positive;
    snprintf(self->name, sizeof self->name, "%s", name);
    if (self->offset != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Kernel: already initialised");
        return -1;
    }
    if (mode < 0 || mode > 2 || n_in < 1 || n_in > MAX_IN) {
        PyErr_Format(PyExc_ValueError, "mode must be 0, 1 or 2 and n_in in 1..%d", MAX_IN);
        return -1;
    }
    self->mode = mode;
    self->n_in = n_in;
    self->p = mode == 0 ? n_in : (mode == 1 ? 3 : 3 + n_in);
    if (set_offsets(self, offset, &real) != 0)
        goto done;
    const npy_intp K = self->K, p = self->p, ntri = 4 * n_in + 10;
    if ((mode != 0 && (a_tri = as_array(tri, "tri", -1, ntri)) == NULL) ||
        (a_c = as_array(centre, "centre", p, K)) == NULL ||
        (a_s = as_array(negs, "negs", p, K)) == NULL ||
        (a_w = as_array(W, "W", p + 1, K)) == NULL)
        goto done;
    if (mode != 0) {
        if ((self->tri = PyMem_Malloc((size_t)ntri * sizeof(double))) == NULL) {
            PyErr_NoMemory();
            goto done;
        }
        memcpy(self->tri, PyArray_DATA(a_tri), (size_t)ntri * sizeof(double));
    }
    /* bias: 0 on real neurons, PAD_LOGMU on padding (a zero (1, K) source, filled pads). */
    npy_intp one_row[2] = {1, K};
    PyArrayObject *zeros = (PyArrayObject *)PyArray_ZEROS(2, one_row, NPY_DOUBLE, 0);
    if (zeros == NULL)
        goto done;
    self->bias = pad_neurons(self, zeros, real, 1, PAD_LOGMU);
    Py_DECREF(zeros);
    if (self->bias == NULL || (self->centre = pad_neurons(self, a_c, real, p, 0.0)) == NULL ||
        (self->negs = pad_neurons(self, a_s, real, p, 0.0)) == NULL ||
        (self->W = pad_neurons(self, a_w, real, p + 1, 0.0)) == NULL)
        goto done;
    status = 0;
done:
    PyMem_Free(real);
    Py_XDECREF(a_tri);
    Py_XDECREF(a_c);
    Py_XDECREF(a_s);
    Py_XDECREF(a_w);
    return status;
}

static int is_rows(PyObject *obj, int ndim, npy_intp width, int writable)
{
    if (!PyArray_Check(obj))
        return 0;
    PyArrayObject *a = (PyArrayObject *)obj;
    return PyArray_NDIM(a) == ndim && PyArray_TYPE(a) == NPY_DOUBLE &&
           PyArray_IS_C_CONTIGUOUS(a) && PyArray_DIM(a, ndim - 1) == width &&
           (!writable || PyArray_ISWRITEABLE(a));
}

/* ValueError for an eval_one status (row < 0: a single sample). */
static PyObject *set_error(const Kernel *k, int status, npy_intp row)
{
    const char *why = status == -1   ? "contains NaN or infinite values"
                      : status == -3 ? "cable lengths must be positive (m)"
                                     : "lies too far from the training data (validities overflow)";
    if (row < 0)
        PyErr_Format(PyExc_ValueError, "%s: %s", k->name, why);
    else
        PyErr_Format(PyExc_ValueError, "%s: row %zd %s", k->name, (Py_ssize_t)row, why);
    return NULL;
}

static PyObject *Kernel_one(Kernel *self, PyObject *arg)
{
    PyObject *L = arg;
    if (!is_rows(arg, 1, self->n_in, 0)) { /* slow path: convert, then check the shape */
        L = PyArray_FROMANY(arg, NPY_DOUBLE, 0, 0, NPY_ARRAY_IN_ARRAY);
        if (L == NULL)
            return NULL;
        if (!is_rows(L, 1, self->n_in, 0)) {
            PyErr_Format(PyExc_ValueError, "%s: expected shape (%d,)", self->name, self->n_in);
            Py_DECREF(L);
            return NULL;
        }
    } else {
        Py_INCREF(L);
    }
    npy_intp dim = self->n_out;
    PyObject *out = PyArray_SimpleNew(1, &dim, NPY_DOUBLE);
    double stack[3 * STACK_NEURONS], *buf = stack;
    if (out == NULL || (self->Kp > STACK_NEURONS &&
                        (buf = PyMem_Malloc(3 * (size_t)self->Kp * sizeof(double))) == NULL)) {
        Py_DECREF(L);
        Py_XDECREF(out);
        return out == NULL ? NULL : PyErr_NoMemory();
    }
    int status = eval_one(self, (const double *)PyArray_DATA((PyArrayObject *)L),
                          (double *)PyArray_DATA((PyArrayObject *)out), buf);
    Py_DECREF(L);
    if (buf != stack)
        PyMem_Free(buf);
    if (status != 0) {
        Py_DECREF(out);
        return set_error(self, status, -1);
    }
    return out;
}

static PyObject *Kernel_batch(Kernel *self, PyObject *args)
{
    PyObject *L, *out;
    Py_ssize_t first_row = 0;
    if (!PyArg_ParseTuple(args, "OO|n", &L, &out, &first_row))
        return NULL;
    if (!is_rows(L, 2, self->n_in, 0) || !is_rows(out, 2, self->n_out, 1) ||
        PyArray_DIM((PyArrayObject *)L, 0) != PyArray_DIM((PyArrayObject *)out, 0)) {
        PyErr_Format(PyExc_ValueError,
                     "%s: expected C-contiguous float64 rows (m, %d) and a writable "
                     "output (m, %d)", self->name, self->n_in, self->n_out);
        return NULL;
    }
    const npy_intp m = PyArray_DIM((PyArrayObject *)L, 0);
    const double *Ld = PyArray_DATA((PyArrayObject *)L);
    double *Od = PyArray_DATA((PyArrayObject *)out);
    double *buf = PyMem_RawMalloc(3 * (size_t)self->Kp * sizeof(double));
    if (buf == NULL)
        return PyErr_NoMemory();
    npy_intp bad = -1;
    int status = 0;
    Py_BEGIN_ALLOW_THREADS
    for (npy_intp r = 0; r < m && status == 0; r++) {
        status = eval_one(self, Ld + r * self->n_in, Od + r * self->n_out, buf);
        bad = r;
    }
    Py_END_ALLOW_THREADS
    PyMem_RawFree(buf);
    if (status != 0)
        return set_error(self, status, first_row + bad);
    Py_RETURN_NONE;
}

static PyMethodDef Kernel_methods[] = {
    {"one", (PyCFunction)Kernel_one, METH_O,
     "one(x) -> outputs: x (n_in,) (fastest as a C-contiguous float64 array); new (n_out,)."},
    {"batch", (PyCFunction)Kernel_batch, METH_VARARGS,
     "batch(x, out, first_row=0): x (m, n_in) and out (m, n_out), C-contiguous float64; out is\n"
     "written in place with the GIL released. first_row numbers the rows in error messages."},
    {NULL, NULL, 0, NULL},
};

static PyObject *Kernel_get(Kernel *self, void *which)
{
    switch ((intptr_t)which) {
    case 0: return PyLong_FromLong(self->n_in);
    case 1: return PyLong_FromLong(self->n_out);
    case 2: return PyLong_FromLong(self->K);
    default: return PyLong_FromLong(self->p);
    }
}

static PyGetSetDef Kernel_getset[] = {
    {"n_in", (getter)Kernel_get, NULL, "cable lengths per sample", (void *)0},
    {"n_out", (getter)Kernel_get, NULL, "outputs per sample", (void *)1},
    {"n_neurons", (getter)Kernel_get, NULL, "neurons of all outputs", (void *)2},
    {"n_features", (getter)Kernel_get, NULL, "features per sample", (void *)3},
    {NULL, NULL, NULL, NULL, NULL},
};

static PyTypeObject KernelType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "cablefk.learn._fastfk.Kernel",
    .tp_doc = "Compiled FK query: feature map and fused LoLiMoT (see cablefk.lolimot).",
    .tp_basicsize = sizeof(Kernel),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)Kernel_init,
    .tp_dealloc = (destructor)Kernel_dealloc,
    .tp_methods = Kernel_methods,
    .tp_getset = Kernel_getset,
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_fastfk", "Compiled FK query kernel of cablefk.", -1, NULL,
};

PyMODINIT_FUNC PyInit__fastfk(void)
{
    import_array();
    if (PyType_Ready(&KernelType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    Py_INCREF(&KernelType);
    if (PyModule_AddObject(m, "Kernel", (PyObject *)&KernelType) < 0) {
        Py_DECREF(&KernelType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
