"""The compiled FK query: an FK model's feature map and fused LoLiMoT evaluated in C.

``cablefk.learn._fastfk`` (``src/cablefk/learn/_fastfk.c``) is built by ``pip install`` wherever a C
compiler is present; it computes exactly what :class:`cablefk.learn.lolimot.FusedLoLiMoT` and
:mod:`cablefk.learn.features` compute in numpy (to ~1e-14 relative: its own vectorised ``exp``
and summation order), for one sample or a batch, and releases the GIL so that a batch can
be shared by threads. Without the extension every model falls back to the numpy path.

- :data:`BACKEND` is ``"c"`` or ``"numpy"``: which path this process uses.
- ``CABLEFK_NO_EXTENSION=1`` in the environment forces the numpy path (for comparisons).
- ``CABLEFK_THREADS`` sets the default thread count of batch predictions (default 1, as
  scikit-learn's ``n_jobs``; pass ``threads=`` to choose per call).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cablefk import extensions

FloatArray = NDArray[np.float64]

# None without a C compiler at install time, or with CABLEFK_NO_EXTENSION=1.
_fastfk = extensions.load("cablefk.learn._fastfk")

#: Which FK query path this process uses: ``"c"`` (compiled) or ``"numpy"``.
BACKEND = "numpy" if _fastfk is None else "c"

#: Feature-map codes of the C kernel.
MODES = {"lengths": 0, "trilateration": 1, "trilateration+lengths": 2}

#: Rows below which a batch is not split across threads (thread start-up costs ~50 us).
MIN_ROWS_PER_THREAD = 5000


def build(centre: FloatArray, inv2: FloatArray, W: FloatArray, offsets: NDArray[np.intc],
          kind: str = "lengths", tri: FloatArray | None = None, n_in: int | None = None,
          name: str = "x", positive: bool = False) -> Any | None:
    """The C kernel of fused LoLiMoT arrays behind a feature map, or None without C.

    Args:
        centre, inv2, W, offsets: the arrays of :class:`cablefk.learn.lolimot.FusedLoLiMoT`
            (``(k, p)`` centres and inverse squared widths, ``(k, p + 1)`` local weights,
            ``(outputs + 1,)`` neuron offsets per output).
        kind: the feature map in front (:data:`MODES`); ``"lengths"``: inputs are features.
        tri: ``Trilateration.packed()`` for the other kinds.
        n_in: inputs per sample (cable lengths); default: the feature count.
        name: the input's name in the kernel's error messages.
        positive: refuse an input that is not > 0 (cable lengths: "cable lengths must be
            positive (m)"), one compare per input inside the query.
    """
    if _fastfk is None:
        return None
    n_features = centre.shape[1]
    n = n_features if n_in is None else int(n_in)
    if kind == "lengths" and n != n_features:
        raise ValueError(f"n_in: {n} inputs feed {n_features} features")
    packed = np.zeros(0) if kind == "lengths" else np.asarray(tri, dtype=float)
    return _fastfk.Kernel(MODES[kind], n, packed, np.asarray(offsets).astype(np.intc),
                          np.ascontiguousarray(centre.T),
                          np.ascontiguousarray(-0.5 * inv2.T),
                          np.ascontiguousarray(W.T), name, bool(positive))


def default_threads() -> int:
    """Threads of a batch prediction when none are given: ``CABLEFK_THREADS``, else 1."""
    raw = os.environ.get("CABLEFK_THREADS", "1")
    try:
        threads = int(raw)
    except ValueError:
        raise ValueError(f"CABLEFK_THREADS: expected a positive integer, got {raw!r}") from None
    if threads < 1:
        raise ValueError(f"CABLEFK_THREADS: expected a positive integer, got {raw!r}")
    return threads


def _bounds(m: int, threads: int) -> Sequence[tuple[int, int]]:
    edges = np.linspace(0, m, threads + 1).round().astype(int)
    return list(zip(edges[:-1].tolist(), edges[1:].tolist(), strict=True))


def batch(kernel: Any, X: FloatArray, threads: int | None = None) -> FloatArray:
    """Outputs ``(m, n_out)`` of the C ``kernel`` for rows ``X`` (m, n_in), on ``threads``.

    Rows are split into one contiguous block per thread; each block runs in C without the
    GIL, so the threads run in parallel. The result does not depend on the thread count.
    """
    threads = default_threads() if threads is None else int(threads)
    if threads < 1:
        raise ValueError(f"threads: expected >= 1, got {threads}")
    X = np.ascontiguousarray(X, dtype=np.float64)
    out = np.empty((X.shape[0], kernel.n_out))
    threads = min(threads, max(1, X.shape[0] // MIN_ROWS_PER_THREAD))
    if threads == 1:
        kernel.batch(X, out)
        return out
    with ThreadPoolExecutor(max_workers=threads) as pool:
        jobs = [pool.submit(kernel.batch, X[a:b], out[a:b], a) for a, b in _bounds(len(X),
                                                                                   threads)]
        for job in jobs:
            job.result()  # re-raises the first block's error (rows numbered globally)
    return out
