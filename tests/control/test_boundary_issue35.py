"""Issue 35: the controller boundary (nfc.control.protocol, nfc.campaign.runner).

Every call into a user's controller -- ``start``, ``command``, ``extra``, ``summary``
-- is guarded: whatever it raises (``SystemExit`` included) is a one-line
:class:`~nfc.errors.ControllerError` naming the controller and the call, but
``KeyboardInterrupt``, which stays an interrupt; what it returns is checked (a
command of 3 finite numbers, a summary of JSON values).  The property-based test
feeds a controller random return values and random exceptions at random frames."""
from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nfc.campaign.runner import run_scenario, scenario_simulation
from nfc.cli import main
from nfc.config.scenario import load_scenario
from nfc.control.factory import design_for, make_controller
from nfc.control.protocol import (MAX_SUMMARY_DEPTH, RESERVED_SUMMARY_KEYS, check_command,
                                  validate_summary)
from nfc.control.settings import ControllerSettings
from nfc.errors import ConfigError, ControllerError, EnvelopeError, HyperParameterError
from nfc.io.output import json_text

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = """\
name: boundary
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 0.1
commands: {alpha_deg: trim, beta_deg: 0, mu_dot_dps: 0}
"""
FRAMES = 11


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    """(scenario, simulation, design) of a 10-frame closed-loop run."""
    path = tmp_path_factory.mktemp("boundary") / "boundary.yaml"
    path.write_text(SCENARIO, encoding="utf-8")
    scenario = load_scenario(path)
    sim = scenario_simulation(scenario)
    return scenario, sim, design_for(sim, ControllerSettings().design)


class Plugin:
    """A user's controller (not one of the package's): holds the trim, or does what
    its ``plan`` says at one call: return ``value`` or raise ``error``."""

    name = "hostile"
    extra_columns = ("k_seen",)

    def __init__(self, plan: dict | None = None):
        self.plan = plan or {}
        self._extra = np.zeros(1)

    def _act(self, call: str, default, k: int | None = None):
        """The plan's at its call (and frame, for a call per frame), else ``default``."""
        if self.plan.get("call") != call or (k is not None
                                             and self.plan.get("frame") not in (None, k)):
            return default
        if "error" in self.plan:
            raise self.plan["error"]
        return self.plan["value"]

    def start(self, reference, u0, columns):
        self.u = np.array(u0)
        self._k = None  # extra is read once after start, then after each command
        self._act("start", None)

    def command(self, k, y):
        self._extra[0] = self._k = k
        return self._act("command", self.u, k)

    @property
    def extra(self):
        return self._act("extra", self._extra, self._k)

    def summary(self):
        return self._act("summary", {"frames_seen": FRAMES})


# ------------------------------------------------------------- random material
class Weird:
    """An object whose every conversion raises ``error``."""

    def __init__(self, error):
        self.error = error

    def _raise(self, *args):
        raise self.error

    __array__ = __len__ = __iter__ = __float__ = __index__ = __repr__ = __str__ = _raise
    __getitem__ = _raise


class BadStr(Exception):
    def __str__(self):
        raise RuntimeError("no text")


ERRORS = st.sampled_from([
    ValueError("bad gains"), RuntimeError("x\ny"), ZeroDivisionError(), MemoryError(),
    RecursionError(), StopIteration(), GeneratorExit(), SystemExit(0), SystemExit(1),
    SystemExit("bye"), SystemExit(None), KeyboardInterrupt(), BadStr(), ArithmeticError(),
    EnvelopeError("fake envelope", 0.0), HyperParameterError("fake"), ConfigError("fake"),
    OSError(28, "No space left on device"), type("Custom", (BaseException,), {})(),
    AssertionError("\x1b[2J"), TypeError(), LookupError("k")])
FLOATS = st.floats(allow_nan=True, allow_infinity=True)
NUMBERS = st.one_of(FLOATS, st.integers(-10**30, 10**30), st.booleans(),
                    st.complex_numbers(max_magnitude=1e10))
SCALARS = st.one_of(st.none(), st.booleans(), st.integers(), FLOATS, st.text(max_size=20),
                    st.binary(max_size=5), st.just(object()), st.just(frozenset({1})),
                    st.builds(np.float32, st.floats(width=32)), st.builds(np.int64, st.integers(
                        -2**63, 2**63 - 1)), st.just(np.bool_(True)), st.just(...))
COMMANDS = st.one_of(
    st.lists(NUMBERS, min_size=0, max_size=5),
    st.tuples(FLOATS, FLOATS, FLOATS),
    st.builds(lambda v: np.array(v), st.lists(FLOATS, min_size=3, max_size=3)),
    st.sampled_from([np.zeros((3, 1)), np.zeros((1, 3)), np.zeros(3, dtype=object),
                     np.array(["1", "2", "3"]), np.zeros(3, dtype=bool), np.zeros(3, complex),
                     np.ma.masked_array([1.0, 2.0, 3.0], [0, 1, 0]), [[1, 2], 3, 4],
                     {"e": 1}, "abc", b"123", None, 5.0, range(3),
                     np.zeros(3, dtype=np.int8), [10**400, 0, 0], [1e308, 1e308, 1e308]]),
    st.builds(lambda: iter([1.0, 2.0, 3.0])), st.builds(Weird, ERRORS), SCALARS)
JSON_LIKE = st.recursive(SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.tuples(inner, inner),
    st.dictionaries(st.one_of(st.text(max_size=8), st.integers(), st.none()), inner,
                    max_size=3)), max_leaves=10)
KEYS = st.one_of(st.text(max_size=12), st.sampled_from(
    ["neurons_final", "alpha_rms_err_deg", "controller", "frames", *RESERVED_SUMMARY_KEYS,
     "", "x" * 300, "\x1b]0;title\x07"]), st.integers(), st.none(), st.just(("t",)))
SUMMARIES = st.one_of(st.dictionaries(KEYS, JSON_LIKE, max_size=4), JSON_LIKE,
                      st.builds(Weird, ERRORS))
PLANS = st.one_of(
    st.fixed_dictionaries({"call": st.just("command"), "frame": st.integers(0, FRAMES - 1),
                           "value": COMMANDS}),
    st.fixed_dictionaries({"call": st.sampled_from(["start", "command", "extra", "summary"]),
                           "frame": st.one_of(st.none(), st.integers(0, FRAMES - 1)),
                           "error": ERRORS}),
    st.fixed_dictionaries({"call": st.just("extra"), "frame": st.integers(0, FRAMES - 1),
                           "value": st.one_of(COMMANDS, st.lists(FLOATS, min_size=1,
                                                                 max_size=1))}),
    st.fixed_dictionaries({"call": st.just("summary"), "value": SUMMARIES}))


def _is_interrupt(plan: dict) -> bool:
    """Whether the plan raises KeyboardInterrupt at its call: an interrupt (a Ctrl-C
    arrives as one, wherever the controller is)."""
    return isinstance(plan.get("error"), KeyboardInterrupt)


def _may_interrupt(plan: dict) -> bool:
    """Whether a KeyboardInterrupt may come out of the plan's value as it is read."""
    value = plan.get("value")
    return _is_interrupt(plan) or (isinstance(value, Weird)
                                   and isinstance(value.error, KeyboardInterrupt))


@settings(max_examples=300, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))
@given(PLANS)
def test_issue35_the_controller_boundary_holds_against_random_returns_and_exceptions(
        flight, plan):
    scenario, sim, _ = flight
    try:
        result = run_scenario(scenario, Plugin(plan), sim=sim)
    except KeyboardInterrupt:
        assert _may_interrupt(plan), "an interrupt nobody raised"
        return
    except ControllerError as exc:
        message = str(exc)
        assert message.startswith("controller 'hostile': ") and "\n" not in " ".join(
            message.split()), message
        assert plan.get("call") in message.split(":")[1] or "summary()" in message, message
        assert not _is_interrupt(plan)
        return
    except ConfigError as exc:  # only: a count of extra values that is not the columns'
        assert plan["call"] == "extra" and "extra has" in str(exc), exc
        return
    assert not _is_interrupt(plan), "an interrupt was lost"
    summary = result.summary()  # the metrics take what the controller gave
    json.loads(json_text(summary))
    assert result.data.shape[0] == FRAMES or not result.complete


# -------------------------------------------------------- the numbered cases
def test_issue35_4_a_plugin_calling_sys_exit_is_an_error_not_a_success(flight):
    scenario, sim, _ = flight
    for call in ("start", "command", "summary"):
        with pytest.raises(ControllerError, match=rf"^controller 'hostile': {call}\(.*raised "
                                                  r"SystemExit\(0\) \(sys\.exit"):
            run_scenario(scenario, Plugin({"call": call, "frame": 3, "error": SystemExit(0)}),
                         sim=sim)


@pytest.mark.parametrize("value, fragment", [
    ([1.0, 2.0], r"returned \[1\.0, 2\.0\] \(shape \(2,\), float64\)"),
    ("abc", r"returned 'abc' \(shape \(\), <U3\)"),
    ([0.0, math.nan, 0.0], "returned a command that is not finite: \\[0.0, nan, 0.0\\]"),
    ([1, 2, None], r"returned \[1, 2, None\] \(shape \(3,\), object\)"),
])
def test_issue35_6_a_command_that_is_not_three_finite_numbers_is_refused(flight, value,
                                                                        fragment):
    scenario, sim, _ = flight
    with pytest.raises(ControllerError, match=r"^controller 'hostile': command\(k=4, y\) at "
                                              rf"t = 0\.04 s {fragment}"):
        run_scenario(scenario, Plugin({"call": "command", "frame": 4, "value": value}), sim=sim)


def test_issue35_6_an_exception_in_command_names_the_frame(flight):
    scenario, sim, _ = flight
    with pytest.raises(ControllerError, match=r"^controller 'hostile': command\(k=7, y\) at "
                                              r"t = 0\.07 s raised ValueError: bad gains$"):
        run_scenario(scenario, Plugin({"call": "command", "frame": 7,
                                       "error": ValueError("bad gains")}), sim=sim)


@pytest.mark.parametrize("summary, fragment", [
    ({"neurons_final": math.nan}, "key 'neurons_final' must be an integer from 0"),
    ({"neurons_final": True}, "key 'neurons_final' must be an integer"),
    ({"thing": object()}, "key 'thing': <object object> is not a JSON value"),
    ({"big": 10**400}, "key 'big': 1000000.* is not a JSON value"),  # not even a float
    ({3: 1}, "key 3 is not text"),
    ({"status": "ok"}, r"keys \['status'\] are reserved"),
    ([1, 2], r"returned \[1, 2\]; it must return a dict"),
    ({"deep": [[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]}, f"deeper than {MAX_SUMMARY_DEPTH}"),
])
def test_issue35_6_a_summary_that_is_not_json_values_is_refused(flight, summary, fragment):
    scenario, sim, _ = flight
    with pytest.raises(ControllerError, match=rf"^controller 'hostile': summary\(\).*{fragment}"):
        run_scenario(scenario, Plugin({"call": "summary", "value": summary}), sim=sim)


def test_issue35_6_a_summary_keeps_json_values_and_numpy_numbers(flight):
    scenario, sim, _ = flight
    value = {"neurons_final": np.int64(4), "gain": np.float32(0.5), "ok": np.bool_(True),
             "history": np.arange(3), "note": None, "nested": {"a": (1, 2.5)}, "nan": math.nan}
    result = run_scenario(scenario, Plugin({"call": "summary", "value": value}), sim=sim)
    summary = result.summary()
    assert summary["neurons_final"] == 4 and type(summary["neurons_final"]) is int
    assert summary["gain"] == 0.5 and summary["ok"] is True and summary["history"] == [0, 1, 2]
    assert summary["nested"] == {"a": [1, 2.5]} and math.isnan(summary["nan"])


def test_issue35_a_plugin_reads_a_read_only_reference_and_rows(flight):
    scenario, sim, _ = flight

    class Writer(Plugin):
        def start(self, reference, u0, columns):
            super().start(reference, u0, columns)
            reference.tracked[:] = 99.0

    with pytest.raises(ControllerError, match=r"start\(reference, u0, columns\) raised "
                                              "ValueError: assignment destination is read-only"):
        run_scenario(scenario, Writer(), sim=sim)


def test_issue35_the_packages_controllers_fly_as_before(flight):
    scenario, sim, design = flight
    result = run_scenario(scenario, make_controller("p", design), sim=sim)
    assert result.complete and "neurons_final" not in result.controller_summary


def test_issue35_check_command_accepts_three_finite_numbers_of_any_kind():
    for value in ([1, 2, 3], (1.5, -2.0, 0.0), np.array([1, 2, 3], np.int8),
                  np.array([1.0, 2.0, 3.0], np.float32)):
        assert np.asarray(check_command(value, "c", 0, 0.0), float).tolist() in (
            [1.0, 2.0, 3.0], [1.5, -2.0, 0.0])
    with pytest.raises(ControllerError, match="not 3 numbers"):
        check_command(Weird(SystemExit(0)), "c", 0, 0.0)
    assert validate_summary({}, "c") == {}  # issue 34: no network, no neurons_final
