"""Exact FK of a fitted :class:`cablefk.learn.fk.FKModel`: its learned estimate handed to the
equilibrium solver :func:`cablefk.physics.exact.solve_exact` (which holds the statuses and what
each guarantees), with the model's training domain flagged on every answer.

Units SI: lengths m, poses m and rad.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cablefk.learn.domain import _extrapolated, _training_box
from cablefk.model.robot import check_lengths
from cablefk.physics import exact as _phys
from cablefk.physics.exact import FKSolution, solve_exact

FloatArray = NDArray[np.float64]

def _model_setup(model) -> tuple:
    """``(setup, lo, hi)`` of one query on the compiled path, cached on the model (one
    attribute lookup per query): the robot's capsule
    (:func:`cablefk.physics.exact.compiled_setup`) and the training box of the lengths (None
    for a model whose inputs do not hold the lengths). Rebuilt when the robot, the regressors
    or a solver constant changed."""
    hit = model.__dict__.get("_exact_setup")
    key = _phys.settings_key()
    if (hit is not None and hit[0] is model.robot and hit[1] is model.models[0]
            and hit[2] == key):
        return hit[3]
    lo = hi = None
    if model.features != "trilateration":
        n = model.robot.n_cables
        lo, hi = (np.ascontiguousarray(b[-n:], dtype=float) for b in _training_box(model))
    value = (_phys.compiled_setup(model.robot), lo, hi)
    model.__dict__["_exact_setup"] = (model.robot, model.models[0], key, value)
    return value


def _solve_one_c(model, L: FloatArray) -> FKSolution | None:
    """One ``(n,)`` float64 query on the compiled path with as little Python around it as
    possible (the control loop's call): the same answer as the batch path. None when a length
    is not finite and positive (the caller's checks then raise the error)."""
    setup, lo, hi = _model_setup(model)
    try:
        est = model.predict(L)
    except ValueError:
        return None
    out = _phys.solve_one(setup, model.robot, L, est, lo, hi)
    if out is None or out.extrapolated is not None:
        return out
    return out._replace(extrapolated=bool(_extrapolated(model, L[None])[0]))


def solve(model, lengths: ArrayLike, threads: int | None = None,
          certify: bool | object = False) -> FKSolution:
    """Exact FK of an :class:`cablefk.learn.fk.FKModel` on its own robot (see module doc).

    Args:
        model: a fitted FK model whose file holds its robot.
        lengths: ``(n,)`` or ``(m, n)`` cable lengths, m.
        threads: threads of a batch (the learned estimate and the compiled refinement;
            default :func:`cablefk.learn.kernel.default_threads`).
        certify: also certify each answer globally lowest
            (:func:`cablefk.physics.certify.certify`; a
            :class:`cablefk.physics.certify.CertifyParams` sets its tolerances): fills the
            ``certificate`` and ``certified`` fields (about a millisecond per query).

    Returns:
        :class:`FKSolution`; per-query fields are squeezed for ``(n,)`` lengths.
    """
    out = _solve(model, lengths, threads)
    if certify is False or certify is None:
        return out
    return _with_certificates(model, lengths, out, certify)


def _with_certificates(model, lengths: ArrayLike, out: FKSolution, certify: object
                       ) -> FKSolution:
    """``out`` with the certificate of each query and whether the answer attains it."""
    from cablefk.physics.certify import Certifier, CertifyParams

    params = certify if isinstance(certify, CertifyParams) else CertifyParams()
    certifier = Certifier(model.robot, params)
    L = np.asarray(lengths, dtype=float)
    one = L.ndim == 1
    certs = certifier.certify_many(np.atleast_2d(L))
    pose = np.atleast_2d(out.pose)
    status = np.atleast_1d(out.status)
    ok = np.array([c.solved and s in ("exact", "neutral")
                   and p[2] <= c.lower_bound + params.tol
                   for c, s, p in zip(certs, status, pose, strict=True)])
    return out._replace(certificate=certs[0] if one else certs,
                        certified=bool(ok[0]) if one else ok)


def _solve(model, lengths: ArrayLike, threads: int | None) -> FKSolution:
    if model.robot is None:
        raise ValueError("model: the FK model holds no robot, so its lengths cannot be solved "
                         "exactly; fit it with robot=Robot(...) or load a model file saved "
                         "with one")
    if (_phys.BACKEND == "c" and type(lengths) is np.ndarray and lengths.dtype == np.float64
            and lengths.shape == (model.robot.n_cables,) and model.models):
        # Fast path (control loop): one float64 length set, checked in C (a length that is
        # not finite and positive, or a strided array, goes on to the checks below).
        one = _solve_one_c(model, lengths)
        if one is not None:
            return one
    model._check_fitted()
    L = check_lengths(lengths, model.robot.n_cables, "lengths", max_ndim=2)
    if L.ndim == 1 and _phys.BACKEND == "c":
        one = _solve_one_c(model, np.ascontiguousarray(L, dtype=float))
        if one is not None:
            return one
    if L.ndim == 1:
        estimate = model.predict(L)[None]
        out = solve_exact(model.robot, L[None], estimate, backend="numpy")
        return FKSolution(out["pose"][0], out["tension"][0], out["taut"][0],
                          float(out["residual"][0]), str(out["status"][0]), estimate[0],
                          bool(_extrapolated(model, L[None])[0]))
    from cablefk.learn.kernel import default_threads

    threads = default_threads() if threads is None else int(threads)
    estimate = model.predict(L, threads)
    out = solve_exact(model.robot, L, estimate, threads=threads)
    return FKSolution(out["pose"], out["tension"], out["taut"], out["residual"], out["status"],
                      estimate, _extrapolated(model, L))
