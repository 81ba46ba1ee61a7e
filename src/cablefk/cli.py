"""The ``cablefk`` command line: answer an FK query from a shell.

    cablefk fk results/fk_model.json 0.39 0.40 0.41 0.40

prints the pose of the end-effector for the given cable lengths (m): x, y, z in mm and
alpha, beta, gamma in deg (``--si`` for m and rad, ``--json`` for a JSON object in SI units),
and flags an answer outside the model's domain (exit 3, or 4 where no pose has the lengths).

    cablefk run figures/fig13_tracking_errors.png --cores 2 --configfile my.yaml

runs snakemake after checking what it would refuse with a traceback: config files (missing,
empty, duplicate keys, a target written after --configfile) and --config overrides.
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
    run = sub.add_parser("run", help="snakemake with its config files and --config overrides "
                         "checked first (a clear message instead of a traceback)",
                         prefix_chars="+")  # every argument goes to snakemake
    run.add_argument("snakemake_args", nargs=argparse.REMAINDER,
                     help="arguments of snakemake, e.g. figures/fig13_tracking_errors.png "
                          "--cores 2 --configfile my.yaml")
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


#: Exit status of an answer the model cannot vouch for (:class:`cablefk.learn.fk.Domain`):
#: outside the training box or far from the training set, and no pose at all exists.
EXIT_EXTRAPOLATED = 3
EXIT_INFEASIBLE = 4


def checked_pose_for(model_path: str, lengths: Sequence[float]):
    """``(pose, domain)``: the pose ``(6,)`` (m, rad) the model file gives for ``lengths``
    (m), every input checked, and its :class:`cablefk.learn.fk.Domain`.

    Raises:
        ValueError: the model file is missing or damaged, or the lengths are the wrong count,
            not positive or not finite; the message names the file or the argument.
    """
    model = FKModel.load(model_path)
    checked = check_lengths(np.array(lengths, dtype=float), model.n_cables, "lengths",
                            max_ndim=1)
    pose, domain = model.predict_checked(checked)
    if not np.all(np.isfinite(pose)) and not domain.extrapolated:
        raise ValueError(f"{model_path}: the model gives a non-finite pose {pose.tolist()}; "
                         "the file is damaged: write the model again")
    return pose, domain


def pose_for(model_path: str, lengths: Sequence[float]) -> np.ndarray:
    """The pose ``(6,)`` (m, rad) of :func:`checked_pose_for`, without its domain."""
    return checked_pose_for(model_path, lengths)[0]


def exit_status(domain) -> int:
    """0 for an answer inside the model's domain, else :data:`EXIT_INFEASIBLE` or
    :data:`EXIT_EXTRAPOLATED`."""
    if domain.infeasible:
        return EXIT_INFEASIBLE
    return EXIT_EXTRAPOLATED if domain.extrapolated else 0


def format_domain(domain) -> list[str]:
    """The flag lines of an answer (empty inside the domain)."""
    if not domain.extrapolated:
        return []
    head = ("no pose has these lengths; the numbers above are not an answer"
            if domain.infeasible else "the model extrapolates; the numbers above may be far "
            "off")
    return [f"domain = extrapolated: {head}"] + [f"  - {r}" for r in domain.reasons()]


def format_solution(sol, si: bool = False, as_json: bool = False) -> str:
    """An exact FK answer (:class:`cablefk.physics.exact.FKSolution`): pose, status, tensions."""
    if as_json:
        def num(v: float) -> float | None:  # strict JSON has no NaN: null
            return float(v) if np.isfinite(v) else None

        return json.dumps({**{o: num(v) for o, v in zip(OUTPUTS, sol.pose, strict=True)},
                           "status": sol.status, "tension_n": [num(t) for t in sol.tension],
                           "taut": [bool(t) for t in sol.taut], "residual": num(sol.residual),
                           "extrapolated": sol.extrapolated})
    tensions = ", ".join(f"{t:.4f}" for t in np.atleast_1d(sol.tension))
    lines = [format_pose(sol.pose, si=si), f"status = {sol.status}",
             f"tension = [{tensions}] N"]
    if sol.extrapolated:
        lines.append("note: the lengths lie outside the model's training domain (the learned "
                     "estimate was extrapolated)")
    return "\n".join(lines)


#: Options of snakemake that take config files, and that take ``name=value`` overrides.
_CONFIGFILE_OPTIONS = ("--configfile", "--configfiles")
_CONFIG_OPTIONS = ("--config", "-C")
_CONFIG_SUFFIXES = (".yaml", ".yml", ".json")


def _option_values(argv: Sequence[str], names: Sequence[str]) -> list[tuple[str, str]]:
    """``(option, value)`` of every value given to one of ``names`` (``--opt a b`` and
    ``--opt=a``; the values run to the next word starting with ``-``)."""
    out, current = [], None
    for word in argv:
        head, eq, tail = word.partition("=")
        if word.startswith("-") and head in names and eq:
            out.append((head, tail))
            current = None
        elif word in names:
            current = word
        elif word.startswith("-"):
            current = None
        elif current is not None:
            out.append((current, word))
    return out


def snakemake_arg_problems(argv: Sequence[str]) -> list[str]:
    """What snakemake would refuse with a traceback (or misread) in its command line: config
    files that are missing, empty, duplicate a key or are no config at all (a target written
    after ``--configfile``), and ``--config`` overrides that are not ``name=value``."""
    from cablefk.model.config import ConfigError, read_config_file

    lines = []
    for option, value in _option_values(argv, _CONFIGFILE_OPTIONS):
        if not value.lower().endswith(_CONFIG_SUFFIXES):
            lines.append(f"{option} {value}: not a config file (.yaml, .yml or .json); "
                         f"snakemake reads every word after {option} as a config file: put the "
                         "targets first (cablefk run TARGET ... --configfile a.yaml)")
            continue
        try:
            read_config_file(value)
        except ConfigError as exc:
            lines.append(f"{option} {exc}")
    for option, value in _option_values(argv, _CONFIG_OPTIONS):
        name, eq, rest = value.partition("=")
        if not eq:
            lines.append(f"{option} {value}: expected name=value (e.g. {option} {value}=3); "
                         "snakemake takes no bare key")
        elif "." in name and name.replace(".", "_").isidentifier():
            section, _, key = name.partition(".")
            lines.append(f"{option} {value}: snakemake overrides only top-level keys (no dotted "
                         f"paths) and reads the values inside a nested override "
                         f"({section}={{...}}) as text; write the override in a file: "
                         f"--configfile over.yaml holding '{section}: {{{key}: {rest}}}'")
        elif not name.isidentifier():
            lines.append(f"{option} {value}: {name!r} is not a config key (a top-level name "
                         "such as seed or robot, then =value)")
    return lines


def run_snakemake(argv: Sequence[str]) -> int:
    """``snakemake ARGV`` (the one beside this Python) after :func:`snakemake_arg_problems`:
    each problem printed as one line and exit 2 instead of a traceback."""
    import subprocess
    from pathlib import Path

    problems = snakemake_arg_problems(argv)
    for line in problems:
        print(f"cablefk run: error: {line}", file=sys.stderr)
    if problems:
        return 2
    exe = Path(sys.executable).with_name("snakemake")
    return subprocess.call([str(exe) if exe.exists() else "snakemake", *argv])


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``cablefk`` console script; returns the exit status.

    A user error (bad file, bad lengths) prints one line to stderr and returns 2, as argparse
    does for a bad command line; no traceback. An answer outside the model's domain is printed
    with its flags and returns :data:`EXIT_EXTRAPOLATED` (3), or :data:`EXIT_INFEASIBLE` (4)
    where no pose has the lengths (e.g. lengths in mm instead of m are outside the box).
    ``--exact`` prints the solver's status (``infeasible`` is proved there) and returns 0.
    """
    args = _parser().parse_args(argv)
    if args.command == "run":
        return run_snakemake(args.snakemake_args)
    try:
        model = FKModel.load(args.model)
        lengths = check_lengths(np.array(args.lengths, dtype=float), model.n_cables,
                                "lengths", max_ndim=1)
        if args.exact:
            sol = model.solve(lengths)
            pose, domain = sol.pose, model.domain(lengths, sol.estimate)
        else:
            sol, (pose, domain) = None, model.predict_checked(lengths)
            if not np.all(np.isfinite(pose)) and not domain.extrapolated:
                raise ValueError(f"{args.model}: the model gives a non-finite pose "
                                 f"{pose.tolist()}; the file is damaged: write the model again")
    except (ValueError, OSError, RecursionError) as exc:
        message = (f"{args.model}: nested too deeply to be an FK model file"
                   if isinstance(exc, RecursionError) else " ".join(str(exc).split()))
        print(f"cablefk fk: error: {message}", file=sys.stderr)
        return 2
    if args.json:
        body = (json.loads(format_solution(sol, as_json=True)) if sol is not None
                else {o: (float(v) if np.isfinite(v) else None)
                      for o, v in zip(OUTPUTS, pose, strict=True)})
        body["domain"] = domain.to_dict()
        print(json.dumps(body))
    else:
        print(format_solution(sol, si=args.si) if sol is not None
              else format_pose(pose, si=args.si))
        for line in format_domain(domain):
            print(line)
    # --exact answers with its own status ("infeasible" is a proof, not a guess): exit 0.
    return 0 if sol is not None else exit_status(domain)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
