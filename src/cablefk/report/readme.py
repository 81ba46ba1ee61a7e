"""Keep the README's generated blocks equal to the pipeline's outputs.

A block is delimited by ``<!-- begin:NAME -->`` and ``<!-- end:NAME -->``; its content is the
text of a file the pipeline wrote (for instance the headline table ``reports/headline.md``).
``make reproduce`` runs ``python -m cablefk.report.readme README.md NAME=path ...`` after the
pipeline; a test checks that the committed README matches the committed reports.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

from cablefk.files import write_text


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(rf"(<!-- begin:{re.escape(name)} -->\n)(.*?)(<!-- end:{re.escape(name)} -->)",
                      re.DOTALL)


def block(text: str, name: str) -> str:
    """The current content of block ``name`` in ``text``; KeyError when it is absent."""
    match = _pattern(name).search(text)
    if match is None:
        raise KeyError(f"README has no block '{name}' (<!-- begin:{name} --> ... end)")
    return match.group(2)


def splice(text: str, name: str, content: str) -> str:
    """``text`` with block ``name`` replaced by ``content`` (newline-terminated)."""
    block(text, name)
    content = content if content.endswith("\n") else content + "\n"
    return _pattern(name).sub(lambda m: m.group(1) + content + m.group(3), text, count=1)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m cablefk.report.readme")
    parser.add_argument("readme")
    parser.add_argument("blocks", nargs="+", help="NAME=path of the file whose text fills it")
    args = parser.parse_args(argv)
    path = Path(args.readme)
    text = path.read_text()
    for item in args.blocks:
        name, _, source = item.partition("=")
        text = splice(text, name, Path(source).read_text())
    write_text(text, path)  # atomic: an interrupted splice never leaves half a README


if __name__ == "__main__":
    main()
