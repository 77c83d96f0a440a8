#!/usr/bin/env python3
"""The README's results table (issue 34): docs/results/headline.md, copied between markers.

``nfc reproduce --out results`` writes ``results/headline.md``
(:func:`nfc.campaign.reproduce.headline_table`); it is committed as
``docs/results/headline.md`` (docs/results/index.md) and this script puts it into
README.md between :data:`BEGIN` and :data:`END`, so that no number of the README is
typed by hand::

    cp results/headline.md docs/results/headline.md
    .venv/bin/python scripts/readme_table.py

``--check`` changes nothing and exits 1 when the README's table differs from the file
(tests/test_docs.py makes the same check).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
HEADLINE = ROOT / "docs" / "results" / "headline.md"
BEGIN = "<!-- headline: docs/results/headline.md, written by nfc reproduce; scripts/readme_table.py -->"
END = "<!-- /headline -->"


def table(readme_text: str) -> str:
    """The text between :data:`BEGIN` and :data:`END` (each on a line of its own)."""
    head, begin, rest = readme_text.partition(BEGIN + "\n")
    body, end, _ = rest.partition(END)
    if not begin or not end:
        raise ValueError(f"README.md has no lines {BEGIN!r} ... {END!r}")
    return body


def with_table(readme_text: str, headline: str) -> str:
    """``readme_text`` with ``headline`` between the markers."""
    old = table(readme_text)
    return readme_text.replace(BEGIN + "\n" + old + END, BEGIN + "\n" + headline + END, 1)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if README.md's table differs from " + str(HEADLINE))
    args = parser.parse_args(argv)
    text = README.read_text(encoding="utf-8")
    new = with_table(text, HEADLINE.read_text(encoding="utf-8"))
    if args.check:
        return int(new != text)
    if new != text:
        README.write_text(new, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
