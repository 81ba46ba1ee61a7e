"""The ``cablefk`` command line: answer an FK query from a shell.

    cablefk fk results/fk_model.json 0.39 0.40 0.41 0.40

prints the pose of the end-effector for the given cable lengths (m): x, y, z in mm and
alpha, beta, gamma in deg (``--si`` for m and rad, ``--json`` for a JSON object in SI units).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

import numpy as np

from cablefk.learn.fk import DISPLAY, OUTPUTS, UNITS, FKModel
from cablefk.model.robot import check_lengths


def _plain(text: str) -> str:
    """``text`` without reST inline-literal marks (a shell's help shows plain text)."""
    return text.replace("``", "")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cablefk", description=_plain(__doc__.split("\n")[0]))
    sub = parser.add_subparsers(dest="command", required=True)
    fk = sub.add_parser("fk", help="pose of the end-effector for given cable lengths")
    fk.add_argument("model", help="FK model file (JSON), e.g. results/fk_model.json")
    fk.add_argument("lengths", nargs="+", type=float, help="cable lengths in m, in cable order")
    fk.add_argument("--exact", action="store_true",
                    help="refine to the exact equilibrium (FKModel.solve): pose, status, tensions")
    fmt = fk.add_mutually_exclusive_group()
    fmt.add_argument("--si", action="store_true", help="print m and rad instead of mm and deg")
    fmt.add_argument("--json", action="store_true", help="print a JSON object (m, rad)")
    return parser


def format_pose(pose: Sequence[float], si: bool = False) -> str:
    """One line per coordinate, ``name = value unit`` (mm/deg, or m/rad with ``si``)."""
    lines = []
    for name, value, unit in zip(OUTPUTS, pose, UNITS, strict=True):
        shown, factor = (unit, 1.0) if si else DISPLAY[name]
        lines.append(f"{name:<5} = {value * factor:12.6f} {shown}")
    return "\n".join(lines)


def pose_for(model_path: str, lengths: Sequence[float]) -> np.ndarray:
    """The pose ``(6,)`` (m, rad) the model file gives for ``lengths`` (m), every input checked.

    Raises:
        ValueError: the model file is missing or damaged, or the lengths are the wrong count,
            not positive or not finite; the message names the file or the argument.
    """
    model = FKModel.load(model_path)
    # Checked here, not left to predict(): its one-sample fast path (the control loop's)
    # leaves the sign of the lengths to the caller.
    checked = check_lengths(np.array(lengths, dtype=float), model.n_cables, "lengths",
                            max_ndim=1)
    pose = model.predict(checked)
    if not np.all(np.isfinite(pose)):
        raise ValueError(f"{model_path}: the model gives a non-finite pose {pose.tolist()}; "
                         "the file is damaged: write the model again")
    return pose


def format_solution(sol, si: bool = False, as_json: bool = False) -> str:
    """An exact FK answer (:class:`cablefk.physics.exact.FKSolution`): pose, status, tensions."""
    if as_json:
        def num(v: float) -> float | None:  # strict JSON has no NaN: null
            return float(v) if np.isfinite(v) else None

        return json.dumps({**{o: num(v) for o, v in zip(OUTPUTS, sol.pose, strict=True)},
                           "status": sol.status, "tension_n": [num(t) for t in sol.tension],
                           "taut": [bool(t) for t in sol.taut], "residual": num(sol.residual),
                           "extrapolated": sol.extrapolated})
    tensions = ", ".join(f"{t:.4f}" for t in sol.tension)
    lines = [format_pose(sol.pose, si=si), f"status = {sol.status}",
             f"tension = [{tensions}] N"]
    if sol.extrapolated:
        lines.append("note: the lengths lie outside the model's training domain (the learned "
                     "estimate was extrapolated)")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``cablefk`` console script; returns the exit status.

    A user error (bad file, bad lengths) prints one line to stderr and returns 2, as argparse
    does for a bad command line; no traceback.
    """
    args = _parser().parse_args(argv)
    try:
        if args.exact:
            model = FKModel.load(args.model)
            sol = model.solve(check_lengths(np.array(args.lengths, dtype=float),
                                            model.n_cables, "lengths", max_ndim=1))
            pose = sol.pose
        else:
            sol, pose = None, pose_for(args.model, args.lengths)
    except (ValueError, OSError) as exc:
        message = " ".join(str(exc).split())  # one line, whatever the message holds
        print(f"cablefk fk: error: {message}", file=sys.stderr)
        return 2
    if sol is not None:
        print(format_solution(sol, si=args.si, as_json=args.json))
    elif args.json:
        print(json.dumps(dict(zip(OUTPUTS, map(float, pose), strict=True))))
    else:
        print(format_pose(pose, si=args.si))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
