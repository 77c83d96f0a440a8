"""Running a sweep (:mod:`nfc.config.sweepfile`): every run in parallel, resumable, one table.

One run is one (sample, controller) pair.  :func:`prepare` lists the runs --
samples in order, each with the controllers in the sweep file's order --
and, before anything flies, designs K_p and P once per distinct design
settings and builds each distinct controller once, so that a design point
that cannot be trimmed or a network hyper-parameter out of range is refused
(:class:`~nfc.errors.ConfigError` at the sweep file's line) instead of failing
every run.  :func:`run_sweep` flies the runs that ``DIR`` does not hold yet:

* on local worker processes (:class:`concurrent.futures.ProcessPoolExecutor`,
  ``workers``, default :func:`os.cpu_count`), or on an existing Dask
  distributed cluster (``scheduler``: its address, for
  :class:`distributed.Client`);
* each run by :func:`fly`: :func:`nfc.campaign.runner.run_scenario` in a fresh
  :class:`~nfc.plant.sim.Simulation` (the runner's default; a reused one would make
  a run depend on what it flew before, see :func:`nfc.campaign.runner.run_scenario`)
  with the run's design, computed once by :func:`prepare` and sent with the
  run, so that every worker flies the same K_p and P;
* a run that raises (e.g. its initial condition cannot be trimmed) is a row
  with status ``error`` and the message in ``error``; one that stops early (it
  left the aerodynamic data's range or diverged) has status ``incomplete`` and
  its stop reason in ``error``; neither stops the sweep;
* each finished run's row is written at once, atomically, as
  ``DIR/runs/<run_id>.json``; ``run_id`` is ``<sample>-<controller>-<hash>``
  with the hash of the run's controller and resolved scenario
  (:func:`run_digest`), so a re-run with the same ``DIR`` flies only the runs
  without a file, and a changed sweep or base scenario does not reuse stale
  results (the table holds only the current runs; files of others stay in
  ``runs/``).  A user's controller (``module:Class``, :mod:`nfc.control.plugins`)
  is named in ``run_id`` with every character but letters, digits, ``_``, ``.``
  and ``-`` as ``_``; its code is not hashed, so a changed class reuses the runs
  of the old one: use another ``DIR``;
* ``DIR/sweep.json`` records the sweep's name, file, contents and their
  SHA-256; a ``DIR`` that holds another sweep (by name) is refused;
* a progress bar on stderr (tqdm), unless ``quiet`` or stderr is not a terminal.

The results, ``DIR/results.parquet`` and ``DIR/results.csv``, have one row per
run in the order above: ``sample``, ``controller``, one column per parameter
(named by its path), ``status`` (``ok``, ``incomplete`` or ``error``),
``error``, ``success`` (complete and within the sweep's thresholds, e.g.
``unstable: false``) and every key of the run's summary (:mod:`nfc.campaign.metrics`)
that is not a nested value; a failed run leaves the summary columns empty.  The table is built from the run files, so it is
the same however the runs were spread over workers, and whether they were
flown now or before, except for ``wall_time_s``, the one measured column.
With ``plots``, :mod:`nfc.plots.sweepplots` draws ``DIR/metrics.png`` and, when
two or more parameters are swept, ``DIR/success_map.png``.
"""
from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import enum
import hashlib
import io
import json
import multiprocessing
import os
import re
import signal
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path

import pandas as pd
from pydantic import BaseModel
from tqdm import tqdm

from ..control.controller import NeuroFlightController
from ..control.design import ProportionalDesign
from ..errors import ConfigError, NfcError
from ..control.factory import design_for, make_controller
from ..control.settings import DesignSettings
from ..io.output import write_bytes, write_csv, write_json
from ..plant.faults import FaultSchedule
from .runner import run_scenario, scenario_simulation
from ..config.sweepfile import Sample, Sweep

RUNS_DIR = "runs"
SWEEP_JSON = "sweep.json"
RESULTS_PARQUET = "results.parquet"
RESULTS_CSV = "results.csv"
METRICS_PNG = "metrics.png"
SUCCESS_MAP_PNG = "success_map.png"
#: Metrics of the printed summary and of ``metrics.png``.
KEY_METRICS = ("beta_max_abs_deg", "alpha_rms_err_deg", "mu_dot_rms_err_dps")
_SURFACE_COUNT = 3  # network outputs: elevator, aileron, rudder


@dataclasses.dataclass(frozen=True)
class Run:
    """One run of a sweep: a sample flown by a controller, and its stable id."""

    sample: Sample
    controller: str
    run_id: str


@dataclasses.dataclass(frozen=True)
class Plan:
    """A checked sweep ready to fly: its runs and the design of each design settings."""

    sweep: Sweep
    runs: tuple[Run, ...]
    designs: Mapping[DesignSettings, ProportionalDesign]

    def design(self, run: Run) -> ProportionalDesign:
        return self.designs[run.sample.scenario.controller.design]


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What :func:`run_sweep` did: the table, the runs flown now and those already
    in the directory, and the files written."""

    table: pd.DataFrame
    flown: int
    reused: int
    files: tuple[Path, ...]


def _canonical(obj):
    """``obj`` as plain JSON data: dataclasses by their compared fields, pydantic models
    by their fields (:meth:`~pydantic.BaseModel.model_dump`), enums by value."""
    if isinstance(obj, BaseModel):
        return _canonical(obj.model_dump())
    if dataclasses.is_dataclass(obj):
        return {f.name: _canonical(getattr(obj, f.name))
                for f in dataclasses.fields(obj) if f.compare}
    if isinstance(obj, Mapping):
        return {str(key): _canonical(value) for key, value in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_canonical(value) for value in obj]
    if isinstance(obj, enum.Enum):
        return obj.value
    return obj


def run_digest(sample: Sample, controller: str) -> str:
    """SHA-256 (hex) of what the sweep makes of a run: the controller and the sample's
    scenario, faults and controller settings included (not the file it was read from)."""
    scenario = _canonical(sample.scenario)
    del scenario["source"]  # the same scenario from another working directory
    text = json.dumps({"controller": controller, "scenario": scenario}, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def run_id(sample: Sample, controller: str) -> str:
    """``<sample>-<controller>-<hash>``, a file name (:func:`run_digest`)."""
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", controller)
    return f"{sample.index:04d}-{name}-{run_digest(sample, controller)[:12]}"


def _check_controller(run: Run, design: ProportionalDesign) -> None:
    """Build the run's controller and start its network: refuses its hyper-parameters
    as a run would, at its first frame."""
    settings = run.sample.scenario.controller
    controller = make_controller(run.controller, design, settings,
                                 sim=scenario_simulation(run.sample.scenario))
    if isinstance(controller, NeuroFlightController):
        controller.network.start(len(settings.input_scale), _SURFACE_COUNT)


def _check_faults(sweep: Sweep) -> None:
    """Each distinct fault set against the aircraft: hooks and the model's properties."""
    where = sweep.where("faults" if "faults" in sweep.key_lines else "base")
    sim = None
    seen = set()
    for sample in sweep.samples:
        faults = sample.scenario.faults
        if faults in seen:
            continue
        seen.add(faults)
        try:
            if sim is None:
                sim = scenario_simulation(sample.scenario)
            FaultSchedule(faults, sim)
        except ConfigError as exc:
            raise ConfigError(f"{where}: sample {sample.index}: {exc}") from exc


def prepare(sweep: Sweep) -> Plan:
    """The runs of ``sweep`` with every distinct design computed and every distinct
    controller built once; a problem is a :class:`~nfc.errors.ConfigError` at the
    sweep file's ``parameters`` naming the sample and the controller."""
    runs = tuple(Run(sample, controller, run_id(sample, controller))
                 for sample in sweep.samples for controller in sweep.controllers)
    _check_faults(sweep)
    designs: dict[DesignSettings, ProportionalDesign] = {}
    built = set()
    for run in runs:
        try:
            settings = run.sample.scenario.controller
            key = (run.controller, settings)
            if settings.design not in designs:
                designs[settings.design] = design_for(scenario_simulation(run.sample.scenario),
                                                      settings.design)
            if key not in built:
                _check_controller(run, designs[settings.design])
                built.add(key)
        except NfcError as exc:
            raise ConfigError(f"{sweep.where('parameters')}: sample {run.sample.index}, "
                              f"controller {run.controller}: {exc}") from exc
    return Plan(sweep, runs, designs)


def fly(run: Run, design: ProportionalDesign) -> dict:
    """Fly ``run`` with ``design`` (in a worker): its row, without ``success``."""
    scenario = run.sample.scenario
    row = {"sample": run.sample.index, "controller": run.controller, **run.sample.values}
    try:
        result = run_scenario(scenario, make_controller(run.controller, design,
                                                        scenario.controller,
                                                        sim=scenario_simulation(scenario)))
    except Exception as exc:  # a failed run is a result of the sweep, not its end
        return {**row, "status": "error",
                "error": " ".join(f"{type(exc).__name__}: {exc}".split())}
    summary = {key: value for key, value in result.summary().items()
               if key not in row and not isinstance(value, (Mapping, list, tuple))}
    return {**row, "status": "ok" if result.complete else "incomplete",
            "error": result.stop_reason, **summary}


def results_table(rows: Sequence[Mapping], success: Mapping[str, float]) -> pd.DataFrame:
    """The table of ``rows`` (in order) with ``success`` inserted after ``error``: status
    ``ok`` and every metric of ``success`` at most its bound."""
    table = pd.DataFrame(list(rows))
    ok = table["status"] == "ok"
    for metric, bound in success.items():
        # A metric no run has (every run failed) is no success; a flag (unstable)
        # compares as 0/1, null as NaN (no success).
        ok &= (table[metric].astype(float) <= float(bound)) if metric in table else False
    table.insert(table.columns.get_loc("error") + 1, "success", ok)
    return table


def format_summary(table: pd.DataFrame) -> str:
    """Per controller: runs, successes, runs flagged unstable (:mod:`nfc.campaign.metrics`) and
    the median of :data:`KEY_METRICS` over the runs that have them."""
    groups = table.groupby("controller", sort=False)
    summary = pd.DataFrame({"runs": groups.size(), "successes": groups["success"].sum()})
    if "unstable" in table:
        summary["unstable"] = (table["unstable"] == True).groupby(  # noqa: E712 - objects
            table["controller"], sort=False).sum()
    for metric in KEY_METRICS:
        if metric in table:
            summary[f"median {metric}"] = table[metric].astype(float).groupby(
                table["controller"], sort=False).median()
    return summary.to_string(float_format=lambda v: f"{v:.4g}")


def _row_path(out: Path, run: Run) -> Path:
    return out / RUNS_DIR / f"{run.run_id}.json"


def _claim(out: Path, sweep: Sweep) -> None:
    """Make ``out`` the directory of ``sweep`` (refusing one of another sweep) and record it."""
    record = out / SWEEP_JSON
    if record.is_file():
        try:
            name = json.loads(record.read_text(encoding="utf-8"))["name"]
        except (ValueError, KeyError, TypeError) as exc:
            raise ConfigError(f"{record}: not a sweep record ({exc}); use another "
                              "output directory") from exc
        if name != sweep.name:
            raise ConfigError(f"{record}: {out} holds the results of sweep {name!r}, not of "
                              f"{sweep.name!r} ({sweep.where('name')}); use another output "
                              "directory")
    (out / RUNS_DIR).mkdir(parents=True, exist_ok=True)
    write_json(record, {"name": sweep.name, "source": sweep.source,
                        "sha256": hashlib.sha256(sweep.text.encode("utf-8")).hexdigest(),
                        "text": sweep.text})


@contextlib.contextmanager
def _executor(workers: int | None, scheduler: str | None) -> Iterator[concurrent.futures.Executor]:
    """Local worker processes, or the Dask cluster at ``scheduler``."""
    if scheduler is None:
        # spawn: workers start clean, with no copy of this process's JSBSim or threads.
        # They ignore Ctrl-C, which reaches them too: this process stops the sweep.
        with concurrent.futures.ProcessPoolExecutor(
                workers or os.cpu_count(), mp_context=multiprocessing.get_context("spawn"),
                initializer=signal.signal, initargs=(signal.SIGINT, signal.SIG_IGN)) as pool:
            yield pool
        return
    from distributed import Client  # only a cluster needs it

    try:
        client = Client(scheduler)
    except OSError as exc:
        raise ConfigError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}") from exc
    with client:
        yield client.get_executor(pure=False)


def _fly_all(plan: Plan, todo: Sequence[Run], out: Path, workers: int | None,
             scheduler: str | None, quiet: bool) -> None:
    bar = tqdm(total=len(plan.runs), initial=len(plan.runs) - len(todo), unit="run",
               desc=plan.sweep.name, file=sys.stderr, disable=quiet or not sys.stderr.isatty())
    with bar, _executor(workers, scheduler) as pool:
        futures = {pool.submit(fly, run, plan.design(run)): run for run in todo}
        try:
            for future in concurrent.futures.as_completed(futures):
                write_json(_row_path(out, futures[future]), future.result())
                bar.update()
        finally:  # interrupted: the runs not flown are left to a re-run
            for future in futures:
                future.cancel()


#: Renders a sweep's plots: (results table, key metrics, swept parameter paths,
#: success criteria) -> PNG bytes keyed by file name.
SweepPlot = Callable[..., dict[str, bytes]]


def _write_results(table: pd.DataFrame, sweep: Sweep, out: Path, plot: SweepPlot | None
                   ) -> tuple[Path, ...]:
    """Write the table, and ``plot``'s plots (rendered first: a failing plot
    writes nothing); the paths written."""
    pngs = plot(table, KEY_METRICS, [p.path for p in sweep.parameters],
                sweep.success) if plot else {}
    parquet = io.BytesIO()
    table.to_parquet(parquet, index=False)
    write_bytes(out / RESULTS_PARQUET, parquet.getvalue())
    write_csv(out / RESULTS_CSV, table)
    for name, png in pngs.items():
        write_bytes(out / name, png)
    return (out / RESULTS_PARQUET, out / RESULTS_CSV) + tuple(out / name for name in pngs)


def run_sweep(plan: Plan, out_dir: str | os.PathLike[str], *, workers: int | None = None,
              scheduler: str | None = None, plot: SweepPlot | None = None,
              quiet: bool = False) -> Outcome:
    """Fly the runs of ``plan`` not yet in ``out_dir`` and write the results (module
    docstring); ``workers`` local processes, or the Dask cluster at ``scheduler``."""
    out = Path(out_dir)
    _claim(out, plan.sweep)
    todo = [run for run in plan.runs if not _row_path(out, run).is_file()]
    if todo:
        _fly_all(plan, todo, out, workers, scheduler, quiet)
    rows = [json.loads(_row_path(out, run).read_text(encoding="utf-8")) for run in plan.runs]
    table = results_table(rows, plan.sweep.success)
    files = _write_results(table, plan.sweep, out, plot)
    return Outcome(table, len(todo), len(plan.runs) - len(todo), files)
