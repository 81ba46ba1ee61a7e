/*
 * cablefk.physics._exactfk: the exact FK refinement of cablefk.physics.exact in C, one sample
 * at a time (a batch loops over samples without the GIL).
 *
 * It computes what the numpy path computes (cablefk.physics.exact.solve_exact without its SLSQP
 * safety net, cablefk.physics.kkt.refine, cablefk.physics.balls.lowest_point_in_balls), in
 * the same order with the same tolerances:
 *
 *   1. infeasible if the outer balls |c - a_i| <= L_i + |b_i| do not meet (closed form);
 *   2. starts: the estimate and the zero-angle lowest point of the balls
 *      |c - (a_i - b_i)| <= L_i (first active set: the cables near their length there), and,
 *      unless these two reach the same accepted minimum within the trust radius of the
 *      estimate (corroborated), the estimate's position at the given tilts (these guards
 *      start all taut and get guard_iters); where no start reached a minimum, the first two
 *      once more with retry_iters;
 *   3. from each start: damped Newton on the KKT conditions of eq. 5 with an active set
 *      (drop the most negative tension, else add the most overlong slack cable), then the
 *      second-order test on the taut cables' tangent space (one-sided Jacobi SVD of the
 *      wrench rows, Jacobi eigenvalues of the reduced Hessian);
 *   4. the lowest accepted minimum (ties within height_tie: the earlier start); a neutral one
 *      is turned about its neutral axis to its most level feasible pose.
 *
 * A sample no start solves comes back "failed" (status 3): Python then runs the numpy path
 * with its SLSQP safety net on it. Status codes: 0 exact, 1 neutral, 2 infeasible, 3 failed.
 * Units SI. No robot constant lives here: Python passes the arrays.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_2_0_API_VERSION
#include <numpy/arrayobject.h>

#include <math.h>
#include <string.h>

#define MAXN 12            /* cables per robot */
#define MAXS (MAXN + 6)    /* unknowns of the KKT system */
#define MAXSTARTS 16
#define NEWTON_TOL 1e-11
#define LENGTH_TOL_SCALE 1.0
#define BALL_TOL 1e-9
#define SV_TOL 1e-9
#define BISECTIONS 40
#define PURE_TURN 1e-6

typedef struct {
    int n;
    double a[MAXN][3], b[MAXN][3], barm[MAXN], weight;
    double step_c, step_w, height_tie, taut_guess;
    double trust_c, trust_w, agree_c, agree_w;
    int iters, rounds, ntilt, guard_iters, retry_iters;
    double tilt[MAXSTARTS][3];
} Setup;

/* ------------------------------------------------------------------ small linear algebra */
static void rot_from_angles(const double *ang, double R[3][3]) {
    double ca = cos(ang[0]), cb = cos(ang[1]), cg = cos(ang[2]);
    double sa = sin(ang[0]), sb = sin(ang[1]), sg = sin(ang[2]);
    R[0][0] = cg * cb; R[0][1] = cg * sb * sa - sg * ca; R[0][2] = cg * sb * ca + sg * sa;
    R[1][0] = sg * cb; R[1][1] = sg * sb * sa + cg * ca; R[1][2] = sg * sb * ca - cg * sa;
    R[2][0] = -sb; R[2][1] = cb * sa; R[2][2] = cb * ca;
}

static void angles_from_rot(double R[3][3], double *ang) {
    double s = -R[2][0];
    s = s < -1.0 ? -1.0 : (s > 1.0 ? 1.0 : s);
    ang[1] = asin(s);
    ang[0] = atan2(R[2][1], R[2][2]);
    ang[2] = atan2(R[1][0], R[0][0]);
}

static void skew(const double *v, double S[3][3]) {
    S[0][0] = 0; S[0][1] = -v[2]; S[0][2] = v[1];
    S[1][0] = v[2]; S[1][1] = 0; S[1][2] = -v[0];
    S[2][0] = -v[1]; S[2][1] = v[0]; S[2][2] = 0;
}

static void mat3_mul(double A[3][3], double B[3][3], double C[3][3]) {
    double T[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            T[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    memcpy(C, T, sizeof(T));
}

/* Rodrigues, as kkt._expm_so3: E = I + a K + b K^2. */
static void expm_so3(const double *w, double E[3][3]) {
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double K[3][3], K2[3][3], a, b;
    skew(w, K);
    mat3_mul(K, K, K2);
    if (th < 1e-8) { a = 1.0; b = 0.5; }
    else { a = sin(th) / th; b = (1 - cos(th)) / (th * th); }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) E[i][j] = (i == j) + a * K[i][j] + b * K2[i][j];
}

static void cross(const double *x, const double *y, double *z) {
    z[0] = x[1] * y[2] - x[2] * y[1];
    z[1] = x[2] * y[0] - x[0] * y[2];
    z[2] = x[0] * y[1] - x[1] * y[0];
}

/* Solve A x = y (k x k, row-major, overwritten) by Gaussian elimination, partial pivoting.
 * One division per column (its pivot's reciprocal): divisions are the slow part of so small
 * a system. */
static int lin_solve(int k, double *A, double *y) {
    double inv[MAXS];
    for (int c = 0; c < k; c++) {
        int p = c;
        double big = fabs(A[c * k + c]);
        for (int r = c + 1; r < k; r++)
            if (fabs(A[r * k + c]) > big) { p = r; big = fabs(A[r * k + c]); }
        if (big == 0.0 || !isfinite(big)) return 0;
        if (p != c) {
            for (int j = c; j < k; j++) {
                double t = A[c * k + j]; A[c * k + j] = A[p * k + j]; A[p * k + j] = t;
            }
            double t = y[c]; y[c] = y[p]; y[p] = t;
        }
        const double *pivot = A + c * k;
        inv[c] = 1.0 / pivot[c];
        for (int r = c + 1; r < k; r++) {
            double *row = A + r * k;
            double f = row[c] * inv[c];
            if (f == 0.0) continue;
            for (int j = c + 1; j < k; j++) row[j] -= f * pivot[j];
            y[r] -= f * y[c];
        }
    }
    for (int r = k - 1; r >= 0; r--) {
        double s = y[r];
        for (int j = r + 1; j < k; j++) s -= A[r * k + j] * y[j];
        y[r] = s * inv[r];
    }
    return 1;
}

/* Cyclic Jacobi eigen-decomposition of a symmetric k x k matrix (k <= 6): eigenvalues
 * ascending in ev, eigenvectors as columns of V. */
static void sym_eig(int k, double A[6][6], double ev[6], double V[6][6]) {
    double M[6][6];
    memcpy(M, A, sizeof(M));
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) V[i][j] = (i == j);
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0.0, diag = 0.0;
        for (int i = 0; i < k; i++) {
            diag += M[i][i] * M[i][i];
            for (int j = i + 1; j < k; j++) off += M[i][j] * M[i][j];
        }
        if (off <= 1e-32 * diag || off < 1e-300) break;
        for (int p = 0; p < k; p++)
            for (int q = p + 1; q < k; q++) {
                if (M[p][q] == 0.0) continue;
                double theta = (M[q][q] - M[p][p]) / (2 * M[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int r = 0; r < k; r++) {
                    double mp = M[r][p], mq = M[r][q];
                    M[r][p] = c * mp - s * mq; M[r][q] = s * mp + c * mq;
                }
                for (int r = 0; r < k; r++) {
                    double mp = M[p][r], mq = M[q][r];
                    M[p][r] = c * mp - s * mq; M[q][r] = s * mp + c * mq;
                }
                for (int r = 0; r < k; r++) {
                    double vp = V[r][p], vq = V[r][q];
                    V[r][p] = c * vp - s * vq; V[r][q] = s * vp + c * vq;
                }
            }
    }
    int order[6];
    for (int i = 0; i < k; i++) order[i] = i;
    for (int i = 0; i < k; i++)
        for (int j = i + 1; j < k; j++)
            if (M[order[j]][order[j]] < M[order[i]][order[i]]) {
                int t = order[i]; order[i] = order[j]; order[j] = t;
            }
    double W[6][6];
    for (int i = 0; i < k; i++) {
        ev[i] = M[order[i]][order[i]];
        for (int r = 0; r < 6; r++) W[r][i] = V[r][order[i]];
    }
    memcpy(V, W, sizeof(W));
}

/* Right singular vectors of G (n x 6) by one-sided Jacobi: columns of V sorted by
 * descending singular value sv. */
static void svd_right(int n, double G[MAXN][6], double sv[6], double V[6][6]) {
    double A[MAXN][6];
    memcpy(A, G, sizeof(A));
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) V[i][j] = (i == j);
    double fro = 0;
    for (int r = 0; r < n; r++)
        for (int j = 0; j < 6; j++) fro += A[r][j] * A[r][j];
    /* A column this small is zero to rounding: rotating it against another does nothing. */
    double tiny = 1e-30 * fro + 1e-300;
    for (int sweep = 0; sweep < 60; sweep++) {
        int rotated = 0;
        for (int p = 0; p < 6; p++)
            for (int q = p + 1; q < 6; q++) {
                double al = 0, be = 0, ga = 0;
                for (int r = 0; r < n; r++) {
                    al += A[r][p] * A[r][p]; be += A[r][q] * A[r][q]; ga += A[r][p] * A[r][q];
                }
                if (al <= tiny || be <= tiny || fabs(ga) <= 1e-15 * sqrt(al * be)) continue;
                rotated = 1;
                double zeta = (be - al) / (2 * ga);
                double t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1 + zeta * zeta));
                double c = 1 / sqrt(1 + t * t), s = c * t;
                for (int r = 0; r < n; r++) {
                    double x = A[r][p], y = A[r][q];
                    A[r][p] = c * x - s * y; A[r][q] = s * x + c * y;
                }
                for (int r = 0; r < 6; r++) {
                    double x = V[r][p], y = V[r][q];
                    V[r][p] = c * x - s * y; V[r][q] = s * x + c * y;
                }
            }
        if (!rotated) break;
    }
    double s[6];
    int order[6];
    for (int j = 0; j < 6; j++) {
        double t = 0;
        for (int r = 0; r < n; r++) t += A[r][j] * A[r][j];
        s[j] = sqrt(t);
        order[j] = j;
    }
    for (int i = 0; i < 6; i++)
        for (int j = i + 1; j < 6; j++)
            if (s[order[j]] > s[order[i]]) { int t = order[i]; order[i] = order[j]; order[j] = t; }
    double W[6][6];
    for (int i = 0; i < 6; i++) {
        sv[i] = s[order[i]];
        for (int r = 0; r < 6; r++) W[r][i] = V[r][order[i]];
    }
    memcpy(V, W, sizeof(W));
}

/* ------------------------------------------------------------------------- cable terms */
static void cable_terms(const Setup *S, const double *c, double R[3][3], double r[][3],
                        double u[][3], double *rho) {
    for (int i = 0; i < S->n; i++) {
        double d[3];
        for (int k = 0; k < 3; k++) {
            r[i][k] = R[k][0] * S->b[i][0] + R[k][1] * S->b[i][1] + R[k][2] * S->b[i][2];
            d[k] = S->a[i][k] - c[k] - r[i][k];
        }
        rho[i] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int k = 0; k < 3; k++) u[i][k] = d[k] / rho[i];
    }
}

static void wrench_rows(int n, double r[][3], double u[][3], double g[][6]) {
    for (int i = 0; i < n; i++) {
        double ru[3];
        cross(r[i], u[i], ru);
        for (int k = 0; k < 3; k++) { g[i][k] = u[i][k]; g[i][3 + k] = ru[k]; }
    }
}

/* Hessian of sum_i lam_i (||a_i - c - exp(w) R b_i|| - L_i) at w = 0, as kkt. */
static void lagrangian_hessian(int n, double r[][3], double u[][3], const double *rho,
                               const double *lam, double H[6][6]) {
    double P[3][3] = {{0}}, PS[3][3] = {{0}}, WW[3][3] = {{0}}, UR[3][3] = {{0}}, tr = 0;
    for (int i = 0; i < n; i++) {
        double p[3][3], s[3][3], ps[3][3], f = lam[i] / rho[i];
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) p[x][y] = ((x == y) - u[i][x] * u[i][y]) * f;
        skew(r[i], s);
        mat3_mul(p, s, ps);
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) {
                P[x][y] += p[x][y];
                PS[x][y] += ps[x][y];
                double sps = 0;
                for (int j = 0; j < 3; j++) sps += s[j][x] * ps[j][y];
                WW[x][y] += sps;
                UR[x][y] += lam[i] * u[i][x] * r[i][y];
            }
        tr += lam[i] * (u[i][0] * r[i][0] + u[i][1] * r[i][1] + u[i][2] * r[i][2]);
    }
    for (int x = 0; x < 3; x++)
        for (int y = 0; y < 3; y++) {
            H[x][y] = P[x][y];
            H[x][3 + y] = -PS[x][y];
            H[3 + y][x] = -PS[x][y];
            H[3 + x][3 + y] = WW[x][y] - 0.5 * (UR[x][y] + UR[y][x]) + (x == y) * tr;
        }
}

/* Least-squares tensions of the taut cables that balance the weight. */
static void initial_tensions(const Setup *S, double g[][6], const int *taut, double *lam) {
    int n = S->n;
    double A[MAXN * MAXN], y[MAXN];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            double s = 0;
            if (taut[i] && taut[j])
                for (int k = 0; k < 6; k++) s += g[i][k] * g[j][k];
            A[i * n + j] = s + (i == j) * ((!taut[i]) + 1e-12);
        }
        y[i] = taut[i] ? g[i][2] * S->weight : 0.0;
    }
    if (!lin_solve(n, A, y)) for (int i = 0; i < n; i++) y[i] = 0.0;
    memcpy(lam, y, n * sizeof(double));
}

/* A refined start (the Newton and active-set part of kkt.refine, max_shift = inf): kkt says
 * whether a KKT point was reached; c, R, lam, active hold it; tested, ok, strict the
 * second-order test, run lazily (accepted). */
typedef struct {
    double c[3], R[3][3], lam[MAXN];
    int active[MAXN], kkt, tested, ok, strict;
} Refined;

/* Closer than this (m, rad) to a KKT point already found, with the same active set, an
 * iterate is deep inside that point's region of quadratic convergence: Newton would end
 * there, so it takes that point at once (the settler's start, which mostly reaches the
 * estimate's minimum, saves its last iterations). */
#define SNAP_C 1e-6
#define SNAP_W 1e-5

static double rotation_between(double A[3][3], double B[3][3]);

static int snaps_to(const Refined *t, int n, const double *c, double R[3][3], const int *taut) {
    if (t == NULL || !t->kkt) return 0;
    for (int i = 0; i < n; i++) if (taut[i] != t->active[i]) return 0;
    double d = 0;
    for (int j = 0; j < 3; j++) d += (c[j] - t->c[j]) * (c[j] - t->c[j]);
    return d <= SNAP_C * SNAP_C && rotation_between(t->R, R) <= SNAP_W;
}

/* Newton on the KKT system for a fixed active set; returns 1 when converged. */
static int newton(const Setup *S, double *c, double R[3][3], const double *L, const int *taut,
                  double *lam, int iters, const Refined *target) {
    int n = S->n, k = 6 + n;
    double r[MAXN][3], u[MAXN][3], rho[MAXN], g[MAXN][6], Lmax = 0;
    for (int i = 0; i < n; i++) Lmax = fabs(L[i]) > Lmax ? fabs(L[i]) : Lmax;
    double scale = S->weight / (Lmax > 1e-9 ? Lmax : 1e-9);
    cable_terms(S, c, R, r, u, rho);
    wrench_rows(n, r, u, g);
    initial_tensions(S, g, taut, lam);
    for (int it = 0; it <= iters; it++) {
        if (it > 0) {  /* the first pass uses the terms of the start, computed above */
            if (snaps_to(target, n, c, R, taut)) {
                memcpy(c, target->c, 3 * sizeof(double));
                memcpy(R, target->R, 9 * sizeof(double));
                memcpy(lam, target->lam, n * sizeof(double));
                return 1;
            }
            cable_terms(S, c, R, r, u, rho);
            wrench_rows(n, r, u, g);
        }
        double res[MAXS], size = 0;
        int finite = 1;
        for (int j = 0; j < 6; j++) {
            double s = (j == 2) ? S->weight : 0.0;
            for (int i = 0; i < n; i++) s -= lam[i] * g[i][j];
            res[j] = s;
            double e = fabs(s) / S->weight;
            size = e > size ? e : size;
        }
        for (int i = 0; i < n; i++) {
            res[6 + i] = taut[i] ? rho[i] - L[i] : lam[i];
            if (taut[i]) {
                double e = fabs(res[6 + i]) / LENGTH_TOL_SCALE;
                size = e > size ? e : size;
            }
        }
        for (int j = 0; j < k; j++) finite &= isfinite(res[j]);
        if (size < NEWTON_TOL && finite) return 1;
        if (!finite || it == iters) return 0;
        /* The KKT system [H -G^T; -G_taut 0; 0 I_slack] step = -res. A slack cable's row
         * says its multiplier step is -lam_i: moved to the right-hand side, the system to
         * factor has 6 + (taut count) unknowns instead of 6 + n. */
        double H[6][6], A[MAXS * MAXS], y[MAXS], step[MAXS];
        int idx[MAXN], nt = 0;
        for (int i = 0; i < n; i++) if (taut[i]) idx[nt++] = i;
        int kt = 6 + nt;
        lagrangian_hessian(n, r, u, rho, lam, H);
        for (int i = 0; i < n; i++) step[6 + i] = taut[i] ? 0.0 : -res[6 + i];
        for (int x = 0; x < 6; x++) {
            double b = -res[x];
            for (int y2 = 0; y2 < 6; y2++) A[x * kt + y2] = H[x][y2] + (x == y2) * 1e-10 * scale;
            for (int q = 0; q < nt; q++) A[x * kt + 6 + q] = -g[idx[q]][x];
            for (int i = 0; i < n; i++) if (!taut[i]) b += g[i][x] * step[6 + i];
            y[x] = b;
        }
        for (int q = 0; q < nt; q++) {
            for (int y2 = 0; y2 < 6; y2++) A[(6 + q) * kt + y2] = -g[idx[q]][y2];
            for (int q2 = 0; q2 < nt; q2++) A[(6 + q) * kt + 6 + q2] = 0.0;
            y[6 + q] = -res[6 + idx[q]];
        }
        if (!lin_solve(kt, A, y)) return 0;
        for (int x = 0; x < 6; x++) step[x] = y[x];
        for (int q = 0; q < nt; q++) step[6 + idx[q]] = y[6 + q];
        double nc = sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
        double nw = sqrt(step[3] * step[3] + step[4] * step[4] + step[5] * step[5]);
        double over = nc / S->step_c > nw / S->step_w ? nc / S->step_c : nw / S->step_w;
        if (over > 1.0)
            for (int j = 0; j < k; j++) step[j] /= over;
        double E[3][3];
        for (int x = 0; x < 3; x++) c[x] += step[x];
        expm_so3(step + 3, E);
        mat3_mul(E, R, R);
        for (int i = 0; i < n; i++) lam[i] += step[6 + i];
    }
    return 0;
}

/* Tangent space of the active cables: Hessian, right singular vectors, rank. */
static int tangent_space(const Setup *S, const double *c, double R[3][3], const double *lam,
                         const int *active, double H[6][6], double V[6][6]) {
    int n = S->n;
    double r[MAXN][3], u[MAXN][3], rho[MAXN], g[MAXN][6], sv[6];
    cable_terms(S, c, R, r, u, rho);
    wrench_rows(n, r, u, g);
    for (int i = 0; i < n; i++)
        if (!active[i]) for (int j = 0; j < 6; j++) g[i][j] = 0.0;
    lagrangian_hessian(n, r, u, rho, lam, H);
    svd_right(n, g, sv, V);
    int rank = 0;
    for (int j = 0; j < 6; j++) rank += sv[j] > SV_TOL;
    return rank;
}

/* Reduced Hessian Z H Z^T on the null space (columns rank.. of V): its eigen-decomposition. */
static int reduced(double H[6][6], double V[6][6], int rank, double ev[6], double Q[6][6]) {
    int k = 6 - rank;
    double M[6][6] = {{0}};
    for (int p = 0; p < k; p++)
        for (int q = 0; q < k; q++) {
            double s = 0;
            for (int x = 0; x < 6; x++)
                for (int y = 0; y < 6; y++) s += V[x][rank + p] * H[x][y] * V[y][rank + q];
            M[p][q] = s;
        }
    for (int p = 0; p < k; p++)
        for (int q = p + 1; q < k; q++) M[p][q] = M[q][p] = 0.5 * (M[p][q] + M[q][p]);
    sym_eig(k, M, ev, Q);
    return k;
}

static void second_order(const Setup *S, const double *c, double R[3][3], const double *lam,
                         const int *active, int *ok, int *strict) {
    double H[6][6], V[6][6], ev[6], Q[6][6];
    int rank = tangent_space(S, c, R, lam, active, H, V);
    *ok = 1; *strict = 1;
    if (rank >= 6) return;
    int k = reduced(H, V, rank, ev, Q);
    double big = 0;
    for (int j = 0; j < k; j++) big = fabs(ev[j]) > big ? fabs(ev[j]) : big;
    if (big < 1e-300) big = 1e-300;
    *ok = ev[0] >= -1e-8 * (big > S->weight ? big : S->weight);
    *strict = ev[0] > 1e-6 * big;
}

/* The Newton and active-set part of kkt.refine for one start (max_shift = inf): see
 * Refined (above newton). */

static void refine_kkt(const Setup *S, const double *p0, const double *L, const int *guess,
                       int iters, const Refined *target, Refined *out) {
    int n = S->n, todo = 1;
    double R0[3][3], tol_t = 1e-9 * S->weight;
    rot_from_angles(p0 + 3, R0);
    memcpy(out->c, p0, 3 * sizeof(double));
    memcpy(out->R, R0, sizeof(R0));
    out->kkt = out->tested = out->ok = 0;
    out->strict = 1;
    for (int i = 0; i < n; i++) { out->active[i] = guess[i]; out->lam[i] = 0.0; }
    for (int j = 0; j < 6; j++) todo &= isfinite(p0[j]);
    for (int round = 0; round < S->rounds && todo; round++) {
        double c[3], R[3][3], lam[MAXN], r[MAXN][3], u[MAXN][3], rho[MAXN];
        int *active = out->active;
        memcpy(c, p0, 3 * sizeof(double));
        memcpy(R, R0, sizeof(R0));
        int nok = newton(S, c, R, L, active, lam, iters, target);
        cable_terms(S, c, R, r, u, rho);
        int drop = -1, add = -1;
        for (int i = 0; i < n; i++) {
            if (active[i] && lam[i] < -tol_t && (drop < 0 || lam[i] < lam[drop])) drop = i;
            if (!active[i] && rho[i] > L[i] + 1e-10 &&
                (add < 0 || rho[i] - L[i] > rho[add] - L[add])) add = i;
        }
        int changed = drop >= 0 || add >= 0;
        if (drop >= 0) active[drop] = 0;
        else if (add >= 0) active[add] = 1;
        if (nok && !changed) {
            memcpy(out->c, c, sizeof(c));
            memcpy(out->R, R, sizeof(R));
            for (int i = 0; i < n; i++)
                out->lam[i] = active[i] ? (lam[i] > 0 ? lam[i] : 0.0) : 0.0;
            out->kkt = 1;
            todo = 0;
        }
        if (!nok) todo = 0;
        int any = 0;
        for (int i = 0; i < n; i++) any |= active[i];
        todo &= any;
    }
}

/* The second-order part of kkt.refine, run only on the KKT points that could be chosen. */
static int accepted(const Setup *S, Refined *f) {
    if (!f->kkt) return 0;
    if (!f->tested) {
        int second, strict, ld[MAXN], dummy;
        double tol_t = 1e-9 * S->weight;
        int same = 1;
        for (int i = 0; i < S->n; i++) {
            ld[i] = f->active[i] && f->lam[i] > tol_t;
            same &= ld[i] == f->active[i];
        }
        /* Strictness on the loaded cables only (as kkt.refine); the same test when every
         * active cable carries load, the common case. */
        second_order(S, f->c, f->R, f->lam, f->active, &second, &strict);
        if (!same) second_order(S, f->c, f->R, f->lam, ld, &dummy, &strict);
        f->ok = second;
        f->strict = strict;
        f->tested = 1;
    }
    return f->ok;
}

/* Angle (rad) of the rotation A^T B, as kkt.rotation_angle. */
static double rotation_between(double A[3][3], double B[3][3]) {
    double tr = 0;
    for (int x = 0; x < 3; x++)
        for (int z = 0; z < 3; z++) tr += A[z][x] * B[z][x];
    double cosine = 0.5 * (tr - 1.0);
    cosine = cosine > 1.0 ? 1.0 : (cosine < -1.0 ? -1.0 : cosine);
    return acos(cosine);
}

/* The estimate's minimum is corroborated (the tilted guards are skipped) when the estimate's
 * start and the settler's start reach the same accepted minimum (positions within agree_c,
 * rotations within agree_w unless neutral) and that minimum lies within the trust radius of
 * the estimate (trust_c, and trust_w unless neutral), as exact._corroborated. */
static int corroborated(const Setup *S, Refined f[], const double *e) {
    Refined *a = &f[0], *b = &f[1];
    if (!a->kkt || !b->kkt) return 0;
    double dc = 0, de = 0, Re[3][3];
    for (int j = 0; j < 3; j++) {
        dc += (a->c[j] - b->c[j]) * (a->c[j] - b->c[j]);
        de += (a->c[j] - e[j]) * (a->c[j] - e[j]);
    }
    double dw = rotation_between(a->R, b->R);
    int same_set = 1;
    for (int i = 0; i < S->n; i++) same_set &= a->active[i] == b->active[i];
    /* The same point to well below the agreement tolerance: one second-order test serves. */
    if (same_set && sqrt(dc) <= S->agree_c && dw <= S->agree_w && !b->tested && accepted(S, a)) {
        b->tested = 1; b->ok = a->ok; b->strict = a->strict;
    }
    if (!accepted(S, a) || !accepted(S, b)) return 0;
    int neutral = !a->strict || !b->strict;
    if (sqrt(dc) > S->agree_c || (!neutral && dw > S->agree_w)) return 0;
    rot_from_angles(e + 3, Re);
    return sqrt(de) <= S->trust_c && (!a->strict || rotation_between(Re, a->R) <= S->trust_w);
}

/* ------------------------------------------------------------- lowest point in balls */
static int inside(int n, double C[][3], const double *rad, const double *p) {
    for (int j = 0; j < 3; j++) if (!isfinite(p[j])) return 0;
    for (int i = 0; i < n; i++) {
        double d0 = p[0] - C[i][0], d1 = p[1] - C[i][1], d2 = p[2] - C[i][2];
        if (sqrt(d0 * d0 + d1 * d1 + d2 * d2) - rad[i] > BALL_TOL) return 0;
    }
    return 1;
}

static void consider(int n, double C[][3], const double *rad, const double *p, double *best,
                     int *found) {
    if (inside(n, C, rad, p) && (!*found || p[2] < best[2])) {
        memcpy(best, p, 3 * sizeof(double));
        *found = 1;
    }
}

/* balls.lowest_point_in_balls for one sample: ball bottoms, circle bottoms, three-sphere
 * points, the lowest one inside every ball (same candidate order, first lowest wins); with
 * any, the first candidate inside every ball (only whether the balls meet is asked). */
static int lowest_in_balls(int n, double C[][3], const double *rad, double *best, int any) {
    int found = 0;
    double p[3];
    for (int i = 0; i < n; i++) {
        p[0] = C[i][0]; p[1] = C[i][1]; p[2] = C[i][2] - rad[i];
        consider(n, C, rad, p, best, &found);
        if (any && found) return 1;
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            double dv[3] = {C[j][0] - C[i][0], C[j][1] - C[i][1], C[j][2] - C[i][2]};
            double d = sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
            double nr[3] = {dv[0] / d, dv[1] / d, dv[2] / d};
            double a = (d * d + rad[i] * rad[i] - rad[j] * rad[j]) / (2 * d);
            double rho = sqrt(rad[i] * rad[i] - a * a);
            double down[3] = {nr[0] * nr[2], nr[1] * nr[2], -1.0 + nr[2] * nr[2]};
            double size = sqrt(down[0] * down[0] + down[1] * down[1] + down[2] * down[2]);
            if (size > 1e-12) for (int k = 0; k < 3; k++) down[k] /= size;
            else {
                double h[3], e[3] = {1.0, 0.0, 0.0};
                cross(nr, e, h);
                double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
                for (int k = 0; k < 3; k++) down[k] = h[k] / hn;
            }
            for (int k = 0; k < 3; k++) p[k] = C[i][k] + a * nr[k] + rho * down[k];
            consider(n, C, rad, p, best, &found);
            if (any && found) return 1;
        }
    /* three-sphere points: every "+" point first, then every "-" point, as numpy */
    for (int sign = 1; sign >= -1; sign -= 2)
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++)
                for (int l = j + 1; l < n; l++) {
                    double ex[3], t[3], ey[3], ez[3];
                    for (int k = 0; k < 3; k++) { ex[k] = C[j][k] - C[i][k]; t[k] = C[l][k] - C[i][k]; }
                    double d = sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
                    for (int k = 0; k < 3; k++) ex[k] /= d;
                    double ii = ex[0] * t[0] + ex[1] * t[1] + ex[2] * t[2];
                    for (int k = 0; k < 3; k++) ey[k] = t[k] - ii * ex[k];
                    double jj = sqrt(ey[0] * ey[0] + ey[1] * ey[1] + ey[2] * ey[2]);
                    for (int k = 0; k < 3; k++) ey[k] /= jj;
                    cross(ex, ey, ez);
                    double x = (rad[i] * rad[i] - rad[j] * rad[j] + d * d) / (2 * d);
                    double y = (rad[i] * rad[i] - rad[l] * rad[l] + ii * ii + jj * jj - 2 * ii * x)
                               / (2 * jj);
                    double z = sqrt(rad[i] * rad[i] - x * x - y * y);
                    for (int k = 0; k < 3; k++)
                        p[k] = C[i][k] + x * ex[k] + y * ey[k] + sign * z * ez[k];
                    consider(n, C, rad, p, best, &found);
                    if (any && found) return 1;
                }
    return found;
}

/* ------------------------------------------------------------ neutral representative */
static int feasible_turn(const Setup *S, const double *c, double R[3][3], const double *axis,
                         double theta, const double *L, const int *taut, double Rt[3][3]) {
    double w[3] = {axis[0] * theta, axis[1] * theta, axis[2] * theta}, E[3][3];
    double r[MAXN][3], u[MAXN][3], rho[MAXN];
    expm_so3(w, E);
    mat3_mul(E, R, Rt);
    cable_terms(S, c, Rt, r, u, rho);
    for (int i = 0; i < S->n; i++) {
        if (!(rho[i] <= L[i] + 1e-9)) return 0;
        if (taut[i] && !(fabs(rho[i] - L[i]) <= 1e-9)) return 0;
    }
    return 1;
}

static void neutral_representative(const Setup *S, double *pose, const double *L,
                                   const double *ten, const int *taut) {
    double R[3][3], H[6][6], V[6][6], ev[6], Q[6][6], d[6] = {0};
    rot_from_angles(pose + 3, R);
    int rank = tangent_space(S, pose, R, ten, taut, H, V);
    if (rank >= 6) return;
    int k = reduced(H, V, rank, ev, Q);
    for (int x = 0; x < 6; x++)
        for (int p = 0; p < k; p++) d[x] += V[x][rank + p] * Q[p][0];
    double w = sqrt(d[3] * d[3] + d[4] * d[4] + d[5] * d[5]);
    double t = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (w < 1e-12 || t > PURE_TURN * w) return;
    double axis[3] = {d[3] / w, d[4] / w, d[5] / w}, v[3] = {R[0][2], R[1][2], R[2][2]}, kv[3];
    cross(axis, v, kv);
    double av = axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2];
    double lo = 0.0, hi = atan2(kv[2], v[2] - axis[2] * av), Rt[3][3];
    if (!feasible_turn(S, pose, R, axis, hi, L, taut, Rt)) {
        for (int b = 0; b < BISECTIONS; b++) {
            double mid = 0.5 * (lo + hi);
            if (feasible_turn(S, pose, R, axis, mid, L, taut, Rt)) lo = mid; else hi = mid;
        }
        hi = lo;
    }
    feasible_turn(S, pose, R, axis, hi, L, taut, Rt);
    angles_from_rot(Rt, pose + 3);
}

/* kkt.residual of one pose. */
static double residual(const Setup *S, const double *pose, const double *L, const double *t) {
    double R[3][3], r[MAXN][3], u[MAXN][3], rho[MAXN], g[MAXN][6], net[6] = {0}, err = 0;
    rot_from_angles(pose + 3, R);
    cable_terms(S, pose, R, r, u, rho);
    wrench_rows(S->n, r, u, g);
    for (int i = 0; i < S->n; i++) {
        for (int j = 0; j < 6; j++) net[j] += t[i] * g[i][j];
        double e = t[i] > 0 ? fabs(rho[i] - L[i]) : (rho[i] - L[i] > 0 ? rho[i] - L[i] : 0.0);
        err = e > err ? e : err;
    }
    net[2] -= S->weight;
    double f = sqrt(net[0] * net[0] + net[1] * net[1] + net[2] * net[2]) / S->weight;
    double m = sqrt(net[3] * net[3] + net[4] * net[4] + net[5] * net[5]) / (S->weight * 1e-3);
    err /= 1e-3;
    return f > m ? (f > err ? f : err) : (m > err ? m : err);
}

/* exact.taut_guess: the cables within taut_guess of their length at a pose (all if none). */
static void taut_guess(const Setup *S, const double *pose, const double *L, int *guess) {
    double R[3][3], r[MAXN][3], u[MAXN][3], rho[MAXN];
    int any = 0;
    rot_from_angles(pose + 3, R);
    cable_terms(S, pose, R, r, u, rho);
    for (int i = 0; i < S->n; i++) {
        guess[i] = rho[i] >= L[i] - S->taut_guess;
        any |= guess[i];
    }
    if (!any) for (int i = 0; i < S->n; i++) guess[i] = 1;
}

/* Height of the lowest accepted minimum among the k refined starts (INFINITY if none): order
 * is sorted by height, KKT points first, and the second-order test runs lazily, lowest KKT
 * point first, so most starts never need it. */
static double lowest_accepted(const Setup *S, Refined f[], int order[], int k) {
    for (int i = 0; i < k; i++)
        for (int j = i + 1; j < k; j++) {
            double zi = f[order[i]].kkt ? f[order[i]].c[2] : INFINITY;
            double zj = f[order[j]].kkt ? f[order[j]].c[2] : INFINITY;
            if (zj < zi || (zj == zi && order[j] < order[i])) {
                int t = order[i]; order[i] = order[j]; order[j] = t;
            }
        }
    for (int i = 0; i < k && f[order[i]].kkt; i++)
        if (accepted(S, &f[order[i]])) return f[order[i]].c[2];
    return INFINITY;
}

/* ------------------------------------------------------------------------- one sample */
static int solve_one(const Setup *S, const double *L, const double *est, double *pose,
                     double *ten, int *taut, double *res) {
    int n = S->n;
    double C[MAXN][3], rad[MAXN], pt[3];
    for (int i = 0; i < n; i++) {
        memcpy(C[i], S->a[i], sizeof(C[i]));
        rad[i] = L[i] + S->barm[i];
    }
    for (int j = 0; j < 6; j++) pose[j] = NAN;
    for (int i = 0; i < n; i++) { ten[i] = NAN; taut[i] = 0; }
    *res = NAN;
    if (!lowest_in_balls(n, C, rad, pt, 1)) return 2;  /* any point will do */
    double e[6], starts[MAXSTARTS + 3][6];
    for (int j = 0; j < 6; j++) e[j] = isfinite(est[j]) ? est[j] : 0.0;
    int k = 0;
    memcpy(starts[k++], e, sizeof(e));
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < 3; j++) C[i][j] = S->a[i][j] - S->b[i][j];
        rad[i] = L[i];
    }
    int has = lowest_in_balls(n, C, rad, pt, 0);
    for (int j = 0; j < 3; j++) starts[k][j] = has ? pt[j] : e[j];
    starts[k][3] = starts[k][4] = starts[k][5] = 0.0;
    k++;
    for (int t = 0; t < S->ntilt; t++, k++) {
        memcpy(starts[k], e, 3 * sizeof(double));
        memcpy(starts[k] + 3, S->tilt[t], 3 * sizeof(double));
    }
    /* Refined starts; the answer is the lowest accepted one (lowest_accepted). */
    Refined f[MAXSTARTS + 3];
    int order[MAXSTARTS + 3];
    int guess[MAXN], settler[MAXN], all[MAXN];
    taut_guess(S, starts[0], L, guess);
    taut_guess(S, starts[1], L, settler);
    for (int i = 0; i < n; i++) all[i] = 1;
    refine_kkt(S, starts[0], L, guess, S->iters, NULL, &f[0]);
    refine_kkt(S, starts[1], L, settler, S->iters, &f[0], &f[1]);
    order[0] = 0;
    order[1] = 1;
    if (!corroborated(S, f, e)) {  /* else the guards would only confirm it */
        for (int s = 2; s < k; s++) {
            refine_kkt(S, starts[s], L, all, S->guard_iters, NULL, &f[s]);
            order[s] = s;
        }
    } else {
        k = 2;
    }
    double zbest = lowest_accepted(S, f, order, k);
    if (!isfinite(zbest)) {
        /* No start reached a minimum: the estimate's and the settler's starts once more with
         * retry_iters Newton iterations (slow convergence near a singular KKT matrix), as
         * exact._refine_lowest; then Python's SLSQP safety net. */
        refine_kkt(S, starts[0], L, guess, S->retry_iters, NULL, &f[0]);
        refine_kkt(S, starts[1], L, settler, S->retry_iters, &f[0], &f[1]);
        for (int s = 0; s < k; s++) order[s] = s;
        zbest = lowest_accepted(S, f, order, k);
    }
    if (!isfinite(zbest)) {
        for (int j = 0; j < 6; j++) pose[j] = est[j];
        return 3;
    }
    int best = -1;
    for (int s = 0; s < k && best < 0; s++)
        if (f[s].kkt && f[s].c[2] <= zbest + S->height_tie && accepted(S, &f[s])) best = s;
    Refined *b = &f[best];
    int neutral = !b->strict, ld[MAXN];
    double tol_t = 1e-9 * S->weight;
    memcpy(pose, b->c, 3 * sizeof(double));
    angles_from_rot(b->R, pose + 3);
    for (int i = 0; i < n; i++) {
        ld[i] = b->active[i] && b->lam[i] > tol_t;
        ten[i] = ld[i] ? b->lam[i] : 0.0;
        taut[i] = ld[i];
    }
    if (neutral) neutral_representative(S, pose, L, ten, ld);
    *res = residual(S, pose, L, ten);
    return neutral ? 1 : 0;
}

/* ------------------------------------------------------------------------ Python glue */
static int get_array(PyObject *obj, int nd, const char *name, PyArrayObject **out) {
    if (!PyArray_Check(obj) || PyArray_NDIM((PyArrayObject *)obj) != nd ||
        PyArray_TYPE((PyArrayObject *)obj) != NPY_DOUBLE ||
        !PyArray_IS_C_CONTIGUOUS((PyArrayObject *)obj)) {
        PyErr_Format(PyExc_ValueError, "%s: expected a C-contiguous float64 array of %d dims",
                     name, nd);
        return 0;
    }
    *out = (PyArrayObject *)obj;
    return 1;
}

#define N_SETTINGS 12
static const char *CAPSULE = "cablefk.physics._exactfk.Setup";

static void free_setup(PyObject *capsule) {
    PyMem_Free(PyCapsule_GetPointer(capsule, CAPSULE));
}

/* make_setup(anchors (n,3), attachments (n,3), weight, settings (14,) [step_c, step_w, iters,
 * rounds, height_tie, guard_iters, taut_guess, trust_c, trust_w, agree_c, agree_w,
 * retry_iters],
 * tilts (t,3) rad) -> capsule: the robot and solver constants, parsed once. */
static PyObject *py_make_setup(PyObject *self, PyObject *args) {
    PyObject *o[4];
    double weight;
    if (!PyArg_ParseTuple(args, "OOdOO", &o[0], &o[1], &weight, &o[2], &o[3])) return NULL;
    static const char *names[] = {"anchors", "attachments", "settings", "tilts"};
    static const int dims[] = {2, 2, 1, 2};
    PyArrayObject *a[4];
    for (int i = 0; i < 4; i++)
        if (!get_array(o[i], dims[i], names[i], &a[i])) return NULL;
    int n = (int)PyArray_DIM(a[0], 0);
    if (n < 1 || n > MAXN || PyArray_DIM(a[0], 1) != 3 || PyArray_DIM(a[1], 0) != n ||
        PyArray_DIM(a[1], 1) != 3 || PyArray_DIM(a[2], 0) != N_SETTINGS ||
        PyArray_DIM(a[3], 0) > MAXSTARTS || PyArray_DIM(a[3], 1) != 3) {
        PyErr_SetString(PyExc_ValueError, "anchors: shapes do not fit (n <= 12 cables)");
        return NULL;
    }
    Setup *S = PyMem_Calloc(1, sizeof(Setup));
    if (S == NULL) return PyErr_NoMemory();
    const double *an = PyArray_DATA(a[0]), *at = PyArray_DATA(a[1]), *st = PyArray_DATA(a[2]);
    const double *ti = PyArray_DATA(a[3]);
    S->n = n;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < 3; j++) { S->a[i][j] = an[3 * i + j]; S->b[i][j] = at[3 * i + j]; }
        S->barm[i] = sqrt(S->b[i][0] * S->b[i][0] + S->b[i][1] * S->b[i][1] +
                          S->b[i][2] * S->b[i][2]);
    }
    S->weight = weight;
    S->step_c = st[0]; S->step_w = st[1]; S->iters = (int)st[2]; S->rounds = (int)st[3];
    S->height_tie = st[4]; S->guard_iters = (int)st[5]; S->taut_guess = st[6];
    S->trust_c = st[7]; S->trust_w = st[8]; S->agree_c = st[9]; S->agree_w = st[10];
    S->retry_iters = (int)st[11];
    S->ntilt = (int)PyArray_DIM(a[3], 0);
    for (int t = 0; t < S->ntilt; t++)
        for (int j = 0; j < 3; j++) S->tilt[t][j] = ti[3 * t + j];
    PyObject *cap = PyCapsule_New(S, CAPSULE, free_setup);
    if (cap == NULL) PyMem_Free(S);
    return cap;
}

static const Setup *get_setup(PyObject *obj) {
    return (const Setup *)PyCapsule_GetPointer(obj, CAPSULE);
}

/* solve(setup, L (m,n), est (m,6), pose (m,6), ten (m,n), taut (m,n) float 0/1, res (m,),
 * status (m,) float) -> None: a batch, without the GIL. */
static PyObject *py_solve(PyObject *self, PyObject *args) {
    PyObject *cap, *o[7];
    if (!PyArg_ParseTuple(args, "OOOOOOOO", &cap, &o[0], &o[1], &o[2], &o[3], &o[4], &o[5],
                          &o[6]))
        return NULL;
    const Setup *S = get_setup(cap);
    if (S == NULL) return NULL;
    static const char *names[] = {"lengths", "estimate", "pose", "tension", "taut",
                                  "residual", "status"};
    static const int dims[] = {2, 2, 2, 2, 2, 1, 1};
    PyArrayObject *a[7];
    for (int i = 0; i < 7; i++)
        if (!get_array(o[i], dims[i], names[i], &a[i])) return NULL;
    int m = (int)PyArray_DIM(a[0], 0), n = S->n;
    int fits = PyArray_DIM(a[0], 1) == n && PyArray_DIM(a[1], 0) == m &&
               PyArray_DIM(a[1], 1) == 6 && PyArray_DIM(a[2], 0) == m &&
               PyArray_DIM(a[2], 1) == 6 && PyArray_DIM(a[3], 0) == m &&
               PyArray_DIM(a[3], 1) == n && PyArray_DIM(a[4], 0) == m &&
               PyArray_DIM(a[4], 1) == n && PyArray_DIM(a[5], 0) == m &&
               PyArray_DIM(a[6], 0) == m;
    if (!fits) {
        PyErr_SetString(PyExc_ValueError, "lengths: shapes do not fit the robot");
        return NULL;
    }
    const double *L = PyArray_DATA(a[0]), *est = PyArray_DATA(a[1]);
    double *pose = PyArray_DATA(a[2]), *ten = PyArray_DATA(a[3]), *taut = PyArray_DATA(a[4]);
    double *res = PyArray_DATA(a[5]), *status = PyArray_DATA(a[6]);
    Py_BEGIN_ALLOW_THREADS
    for (int s = 0; s < m; s++) {
        int tt[MAXN];
        status[s] = solve_one(S, L + s * n, est + 6 * s, pose + 6 * s, ten + s * n, tt,
                              res + s);
        for (int i = 0; i < n; i++) taut[s * n + i] = tt[i];
    }
    Py_END_ALLOW_THREADS
    Py_RETURN_NONE;
}

/* solve_one(setup, L (n,), est (6,), lo, hi) -> (pose (6,), tension (n,), taut (n,) bool,
 * residual, status code, extrapolated) or None when a length is not finite and positive or
 * the lengths are strided (Python then checks and copies them, or raises its error naming
 * the argument). lo, hi: (n,) the training box of the
 * lengths (extrapolated: a length outside it), or None (extrapolated is then None). One
 * query, its outputs allocated here (the control loop's call). */
static PyObject *py_solve_one(PyObject *self, PyObject *args) {
    PyObject *cap, *lo, *eo, *bo, *ho;
    if (!PyArg_ParseTuple(args, "OOOOO", &cap, &lo, &eo, &bo, &ho)) return NULL;
    const Setup *S = get_setup(cap);
    if (S == NULL) return NULL;
    PyArrayObject *la, *ea, *ba = NULL, *ha = NULL;
    if (PyArray_Check(lo) && !PyArray_IS_C_CONTIGUOUS((PyArrayObject *)lo)) Py_RETURN_NONE;
    if (!get_array(lo, 1, "lengths", &la) || !get_array(eo, 1, "estimate", &ea)) return NULL;
    if (bo != Py_None && (!get_array(bo, 1, "lo", &ba) || !get_array(ho, 1, "hi", &ha)))
        return NULL;
    int n = S->n;
    if (PyArray_DIM(la, 0) != n || PyArray_DIM(ea, 0) != 6 ||
        (ba != NULL && (PyArray_DIM(ba, 0) != n || PyArray_DIM(ha, 0) != n))) {
        PyErr_SetString(PyExc_ValueError, "lengths: shapes do not fit the robot");
        return NULL;
    }
    const double *L = PyArray_DATA(la);
    for (int i = 0; i < n; i++)
        if (!(L[i] > 0.0 && L[i] < INFINITY)) Py_RETURN_NONE;
    PyObject *extra = Py_None;
    if (ba != NULL) {
        const double *b = PyArray_DATA(ba), *h = PyArray_DATA(ha);
        extra = Py_False;
        for (int i = 0; i < n; i++)
            if (L[i] < b[i] || L[i] > h[i]) extra = Py_True;
    }
    npy_intp d6 = 6, dn = n;
    PyObject *pose = PyArray_SimpleNew(1, &d6, NPY_DOUBLE);
    PyObject *ten = PyArray_SimpleNew(1, &dn, NPY_DOUBLE);
    PyObject *taut = PyArray_SimpleNew(1, &dn, NPY_BOOL);
    if (pose == NULL || ten == NULL || taut == NULL) {
        Py_XDECREF(pose); Py_XDECREF(ten); Py_XDECREF(taut);
        return NULL;
    }
    int tt[MAXN];
    double res;
    int code = solve_one(S, L, PyArray_DATA(ea), PyArray_DATA((PyArrayObject *)pose),
                         PyArray_DATA((PyArrayObject *)ten), tt, &res);
    npy_bool *tb = PyArray_DATA((PyArrayObject *)taut);
    for (int i = 0; i < n; i++) tb[i] = tt[i] != 0;
    Py_INCREF(extra);
    return Py_BuildValue("(NNNdiN)", pose, ten, taut, res, code, extra);
}

/* refine(setup, p0 (6,), L (n,), guess (n,) float 0/1, iters) -> (kkt, ok, strict, c (3,),
 * R (3, 3), lam (n,), active (n,) bool): one start's refinement as solve_one runs it
 * (refine_kkt, then the second-order test where a KKT point was reached), exposed so tests can
 * compare it with kkt.refine start by start (every other step of solve_one is a choice among
 * these). */
static PyObject *py_refine(PyObject *self, PyObject *args) {
    PyObject *cap, *o[3];
    int iters;
    if (!PyArg_ParseTuple(args, "OOOOi", &cap, &o[0], &o[1], &o[2], &iters)) return NULL;
    const Setup *S = get_setup(cap);
    if (S == NULL) return NULL;
    static const char *names[] = {"pose", "lengths", "guess"};
    PyArrayObject *a[3];
    for (int i = 0; i < 3; i++)
        if (!get_array(o[i], 1, names[i], &a[i])) return NULL;
    int n = S->n;
    if (PyArray_DIM(a[0], 0) != 6 || PyArray_DIM(a[1], 0) != n || PyArray_DIM(a[2], 0) != n ||
        iters < 0) {
        PyErr_SetString(PyExc_ValueError, "pose, lengths, guess: shapes do not fit the robot");
        return NULL;
    }
    const double *g = PyArray_DATA(a[2]);
    int guess[MAXN];
    for (int i = 0; i < n; i++) guess[i] = g[i] != 0.0;
    Refined f;
    refine_kkt(S, PyArray_DATA(a[0]), PyArray_DATA(a[1]), guess, iters, NULL, &f);
    int ok = accepted(S, &f);
    npy_intp d3 = 3, d33[2] = {3, 3}, dn = n;
    PyObject *c = PyArray_SimpleNew(1, &d3, NPY_DOUBLE);
    PyObject *R = PyArray_SimpleNew(2, d33, NPY_DOUBLE);
    PyObject *lam = PyArray_SimpleNew(1, &dn, NPY_DOUBLE);
    PyObject *act = PyArray_SimpleNew(1, &dn, NPY_BOOL);
    if (c == NULL || R == NULL || lam == NULL || act == NULL) {
        Py_XDECREF(c); Py_XDECREF(R); Py_XDECREF(lam); Py_XDECREF(act);
        return NULL;
    }
    memcpy(PyArray_DATA((PyArrayObject *)c), f.c, sizeof(f.c));
    memcpy(PyArray_DATA((PyArrayObject *)R), f.R, sizeof(f.R));
    memcpy(PyArray_DATA((PyArrayObject *)lam), f.lam, n * sizeof(double));
    npy_bool *ab = PyArray_DATA((PyArrayObject *)act);
    for (int i = 0; i < n; i++) ab[i] = f.active[i] != 0;
    return Py_BuildValue("(iiiNNNN)", f.kkt, ok, f.kkt ? f.strict : 0, c, R, lam, act);
}

static PyMethodDef methods[] = {
    {"make_setup", py_make_setup, METH_VARARGS, "Robot and solver constants (a capsule)."},
    {"solve", py_solve, METH_VARARGS, "Exact FK of a batch (see cablefk.physics.exact)."},
    {"solve_one", py_solve_one, METH_VARARGS, "Exact FK of one length set."},
    {"refine", py_refine, METH_VARARGS, "One start's refinement (for tests)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_exactfk",
                                    "Exact FK refinement in C (cablefk.physics.exact).", -1,
                                    methods};

PyMODINIT_FUNC PyInit__exactfk(void) {
    import_array();
    return PyModule_Create(&module);
}
