"""Issue 8: property-based fuzzing of every input file through the command line.

Each example takes a shipped document -- a scenario (``scenarios/*.yaml``), a
sweep or suite (``scenarios/sweeps/``, ``scenarios/suites/``) or an aircraft
profile (``aircraft/*.yaml``) -- and mutates it: a value replaced by one of
another type, a huge, tiny, negative, NaN or infinite number, a long or odd
string (unicode, path separators, ``..``, format braces ``{x.__class__}``,
control characters but NUL, shipped names, JSBSim property names); a key
deleted, renamed or added; a value nested in a list or mapping, copied from
elsewhere in the document or shared with it (a YAML anchor and alias), or
replaced by aliases of aliases (the "billion laughs").  Then its text: a line
duplicated (duplicate keys) or deleted, a tag, anchor, alias or merge key
inserted, the text grown beyond the size limit, truncated, or random bytes
written into it.  The document is written to a fresh directory and run
through the real command line, from a fresh working directory:

* a scenario: ``nfc run DOC --out OUT``, some with ``--controller p``;
* a sweep: ``nfc sweep DOC --out OUT --workers 1 --no-plots --quiet``, its base
  scenario written beside it (sometimes mutated too);
* a profile: ``nfc trim --aircraft PROFILE --vt-mps V --alt-m 1000``, or a short
  ``nfc run`` of a scenario flying it (``aircraft: PROFILE``).

Runs are kept short: in documents that still look valid, ``duration_s`` is at
most 2 s, a sweep has at most two samples and two controllers.

The property (:func:`check`): the command succeeds -- exit 0, or 3 for a run
that left the data's range (``nfc: run incomplete: ...``) -- with its outputs
in OUT, or exits 2 with exactly one stderr line ``nfc: error: ...`` (after any
``nfc: note: ...``) and no OUT; never a traceback, another exit code, a signal
(an abort), a file written outside OUT (the example's directory, the working
directory among it, the shipped files and JSBSim's, compared before and after),
or a run longer than :data:`TIMEOUT_S`, or beyond :data:`RUN_MEMORY_BYTES`.

A run is made one of three ways (:data:`MODES`): in this process
(:func:`nfc.cli.main`, stdout and stderr captured: repeated calls in one
process), in a fork of this process (as fast, and safe from aborts -- JSBSim
ends the process on some C++ exceptions --; stdout and stderr are the child's
file descriptors, so JSBSim's own output and printed warnings count), or in a
fresh ``python -m nfc.cli`` process (imports and the exit path too).

Budget: by default each kind runs its :data:`CI_EXAMPLES`, derandomized (the
same examples every time; about a minute in all on 2 cores).
``NFC_FUZZ_EXAMPLES=N`` runs N random examples of each kind instead; a
failure prints the shrunk example and the blob that reproduces it::

    NFC_FUZZ_EXAMPLES=2000 .venv/bin/python -m pytest tests/test_fuzz.py

Memory: this process is capped at :data:`TEST_MEMORY_BYTES` of address space
while the examples run, each forked or fresh run at :data:`RUN_MEMORY_BYTES`.
"""
from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import logging
import math
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback
import warnings
from collections.abc import Iterator
from pathlib import Path

import jsbsim
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from ruamel.yaml import YAML

from nfc.cli import main
from nfc.config.sweepfile import THRESHOLD_METRICS
from nfc.control.settings import SETTINGS_PARTS, ControllerSettings
from nfc.plant.faults import FAULT_CLASSES
from nfc.resources import AIRCRAFT_ROOT, LEDGER_NAME

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
LONG_EXAMPLES = int(os.environ.get("NFC_FUZZ_EXAMPLES", "0"))
#: Examples of each kind in the bounded (CI) mode.
CI_EXAMPLES = {"scenario": 40, "sweep": 16, "profile": 40}
#: Longest run [s]; a longer one is a hang.
TIMEOUT_S = 60.0
#: How a run is made, drawn per example: mostly in this process or a fork of it.
MODES = ("inprocess", "inprocess", "fork", "fork", "fork", "subprocess")
#: Largest valid-looking duration and sweep dimensions kept.
MAX_DURATION_S = 2.0
MAX_CONTROLLERS = 2
MAX_FIRST_VALUES = 2
#: Address space of the test process, and what each run may add to the address space
#: it starts with (a fork: this process's; a fresh process: none) [bytes]: a generated
#: document that makes something allocate without bound fails its run, not the machine.
TEST_MEMORY_BYTES = 8 << 30
RUN_MEMORY_BYTES = 3 << 30
#: Directories no run may write into, besides its example's: the shipped files and
#: JSBSim's (its executive writes state files there).
WATCHED = (ROOT / "aircraft", SCENARIOS, Path(jsbsim.get_default_root_dir()))
#: Trim speed per shipped profile [m/s] (the c172x cannot fly 152.4 m/s).
TRIM_SPEED_MPS = {"f16_tp1538": 152.4, "c172x": 50.0}


def _fuzz_settings(kind: str):
    examples = LONG_EXAMPLES or CI_EXAMPLES[kind]
    return settings(max_examples=examples, deadline=None, derandomize=not LONG_EXAMPLES,
                    database=None, print_blob=True,
                    suppress_health_check=list(HealthCheck))


# ------------------------------------------------------------------ seeds
def _load(path: Path):
    return YAML(typ="safe", pure=True).load(path.read_text(encoding="utf-8"))


def _documents(*patterns: str) -> list[Path]:
    return sorted(p for pattern in patterns for p in SCENARIOS.glob(pattern))


# The ledger of draws (nfc.config.ledger) is neither a scenario nor a sweep file.
_SCENARIO_FILES = [p for p in _documents("*.yaml", "suites/*.yaml") if p.name != LEDGER_NAME]
SCENARIO_SEEDS = [p for p in _SCENARIO_FILES if "base" not in _load(p)]
SWEEP_SEEDS = _documents("sweeps/*.yaml") + [p for p in _SCENARIO_FILES if "base" in _load(p)]
PROFILE_SEEDS = sorted((ROOT / "aircraft").glob("*.yaml"))
SEEDS = {p: _load(p) for p in SCENARIO_SEEDS + SWEEP_SEEDS + PROFILE_SEEDS}


def _keys_of(node) -> Iterator[str]:
    if isinstance(node, dict):
        for key, value in node.items():
            yield key
            yield from _keys_of(value)
    elif isinstance(node, list):
        for value in node:
            yield from _keys_of(value)


# ------------------------------------------------------------ odd values
HUGE_INT = 10 ** 400
NUMBERS = (0, 1, -1, 2, 3.0, 0.5, -0.0, 1e-9, 5e-324, -5e-324, 1e-300, 1e6, 1e9, -1e9,
           2 ** 31, 2 ** 53 + 1, 2 ** 63, -2 ** 63 - 1, 2 ** 64, 10 ** 30, HUGE_INT, -HUGE_INT,
           1e308, -1e308, sys.float_info.max, math.inf, -math.inf, math.nan)
#: Names a document may use (so a mutation can put a valid name in the wrong place).
NAMES = ("trim", "grid", "none", "p", "rbf", "grbf", "grbf_paper", "p_sched", "grbf_sched",
         "step", "linear", "smooth", "elevator", "aileron", "rudder", "deg", "rad", "norm",
         "jsbsim", "f16_tp1538", "c172x", "stability_axis_roll", "sweeps/delta_b",
         "qbar_pa", "vt_mps", "project", "freeze", "rate", "ignore", "full", "sharp",
         *(cls.model_fields["type"].default for cls in FAULT_CLASSES))
#: Sweep parameter paths, good and bad.
PATHS = ("initial.vt_mps", "initial.alt_m", "initial.psi_deg", "initial.x", "duration_s",
         "faults[0].scale", "faults[0].time_s", "faults[1].scale", "faults[9].scale",
         "faults[0].delta_b[0][0]", "faults[0].delta_b[5][5]", "faults[0].surface",
         "faults[0].direction[0]", "commands.alpha_deg.scale", "commands.beta_deg.scale",
         "commands.mu_dot_dps.scale", "grbf.window", "grbf.learning_rate", "grbf.max_neurons",
         "rbf.width", "design.vt_mps", "design.Q", "schedule.alt_m", "input_scale[0]",
         "input_scale[5]", "input_scale[99]", "maneuver.alpha_deg", "faults[01].scale",
         "a.b", "[0]", "faults.0", "faults[-1].scale")
#: Strings of the kinds that break readers: paths, format braces, control characters.
STRINGS = ("", " ", ".", "..", "../..", "/", "//", "./x", "a/b", "../../../../etc/passwd",
           "/dev/zero", "/dev/null", "/proc/self/mem", "/tmp", "~", "$HOME", "%s%n", "%(x)s",
           "{x.__class__}", "{0}", "{}", "{", "}", "{{", "{surface}", "{surface!r}",
           "{surface:>999999999}", "{to}-from-{from}", "{term}", "{from}", "\\", "é", "日本語", "\u202e", "\U0001F680", "\t", "\r", "\x1b[2J", "\x07",
           "\x7f", "a\nb", "a\rb", "\x85", "\u2028", "\ufeff", "  lead", "trail ", "nan",
           "inf", ".inf", "1e999", "0x10", "yes", "on", "null", "true", "- x", "a: b", "#",
           "&a", "*a", "!!str", "f16_tp1538.yaml", "aircraft/c172x.yaml", "x.yaml",
           "../stability_axis_roll.yaml", "os:system", "os:getcwd", "builtins:object",
           "nfc.cli:main", "nfc.control.controller:ProportionalController",
           "examples.pid_controller:PidController", "x.py:C", "../../x.py:C", ":", "a:",
           ":b")
#: JSBSim property names: the executive's actions, the models' own, and bad ones.
PROPERTIES = ("simulation/do_simple_trim", "simulation/do_linearization", "simulation/reset",
              "simulation/terminate", "simulation/pause", "simulation/write-state-file",
              "simulation/force-output", "simulation/jsbsim-debug", "simulation/randomseed",
              "simulation/dt", "simulation/sim-time-sec", "simulation/frame",
              "simulation/integrator/rate/rotational", "simulation/integrator/position/rotational",
              "forces/hold-down", "propulsion/set-running", "propulsion/refuel",
              "propulsion/magneto_cmd", "fcs/elevator-cmd-deg", "fcs/aileron-pos-deg",
              "fcs/throttle-cmd-norm", "fcs/{surface}-stuck", "fcs/effectiveness/{to}-from-{from}",
              "aero/scale/{term}", "inertia/pointmass-weight-lbs[0]",
              "inertia/pointmass-weight-lbs[99]", "metrics/xcg-mac", "aero/alpha-deg",
              "ic/vt-kts", "ic/h-sl-ft", "atmosphere/wind-north-fps", "velocities/vt-fps",
              "position/h-sl-ft", "x", "x[1]", "a/b/c", "a..b", "a/./b", "a/../b", "_/-",
              "fcs/x[999999999999999999999]", "/fcs/elevator-cmd-deg", "fcs//x")
KEYS = tuple(sorted({key for doc in SEEDS.values() for key in _keys_of(doc)}
                    | set(ControllerSettings.model_fields)
                    | {name for part in SETTINGS_PARTS.values() for name in part.model_fields}
                    | {name for cls in FAULT_CLASSES for name in cls.model_fields}
                    | set(THRESHOLD_METRICS) | {"maneuver", "split", "set", "<<"}))

_text = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
                max_size=40)
_long = st.sampled_from((300, 100_000, 1_100_000)).map(lambda n: "x" * n)  # made when drawn
strings = st.one_of(st.sampled_from(NAMES), st.sampled_from(PATHS), st.sampled_from(STRINGS),
                    st.sampled_from(PROPERTIES), _text, _long)
numbers = st.one_of(st.sampled_from(NUMBERS), st.integers(), st.floats())
scalars = st.one_of(numbers, numbers, strings, st.booleans(), st.none())
keys = st.one_of(st.sampled_from(KEYS), strings,
                 st.one_of(st.integers(-2, 2), st.none(), st.booleans(), st.just(1.5)))
values = st.recursive(scalars, lambda children: st.one_of(
    st.lists(children, max_size=4), st.dictionaries(keys, children, max_size=3)), max_leaves=8)


# ----------------------------------------------------- mutating the data
def _paths(node, prefix: tuple = (), seen: set | None = None) -> Iterator[tuple]:
    """A path to every value of ``node``; a shared (aliased) value is walked into once."""
    yield prefix
    seen = set() if seen is None else seen
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _paths(value, prefix + (key,), seen)
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield from _paths(value, prefix + (index,), seen)


def _get(doc, path: tuple):
    for key in path:
        doc = doc[key]
    return doc


def _put(doc, path: tuple, value):
    """``doc`` with the value at ``path`` replaced (the new root for the empty path)."""
    if not path:
        return value
    _get(doc, path[:-1])[path[-1]] = value
    return doc


def _laughs(depth: int, width: int) -> list:
    """Aliases of aliases: ``width ** depth`` values in ``depth`` anchors."""
    node: list = ["lol"]
    for _ in range(depth):
        node = [node] * width
    return node


def _mutate(draw, doc):
    """``doc`` with one mutation (module docstring) at a drawn path."""
    all_paths = list(_paths(doc))
    path = draw(st.sampled_from(all_paths))
    here = _get(doc, path)
    op = draw(st.sampled_from(("replace", "replace", "number", "delete", "add", "rename",
                               "nest", "copy", "alias", "laughs", "list", "text")))
    if op == "number" and isinstance(here, (int, float)) and not isinstance(here, bool):
        factor = draw(st.sampled_from((-1, 0, 1e-6, 1e6, 1e300, 0.5, 1.000001)))
        near = (here * factor, here + 1, here - 1, float(here),
                int(here) if math.isfinite(here) else here)
        return _put(doc, path, draw(st.one_of(st.sampled_from(near), st.sampled_from(NUMBERS))))
    if op == "delete" and path:
        parent = _get(doc, path[:-1])
        del parent[path[-1]]
        return doc
    if op == "add" and isinstance(here, dict):
        here[draw(keys)] = draw(values)
        return doc
    if op == "rename" and path and isinstance(path[-1], str):
        parent = _get(doc, path[:-1])
        new = draw(st.one_of(keys, st.sampled_from((path[-1] + "[0]", path[-1] + ".x",
                                                    path[-1].upper(), path[-1] + " ",
                                                    "." + path[-1]))))
        parent[new] = parent.pop(path[-1])
        return doc
    if op == "nest":
        return _put(doc, path, draw(st.sampled_from(([here], [here, here], {"x": here},
                                                     {draw(keys): here}, [[here]]))))
    if op in ("copy", "alias"):
        other = _get(doc, draw(st.sampled_from(all_paths)))
        return _put(doc, path, other if op == "alias" else copy.deepcopy(other))
    if op == "laughs":
        return _put(doc, path, _laughs(draw(st.integers(1, 12)), draw(st.integers(2, 10))))
    if op == "list" and isinstance(here, list):
        change = draw(st.sampled_from(("append", "pop", "reverse", "clear", "double")))
        if change == "append":
            here.append(copy.deepcopy(here[-1]) if here else draw(values))
        elif change == "pop" and here:
            here.pop(draw(st.integers(0, len(here) - 1)))
        elif change == "reverse":
            here.reverse()
        elif change == "clear":
            here.clear()
        else:
            here.extend(copy.deepcopy(here))
        return doc
    if op == "text" and isinstance(here, str):
        odd = draw(strings)
        return _put(doc, path, draw(st.sampled_from((here + odd, odd + here, here * 2))))
    return _put(doc, path, draw(values))


def _mutated(draw, doc, most: int = 3):
    for _ in range(draw(st.integers(0, most))):
        doc = _mutate(draw, doc)
    return doc


# ------------------------------------------------ short, valid-looking runs
def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _short(value):
    """A valid-looking duration longer than :data:`MAX_DURATION_S` cut to it."""
    if _is_number(value) and MAX_DURATION_S < value < math.inf:
        return MAX_DURATION_S
    return value


def clamp_scenario(doc) -> None:
    """Keep a valid-looking scenario's run short."""
    if isinstance(doc, dict) and "duration_s" in doc:
        doc["duration_s"] = _short(doc["duration_s"])


def _clamp_parameter(path, spec, limit: int) -> None:
    if not isinstance(spec, dict):
        return
    if isinstance(spec.get("values"), list):
        del spec["values"][limit:]
        if path == "duration_s":
            spec["values"][:] = [_short(v) for v in spec["values"]]
    if _is_number(spec.get("steps")) and spec["steps"] > limit:
        spec["steps"] = limit
    if path == "duration_s" and isinstance(spec.get("range"), list):
        spec["range"][:] = [_short(v) for v in spec["range"]]


def clamp_sweep(doc) -> None:
    """Keep a valid-looking sweep small: few controllers, at most two samples."""
    if not isinstance(doc, dict):
        return
    if isinstance(doc.get("controllers"), list):
        del doc["controllers"][MAX_CONTROLLERS:]
    if isinstance(doc.get("parameters"), dict):
        for index, (path, spec) in enumerate(doc["parameters"].items()):
            _clamp_parameter(path, spec, MAX_FIRST_VALUES if index == 0 else 1)
    sampling = doc.get("sampling")
    if isinstance(sampling, dict) and isinstance(sampling.get("random"), dict):
        random = sampling["random"]
        if _is_number(random.get("samples")) and random["samples"] > MAX_FIRST_VALUES:
            random["samples"] = MAX_FIRST_VALUES


# ------------------------------------------------------ mutating the text
TAGS = ("!!python/object/apply:os.system", "!!python/name:os.getcwd", "!!set", "!!binary",
        "!!timestamp", "!!omap", "!!pairs", "!!int", "!!float", "!!bool", "!!null", "!!str",
        "!!seq", "!!map", "!local", "!<tag:example.com,2000:x>", "!!merge", "!!value")
_VALUE_START = re.compile(r": |- |\[|, ")
#: Pieces of YAML syntax written anywhere into the text.
SYNTAX = ("? ", ": ", "- ", "{", "}", "[", "]", "|", ">", "|-\n", "!", "&", "*", "%", "@", "`",
          "'", '"', "\\", "#", "\t", "\n", "...\n", "---\n", "<<: ", "? [a]: b\n", ",", "&x *x",
          "!!", "!<>", "\"\\u", "\"\\x", "\ufeff", "\x85", "\u2028")


def _dump(doc, flow: bool) -> str:
    yaml = YAML(typ="safe", pure=True)
    yaml.default_flow_style = None if flow else False
    yaml.representer.sort_base_mapping_type_on_output = False
    yaml.width = 100
    text = io.StringIO()
    yaml.dump(doc, text)
    return text.getvalue()


def _edit_text(draw, text: str) -> str:
    """``text`` with one textual mutation (module docstring)."""
    lines = text.splitlines(keepends=True) or [""]
    starts = [m.end() for m in _VALUE_START.finditer(text)] or [len(text)]
    op = draw(st.sampled_from(("duplicate", "delete", "tag", "anchor", "merge", "undefined",
                               "directive", "syntax", "syntax", "bom", "crlf", "tab", "grow")))
    line = draw(st.integers(0, len(lines) - 1))
    at = draw(st.sampled_from(starts))
    if op == "duplicate":
        return "".join(lines[:line + 1] + lines[line:])
    if op == "delete":
        return "".join(lines[:line] + lines[line + 1:])
    if op == "tag":
        return f"{text[:at]}{draw(st.sampled_from(TAGS))} {text[at:]}"
    if op == "anchor":
        later = draw(st.sampled_from([s for s in starts if s >= at] or [at]))
        end = text.find("\n", later)
        end = len(text) if end < 0 else end
        return f"{text[:at]}&a {text[at:later]}*a{text[end:]}"
    if op == "merge":
        return f"{text[:at]}&m {text[at:]}<<: *m\n"
    if op == "undefined":
        return f"{text[:at]}*nowhere {text[at:]}"
    if op == "directive":
        return draw(st.sampled_from(("%YAML 1.1", "%YAML 1.3", "%YAML 2.0", "%TAG ! !x",
                                     "%FOO"))) + "\n---\n" + text
    if op == "syntax":
        anywhere = draw(st.integers(0, len(text)))
        return text[:anywhere] + draw(st.sampled_from(SYNTAX)) + text[anywhere:]
    if op == "bom":
        return "\ufeff" + text
    if op == "crlf":
        return text.replace("\n", "\r\n")
    if op == "tab":
        return "".join(lines[:line] + ["\t" + lines[line]] + lines[line + 1:])
    return text + ("# " + "x" * 1000 + "\n") * 1100


def _edit_bytes(draw, data: bytes) -> bytes:
    """``data`` truncated, or with random bytes written into it."""
    at = draw(st.integers(0, len(data)))
    op = draw(st.sampled_from(("truncate", "insert", "overwrite")))
    if op == "truncate":
        return data[:at]
    noise = draw(st.binary(min_size=1, max_size=8))
    return data[:at] + noise + data[at + (len(noise) if op == "overwrite" else 0):]


def document_bytes(draw, doc, clamp) -> bytes:
    """The file of the mutated ``doc``: clamped, dumped, its text and bytes edited."""
    doc = _mutated(draw, doc)
    clamp(doc)
    text = _dump(doc, draw(st.booleans()))
    for _ in range(draw(st.sampled_from((0, 0, 0, 1, 2)))):
        text = _edit_text(draw, text)
    data = text.encode("utf-8")
    for _ in range(draw(st.sampled_from((0, 0, 0, 0, 1)))):
        data = _edit_bytes(draw, data)
    return data


# ------------------------------------------------------------ the runs
@dataclasses.dataclass
class Outcome:
    """What a run of the command line did."""

    code: int
    stdout: str
    stderr: str
    seconds: float


class Hang(BaseException):
    """A run in this process took longer than :data:`TIMEOUT_S`."""


def _alarm(signum, frame):
    raise Hang


@contextlib.contextmanager
def _deadline(seconds: float) -> Iterator[None]:
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _as_a_process_would() -> None:
    """Warnings and log records printed on stderr, as in a fresh interpreter (pytest
    records them instead)."""
    warnings.resetwarnings()
    for category in (DeprecationWarning, PendingDeprecationWarning, ImportWarning,
                     ResourceWarning):
        warnings.simplefilter("ignore", category)
    warnings.showwarning = _print_warning
    logging.root.handlers.clear()  # records go to logging.lastResort: stderr


def _print_warning(message, category, filename, lineno, file=None, line=None):
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def _in_process(argv: list[str], cwd: Path) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    handlers = list(logging.root.handlers)
    with contextlib.chdir(cwd), contextlib.redirect_stdout(out), \
            contextlib.redirect_stderr(err), warnings.catch_warnings():
        _as_a_process_would()
        try:
            with _deadline(TIMEOUT_S):
                code = main(argv)
        except Hang:
            code = -signal.SIGALRM
        except Exception:  # noqa: BLE001 - what main let through is the finding
            traceback.print_exc()
            code = 1
        finally:
            logging.root.handlers[:] = handlers
    return code, out.getvalue(), err.getvalue()


def _child(argv: list[str], cwd: Path, out_fd: int, err_fd: int) -> None:
    """The forked child: main(argv) writing to ``out_fd`` and ``err_fd``; never returns."""
    code = 1
    try:
        _cap_memory(_address_space())
        os.chdir(cwd)
        os.dup2(out_fd, 1)
        os.dup2(err_fd, 2)
        sys.stdout = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), encoding="utf-8")
        sys.stderr = io.TextIOWrapper(io.FileIO(2, "w", closefd=False), encoding="utf-8",
                                      errors="backslashreplace", line_buffering=True)
        _as_a_process_would()
        code = main(argv)
    except BaseException:  # noqa: BLE001 - printed as the real process would
        traceback.print_exc()
    finally:
        with contextlib.suppress(BaseException):
            sys.stdout.flush()
            sys.stderr.flush()
        os._exit(code)


def _forked(argv: list[str], cwd: Path, capture: Path) -> tuple[int, str, str]:
    with open(capture / "stdout", "w+b") as out, open(capture / "stderr", "w+b") as err:
        pid = os.fork()
        if pid == 0:
            _child(argv, cwd, out.fileno(), err.fileno())
        deadline = time.monotonic() + TIMEOUT_S
        while not (status := os.waitpid(pid, os.WNOHANG))[0]:
            if time.monotonic() > deadline:
                os.kill(pid, signal.SIGKILL)
                status = os.waitpid(pid, 0)
                break
            time.sleep(0.002)
        out.seek(0)
        err.seek(0)
        return (os.waitstatus_to_exitcode(status[1]),
                out.read().decode("utf-8", "replace"), err.read().decode("utf-8", "replace"))


def _lower(limit: int, cap: int) -> int:
    """The lower of a resource limit and ``cap``."""
    return cap if limit == resource.RLIM_INFINITY else min(limit, cap)


def _address_space() -> int:
    """This process's address space [bytes] (VmSize)."""
    with open("/proc/self/status", encoding="ascii") as status:
        kib = next(line.split()[1] for line in status if line.startswith("VmSize:"))
    return int(kib) << 10


def _cap_memory(base: int = 0) -> None:
    """Cap this process's address space at ``base`` + :data:`RUN_MEMORY_BYTES`."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    resource.setrlimit(resource.RLIMIT_AS, (_lower(hard, base + RUN_MEMORY_BYTES), hard))


def _subprocess(argv: list[str], cwd: Path) -> tuple[int, str, str]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p)}
    try:
        proc = subprocess.run([sys.executable, "-m", "nfc.cli", *argv], cwd=cwd, env=env,
                              capture_output=True, timeout=TIMEOUT_S, preexec_fn=_cap_memory)
    except subprocess.TimeoutExpired as exc:
        return -signal.SIGKILL, "", (exc.stderr or b"").decode("utf-8", "replace")
    return proc.returncode, proc.stdout.decode("utf-8", "replace"), \
        proc.stderr.decode("utf-8", "replace")


def run_cli(argv: list[str], cwd: Path, mode: str, capture: Path) -> Outcome:
    start = time.monotonic()
    if mode == "inprocess":
        result = _in_process(argv, cwd)
    elif mode == "fork":
        result = _forked(argv, cwd, capture)
    else:
        result = _subprocess(argv, cwd)
    return Outcome(*result, time.monotonic() - start)


# ------------------------------------------------------------ the property
def snapshot(root: Path, skip: Path | None = None, mtimes: bool = True) -> dict[str, tuple]:
    """Every entry under ``root`` but ``skip``: files by size (and mtime), the rest by
    type."""
    entries = {}
    for dirpath, dirnames, filenames in os.walk(root):
        here = Path(dirpath)
        dirnames[:] = [name for name in dirnames if here / name != skip]
        for name in dirnames + filenames:
            stat = os.lstat(here / name)
            entries[str(here / name)] = (
                (stat.st_mode, stat.st_size) + ((stat.st_mtime_ns,) if mtimes else ())
                if name in filenames else (stat.st_mode,))
    return entries


#: Files a successful command leaves in OUT.
OUTPUTS = {"run": ("timeseries.csv", "summary.json"),
           "sweep": ("results.csv", "results.parquet", "sweep.json"), "trim": ()}


def check(outcome: Outcome, command: str, out: Path, before: dict, after: dict) -> None:
    """The property of the module docstring."""
    lines = outcome.stderr.splitlines()
    assert "Traceback" not in outcome.stderr
    assert outcome.seconds < TIMEOUT_S, "a hang"
    if outcome.code == 2:
        errors = [line for line in lines if line.startswith("nfc: error: ")]
        assert len(errors) == 1 and lines[-1] == errors[0], "not one error line"
        assert all(line.startswith("nfc: note: ") for line in lines[:-1]), "not one error line"
        assert outcome.stderr.endswith("\n")
        assert not out.exists(), "an output directory left by a failed command"
    else:
        assert outcome.code in (0, 3), f"exit code {outcome.code}"
        assert all(line.startswith("nfc: ") for line in lines), "stray stderr"
        assert (outcome.code == 3) == any(line.startswith("nfc: run incomplete: ")
                                          for line in lines)
        assert outcome.code == 0 or command == "run"
        for name in OUTPUTS[command]:
            assert (out / name).is_file(), f"no {name} in OUT"
    written = sorted(set(before.items()) ^ set(after.items()))
    assert not written, f"written outside OUT: {written}"


class Example:
    """One example's directory: ``docs/`` (the files), ``cwd/`` (the working directory)
    and ``out`` (OUT, absent before the run)."""

    def __init__(self, tmp_path: Path):
        self.root = Path(tempfile.mkdtemp(dir=tmp_path))
        self.docs = self.root / "docs"
        self.cwd = self.root / "cwd"
        self.out = self.root / "out"
        self.capture = Path(tempfile.mkdtemp(dir=tmp_path))  # a fork's stdout and stderr
        (self.docs / "sub").mkdir(parents=True)
        self.cwd.mkdir()

    def write(self, relative: str, data: bytes) -> Path:
        path = (self.docs / "sub" / relative).resolve()
        path.write_bytes(data)
        return path

    def outside(self) -> dict[str, tuple]:
        """What a run must not change: this directory but OUT, and :data:`WATCHED` (by
        names and sizes: other processes on the machine may rewrite a file there)."""
        entries = snapshot(self.root, self.out)
        for root in WATCHED:
            entries.update(snapshot(root, mtimes=False))
        return entries

    def run(self, argv: list[str], mode: str, files: dict[str, bytes]) -> None:
        """Run ``nfc ARGV`` and assert the property, reporting the files on failure."""
        before = self.outside()
        outcome = run_cli(argv, self.cwd, mode, self.capture)
        after = self.outside()
        event(f"{argv[0]} exit {outcome.code}")
        try:
            check(outcome, argv[0], self.out, before, after)
        except AssertionError as exc:
            shown = "\n".join(f"--- {name}\n{data[:3000]!r}" for name, data in files.items())
            raise AssertionError(
                f"{exc}\nnfc {' '.join(argv)}  [{mode}] -> exit {outcome.code} in "
                f"{outcome.seconds:.1f} s\nstderr:\n{outcome.stderr[-3000:]}\n{shown}") from None

    def remove(self) -> None:
        shutil.rmtree(self.root, ignore_errors=True)
        shutil.rmtree(self.capture, ignore_errors=True)


@pytest.fixture(scope="module", autouse=True)
def memory_cap():
    """This process's address space capped at :data:`TEST_MEMORY_BYTES` while the
    examples run (what a run in this process allocates)."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    resource.setrlimit(resource.RLIMIT_AS, (_lower(soft, TEST_MEMORY_BYTES), hard))
    yield
    hard = resource.getrlimit(resource.RLIMIT_AS)[1]  # someone may have lowered it since
    resource.setrlimit(resource.RLIMIT_AS, (soft if hard == resource.RLIM_INFINITY
                                            else _lower(soft, hard), hard))


@contextlib.contextmanager
def example(tmp_path: Path) -> Iterator[Example]:
    ex = Example(tmp_path)
    try:
        yield ex
    finally:
        ex.remove()


# ----------------------------------------------------------------- tests
@_fuzz_settings("scenario")
@given(st.data())
def test_issue8_fuzzed_scenarios_run_or_fail_in_one_line(tmp_path, data):
    draw = data.draw
    seed = draw(st.sampled_from(SCENARIO_SEEDS))
    with example(tmp_path) as ex:
        doc = ex.write("scenario.yaml", document_bytes(draw, copy.deepcopy(SEEDS[seed]),
                                                       clamp_scenario))
        controller = draw(st.sampled_from(((), ("--controller", "p"))))
        ex.run(["run", str(doc), "--out", str(ex.out), *controller], draw(st.sampled_from(MODES)),
               {seed.name: doc.read_bytes()})


@_fuzz_settings("sweep")
@given(st.data())
def test_issue8_fuzzed_sweeps_run_or_fail_in_one_line(tmp_path, data):
    draw = data.draw
    seed = draw(st.sampled_from(SWEEP_SEEDS))
    sweep = copy.deepcopy(SEEDS[seed])
    base_seed = _load(seed.parent / sweep["base"])
    with example(tmp_path) as ex:
        base = copy.deepcopy(base_seed)
        if draw(st.integers(0, 3)) == 0:  # the base scenario mutated too
            base_bytes = document_bytes(draw, base, clamp_scenario)
        else:
            clamp_scenario(base)
            base_bytes = _dump(base, False).encode("utf-8")
        base_path = ex.write(sweep["base"], base_bytes)
        doc = ex.write("sweep.yaml", document_bytes(draw, sweep, clamp_sweep))
        ex.run(["sweep", str(doc), "--out", str(ex.out), "--workers", "1", "--no-plots",
                "--quiet"], draw(st.sampled_from(MODES)),
               {seed.name: doc.read_bytes(), "base": base_path.read_bytes()})


def _flight(profile: Path, vt_mps: float) -> bytes:
    """A short open-loop scenario flying ``profile``, with a stuck surface."""
    return (f"name: profile-flight\naircraft: {str(profile)!r}\n"
            f"initial: {{vt_mps: {vt_mps}, alt_m: 1000}}\nduration_s: 0.5\n"
            "surfaces: {elevator_deg: {interp: step, points: [[0, 0], [0.1, -1]]}}\n"
            "faults: [{type: stuck, surface: aileron, time_s: 0.2}]\n").encode("utf-8")


@_fuzz_settings("profile")
@given(st.data())
def test_issue8_fuzzed_profiles_trim_or_fail_in_one_line(tmp_path, data):
    draw = data.draw
    seed = draw(st.sampled_from(PROFILE_SEEDS))
    profile = copy.deepcopy(SEEDS[seed])
    with example(tmp_path) as ex:
        if profile["aircraft_dir"] == ".":  # the model beside the profile, or named absolutely
            if draw(st.booleans()):
                profile["aircraft_dir"] = str(AIRCRAFT_ROOT)
            else:
                (ex.docs / "sub" / profile["model"]).symlink_to(AIRCRAFT_ROOT / profile["model"])
        path = ex.write("profile.yaml", document_bytes(draw, profile, lambda doc: None))
        vt_mps = TRIM_SPEED_MPS[seed.stem]
        files = {seed.name: path.read_bytes()}
        if draw(st.integers(0, 2)) == 0:
            flight = ex.write("flight.yaml", _flight(path, vt_mps))
            argv = ["run", str(flight), "--out", str(ex.out)]
        else:
            argv = ["trim", "--aircraft", str(path), "--vt-mps", str(vt_mps), "--alt-m", "1000"]
        ex.run(argv, draw(st.sampled_from(MODES)), files)
