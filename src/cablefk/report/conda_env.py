"""The workflow's conda environment, written from ``requirements.lock``.

Every rule names one conda environment (``conda:`` in ``workflow/rules/*.smk``), so that
``snakemake --sdm conda`` builds the rules' software on a machine without the project's
``.venv`` (a cluster node, say) and ``snakemake --lint`` finds each rule's software
documented. The environment is the lock itself: Python and a C compiler from conda-forge,
every Python package at the exact pin of ``requirements.lock`` through pip, so the two
never disagree (``tests/test_conda_env.py`` checks that the committed file is what
:func:`render` makes of the lock). Regenerate after a lock change::

    python -m cablefk.report.conda_env requirements.lock workflow/envs/cablefk.yaml
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cablefk.files import write_text

PYTHON = "3.11"


def pins(lock_text: str) -> list[str]:
    """The ``name==version`` lines of a pip lock, in their order (comments and blanks dropped).

    Raises ValueError on a line that is not an exact pin: a range would let conda and the
    venv resolve different versions.
    """
    out = []
    for number, raw in enumerate(lock_text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        name, sep, version = (part.strip() for part in line.partition("=="))
        if not (sep and name and version) or any(c in version for c in "<>=!~,;"):
            raise ValueError(f"lock line {number}: {raw!r} is not an exact pin 'name==version'; "
                             "fix: pin it exactly, as pip freeze writes it")
        out.append(f"{name}=={version}")
    return out


def render(lock_text: str, python: str = PYTHON) -> str:
    """The conda environment file (YAML text) for the pins in ``lock_text``."""
    lines = [
        "# Generated from requirements.lock by `python -m cablefk.report.conda_env "
        "requirements.lock workflow/envs/cablefk.yaml`:",
        "# edit the lock, not this file (tests/test_conda_env.py checks they agree).",
        "# The jobs import the repository's own src/ (workflow/rules/common.smk puts it on",
        "# PYTHONPATH under --sdm conda); the C compiler is for the optional FK kernels.",
        "name: cablefk",
        "channels:",
        "  - conda-forge",
        "  - nodefaults",
        "dependencies:",
        f"  - python={python}",
        "  - pip",
        "  - c-compiler",
        "  - pip:",
    ]
    lines += [f"    - {pin}" for pin in pins(lock_text)]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cablefk.report.conda_env",
                                     description="Write the conda environment of the workflow "
                                                 "from the pip lock.")
    parser.add_argument("lock", help="requirements.lock")
    parser.add_argument("env", help="the environment file to write (workflow/envs/cablefk.yaml)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 when the file differs from the lock")
    args = parser.parse_args(argv)
    text = render(Path(args.lock).read_text())
    if args.check:
        env = Path(args.env)
        if not env.exists() or env.read_text() != text:
            print(f"{args.env} is not the lock's environment: rerun without --check",
                  file=sys.stderr)
            return 1
        return 0
    write_text(text, args.env)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
