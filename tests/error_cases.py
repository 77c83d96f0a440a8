"""Invalid-file test cases mark the line their error is on with ``# <- error``."""
from __future__ import annotations

ERROR_MARKER = "# <- error"


def marked_line(path) -> int:
    """The 1-based line of ``path`` that carries :data:`ERROR_MARKER`."""
    lines = path.read_text(encoding="utf-8").splitlines()
    return next(number for number, line in enumerate(lines, start=1) if ERROR_MARKER in line)
