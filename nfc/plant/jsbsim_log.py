"""JSBSim's log messages routed to Python's :mod:`logging` (logger ``"jsbsim"``).

JSBSim prints through a logger object that Python may replace; nfc installs
:class:`ForwardingLogger` once, so its messages go where the application's
logging configuration sends them (warnings and errors to stderr by default)
instead of straight to the terminal.  Downgraded to debug: that JSBSim cannot
open a model's own ``<output>`` file -- nfc renames each to the null device,
which JSBSim then refuses at every ``run_ic()`` (the stock c172x has one), and
trimming runs hundreds of them --; and every FATAL message,
which by JSBSim's contract (``LogLevel::FATAL`` in FGLog.h: "an exception will be
thrown") is the text of an exception -- a LogException logs its text again when
it is destroyed -- that nfc reports itself, as the one line of its error.
"""
from __future__ import annotations

import logging

import jsbsim

LOGGER = logging.getLogger("jsbsim")
_LEVELS = {jsbsim.LogLevel.BULK: logging.DEBUG, jsbsim.LogLevel.DEBUG: logging.DEBUG,
           jsbsim.LogLevel.INFO: logging.INFO, jsbsim.LogLevel.WARN: logging.WARNING,
           jsbsim.LogLevel.ERROR: logging.ERROR, jsbsim.LogLevel.FATAL: logging.CRITICAL,
           jsbsim.LogLevel.STDOUT: logging.INFO}
_HARMLESS = ("unable to open the file",)


class ForwardingLogger(jsbsim.FGLogger):
    """Collects a JSBSim message until flushed, then logs it as one record."""

    def __init__(self) -> None:
        super().__init__()
        self._parts: list[str] = []
        self._where = ""

    def set_level(self, level) -> None:
        self.log_level = level
        self._parts.clear()
        self._where = ""

    def file_location(self, filename: str, line: int) -> None:
        self._where = f"{filename}:{line}: "

    def message(self, message: str) -> None:
        self._parts.append(message)

    def flush(self) -> None:
        text = " ".join("".join(self._parts).split())
        self._parts.clear()
        if not text:
            return
        level = _LEVELS.get(self.log_level, logging.INFO)
        if level == logging.CRITICAL or any(h in text for h in _HARMLESS):
            level = logging.DEBUG
        LOGGER.log(level, "%s%s", self._where, text)


_installed = False


def install() -> None:
    """Route JSBSim's messages to :data:`LOGGER` (once per process)."""
    global _installed
    if not _installed:
        jsbsim.set_logger(ForwardingLogger())
        _installed = True
