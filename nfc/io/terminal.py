"""Text bound for a terminal (issue 35).

What nfc prints carries names, paths, keys and values from the user's files and
arguments, and a terminal acts on control characters instead of showing them: ESC
starts the sequences that clear the screen or set the window title, a carriage
return overwrites the line, a bidirectional override reorders what follows.  Every
line nfc prints passes :func:`printable` once, at the print boundary (the command
line's ``say`` and, for log records, :class:`TerminalHandler`), so no message need
think of it.
"""
from __future__ import annotations

import logging
import sys
import unicodedata

#: Unicode categories a terminal acts on or cannot show: controls (C0, DEL, C1),
#: format characters (bidirectional overrides, zero widths), lone surrogates (the
#: undecodable bytes of a file name, which would not even encode) and the line and
#: paragraph separators.
_NOT_SHOWN = frozenset({"Cc", "Cf", "Cs", "Zl", "Zp"})


def printable(text, keep: str = "\n\t") -> str:
    """``str(text)`` with every character of :data:`_NOT_SHOWN` but those of ``keep``
    written as its escape ``\\uXXXX`` (a pair of them beyond the BMP, the form JSON
    reads): shown, never acted on.  Text that is all printable is returned as is."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(ch if ch in keep or unicodedata.category(ch) not in _NOT_SHOWN
                   else _escaped(ch) for ch in text)


def _escaped(ch: str) -> str:
    code = ord(ch)
    if code > 0xFFFF:  # a UTF-16 surrogate pair
        code -= 0x10000
        return f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}"
    return f"\\u{code:04x}"


class TerminalHandler(logging.Handler):
    """What :mod:`logging` does when the application configured nothing (its last
    resort: warnings and worse, the message alone, to the current ``sys.stderr``),
    each record through :func:`printable`: JSBSim's messages quote the model's files."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)

    def emit(self, record: logging.LogRecord) -> None:
        try:
            sys.stderr.write(printable(self.format(record)) + "\n")
            sys.stderr.flush()
        except Exception:  # noqa: BLE001 - logging's own contract
            self.handleError(record)


def install_terminal_handler() -> logging.Handler | None:
    """Add a :class:`TerminalHandler` to the root logger if it has no handler (the
    application configured no logging), and return it (None if one was there)."""
    root = logging.getLogger()
    if root.handlers:
        return None
    handler = TerminalHandler()
    root.addHandler(handler)
    return handler
