"""Typed errors of nfc.

Every error is an :class:`NfcError` and also the built-in exception it
specialises, so callers can catch either.  The command line prints the message
of an :class:`NfcError` as one line and exits non-zero.
"""


def one_line(text) -> str:
    """``str(text)`` with every run of white space, newlines included, as one space:
    how the command line prints a message."""
    return " ".join(str(text).split())


class NfcError(Exception):
    """Base class of all errors raised on purpose by nfc."""


class ConfigError(NfcError, ValueError):
    """A configuration file or argument is invalid (key, value, file, line).

    ``source`` is the file, ``line`` the 1-based line and ``key`` the dotted
    path of the offending key (e.g. ``faults[0].scale``), each ``None`` when
    not known, so that callers need not parse the message.
    """

    def __init__(self, message: str = "", *, source: str | None = None,
                 line: int | None = None, key: str | None = None):
        super().__init__(message)
        self.source = source
        self.line = line
        self.key = key


class ScenarioError(ConfigError):
    """A scenario file is invalid."""


class ProfileError(ConfigError):
    """An aircraft profile is invalid or names an aircraft that cannot be loaded."""


class TrimError(NfcError, RuntimeError):
    """A flight condition cannot be trimmed; the message says why."""


class EnvelopeError(NfcError, RuntimeError):
    """The simulation left the range of the aerodynamic data (or diverged).

    ``time_s`` is the simulation time at which it happened.
    """

    def __init__(self, message: str, time_s: float):
        super().__init__(message)
        self.time_s = time_s


class DesignError(NfcError, RuntimeError):
    """A controller cannot be designed (e.g. the design point is not stabilisable)."""


class HyperParameterError(ConfigError):
    """A network or controller hyper-parameter is invalid."""


class OutputError(NfcError, OSError):
    """An output directory cannot be used: it is in use by another nfc process, holds
    files nfc did not write, or is no place for outputs (the current directory, ``''``)."""


class WorkerError(NfcError, RuntimeError):
    """Workers of a sweep were lost (a process killed, a cluster gone); the runs
    finished before are kept."""


class ControllerError(NfcError, RuntimeError):
    """A user's controller broke its contract (:mod:`nfc.control.protocol`): one of
    its calls raised (``SystemExit`` included), or it returned a command or a summary
    that is not what the contract asks for.  The message names the controller, the
    call and the frame."""
