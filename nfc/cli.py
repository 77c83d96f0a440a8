"""The ``nfc`` command line.

Implemented subcommands (``nfc <command> --help`` for each)::

    nfc list [--json]
    nfc trim --aircraft NAME --vt-mps V --alt-m H [--psi-deg X] [--lateral beta|phi] [--json]
    nfc linearize --aircraft NAME --vt-mps V --alt-m H [--throttle] [--json]
    nfc run SCENARIO --out DIR [--controller none|p|rbf|grbf|module:Class|file.py:Class] [--plots]
    nfc reproduce --out DIR [--scenario SCENARIO] [--no-plots]
    nfc bench [--scenario SCENARIO] [--repeat N] [--json]
    nfc sweep SWEEP --out DIR [--workers N | --scheduler ADDRESS] [--no-plots] [--quiet]

Exit codes: 0 success; 2 an error of the user's input (an invalid argument,
file, aircraft or flight condition), printed as one line
``nfc: error: <message>`` on stderr without a traceback; 3 a run that stopped
early (left the aerodynamic data's range), whose outputs are still written;
130 interrupted.  JSON on stdout is one valid JSON document (NaN as null).

Each subcommand is a function in :data:`COMMANDS` that adds its parser and
sets its handler, ``handler(args) -> exit code``; a new subcommand is one more
such function.  SCENARIO and SWEEP are files or the names of shipped ones
(:mod:`nfc.resources`, ``nfc list``).  ``--controller`` takes a built-in name or
the user's own controller class, ``package.module:Class`` (imported with the
current directory on the import path) or ``path/to/file.py:Class``, following
:mod:`nfc.control.protocol` (README, "Bring your own controller").
"""
from __future__ import annotations

import argparse
import math
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from .errors import ConfigError, NfcError, TrimError
from .control.factory import design_for, make_controller
from .control.plugins import check_controller_spec
from .plant.linearize import linearize
from .io.output import json_text, run_files, write_run
from .campaign.runner import run_scenario, scenario_simulation
from .config.scenario import load_scenario
from .plant.sim import Simulation
from .plant.trim import LATERAL_MODES, trim
from .resources import scenario_path, shipped_aircraft, shipped_scenarios

EXIT_OK = 0
EXIT_ERROR = 2
EXIT_INCOMPLETE = 3
EXIT_INTERRUPTED = 130

# Errors about paths the user gave (a scenario file, an output directory).
PATH_ERRORS = (FileNotFoundError, PermissionError, FileExistsError, NotADirectoryError,
               IsADirectoryError)

# Unit of a quantity from the suffix of its name (longest suffixes first).
UNIT_SUFFIXES = (("_radps2", "rad/s^2"), ("_mps2", "m/s^2"), ("_dps", "deg/s"),
                 ("_deg", "deg"), ("_mps", "m/s"), ("_m", "m"), ("_s", "s"))

# Values of the trim table, in order.
TRIM_VALUES = ("alpha_deg", "beta_deg", "phi_deg", "theta_deg", "elevator_deg", "aileron_deg",
               "rudder_deg", "throttle")
# Metrics of summary.json printed after a run (when not null; the last two never are).
RUN_METRICS = ("alpha_rms_err_deg", "mu_dot_rms_err_dps", "beta_rms_err_deg", "beta_max_abs_deg",
               "neurons_final")


class ArgumentParser(argparse.ArgumentParser):
    """An argparse parser whose usage errors are one line ``nfc: error: ...``, exit 2."""

    def error(self, message: str):
        print(f"nfc: error: {one_line(message)} (see '{self.prog} --help')", file=sys.stderr)
        self.exit(EXIT_ERROR)


def one_line(text: str) -> str:
    """``text`` with every run of white space, newlines included, as one space."""
    return " ".join(str(text).split())


def unit(name: str) -> str:
    """The unit of the quantity ``name`` from its suffix (``throttle``: 0..1)."""
    if name == "throttle":
        return "0..1"
    return next((u for suffix, u in UNIT_SUFFIXES if name.endswith(suffix)), "")


# ----------------------------------------------------------- argument types
def _number(text: str, unit_text: str, minimum: float, strict: bool) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    ok = math.isfinite(value) and (value > minimum if strict else value >= minimum)
    if not ok:
        bound = f" {'>' if strict else '>='} {minimum:g}" if math.isfinite(minimum) else ""
        raise argparse.ArgumentTypeError(
            f"expected a finite number{bound} [{unit_text}], got '{text}'")
    return value


def positive(unit_text: str) -> Callable[[str], float]:
    """Argument type: a finite number > 0 in ``unit_text``."""
    return lambda text: _number(text, unit_text, 0.0, strict=True)


def non_negative(unit_text: str) -> Callable[[str], float]:
    """Argument type: a finite number >= 0 in ``unit_text``."""
    return lambda text: _number(text, unit_text, 0.0, strict=False)


def finite(unit_text: str) -> Callable[[str], float]:
    """Argument type: any finite number in ``unit_text``."""
    return lambda text: _number(text, unit_text, -math.inf, strict=False)


def controller_spec(text: str) -> str:
    """Argument type: a controller name or ``module:Class`` spec (syntax only)."""
    try:
        return check_controller_spec(text)
    except ConfigError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from exc


# ------------------------------------------------------------ text output
def _table(rows: Sequence[tuple[str, float]], fmt: str) -> str:
    """Aligned lines ``name  value  unit``."""
    width = max(len(name) for name, _ in rows)
    return "\n".join(f"  {name:<{width}}  {value:>14{fmt}}  {unit(name)}".rstrip()
                     for name, value in rows)


def _condition(trim_dict: dict) -> str:
    return (f"{trim_dict['aircraft']} in level flight at V_t = {trim_dict['vt_mps']:g} m/s, "
            f"h = {trim_dict['alt_m']:g} m, psi = {trim_dict['psi_deg']:g} deg")


def format_trim(trim_dict: dict) -> str:
    """The readable table of a :meth:`TrimResult.to_dict`."""
    return "\n".join([
        f"trim of {_condition(trim_dict)} (lateral unknown: {trim_dict['lateral_unknown']})",
        _table([(k, trim_dict[k]) for k in TRIM_VALUES], ".6f"),
        f"residuals (max {trim_dict['max_residual']:.3g})",
        _table(list(trim_dict["residuals"].items()), ".3e"),
    ])


def _matrix(title: str, M: np.ndarray, rows: Sequence[str], cols: Sequence[str]) -> str:
    text = pd.DataFrame(M, index=list(rows), columns=list(cols)).to_string(
        float_format=lambda v: f"{v:.4g}")
    return f"{title}\n{text}"


def _eigenvalues(A: np.ndarray) -> str:
    lines = ["eigenvalues of A [1/s]  (natural frequency [rad/s], damping ratio)"]
    for z in sorted(np.linalg.eigvals(A), key=lambda z: (z.real, z.imag)):
        wn = abs(z)
        mode = f"  (wn = {wn:.4g}, zeta = {-z.real / wn:.4g})" if z.imag and wn else ""
        lines.append(f"  {z.real:+.5g} {z.imag:+.5g}j{mode}")
    return "\n".join(lines)


def format_linear_model(trim_dict: dict, model) -> str:
    """The state, input and output order with units, A, B, C and the eigenvalues."""
    def order(names):
        return ", ".join(f"{n} [{unit(n)}]" for n in names)

    return "\n\n".join([
        f"linearization about the trim of {_condition(trim_dict)}:  x' = A x + B u,  y = C x",
        f"states  x: {order(model.state_names)}\ninputs  u: {order(model.input_names)}\n"
        f"outputs y: {order(model.output_names)}",
        _matrix("A (rows: state derivatives, per second)", model.A, model.state_names,
                model.state_names),
        _matrix("B", model.B, model.state_names, model.input_names),
        _matrix("C", model.C, model.output_names, model.state_names),
        _eigenvalues(model.A),
    ])


def format_run(summary: dict) -> str:
    """A short summary of a run: outcome, size, a few metrics and, for a run flagged
    unstable (:mod:`nfc.campaign.metrics`), why."""
    outcome = "complete" if summary["complete"] else "incomplete"
    head = (f"{summary['scenario']} (controller {summary['controller']}): {outcome}, "
            f"{summary['frames']} frames, {summary['sim_time_s']:g} s simulated in "
            f"{summary['wall_time_s']:.2f} s")
    rows = [(k, summary[k]) for k in RUN_METRICS if summary[k] is not None]
    text = f"{head}\n{_table(rows, '.4g')}"
    if summary.get("unstable"):
        text += f"\n  unstable: {summary['unstable_reason']}"
    return text


# ------------------------------------------------------------------ plots
# Imported only when asked for: matplotlib is needed only to plot.
def _run_plot(wanted: bool):
    if not wanted:
        return None
    from .plots.plotting import render_run

    return render_run


def _paper_figures():
    from .plots.plotting import render_paper_figures

    return render_paper_figures


def _sweep_plot():
    from .plots.sweepplots import render_sweep

    return render_sweep


# ------------------------------------------------------------- subcommands
def _add_flight_condition(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--aircraft", required=True, metavar="NAME",
                        help="aircraft profile: a name in aircraft/ (e.g. f16_tp1538) or a "
                             "profile .yaml path")
    parser.add_argument("--vt-mps", required=True, type=positive("m/s"), metavar="V",
                        help="true airspeed [m/s], > 0")
    parser.add_argument("--alt-m", required=True, type=non_negative("m"), metavar="H",
                        help="altitude above sea level [m], >= 0")


def _add_json(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--json", action="store_true",
                        help=f"print {what} as one JSON object on stdout (NaN as null)")


def _print(as_json: bool, result: dict, text: Callable[[], str]) -> None:
    """Print ``result`` as JSON, or else the readable ``text()``."""
    sys.stdout.write(json_text(result) if as_json else text() + "\n")


def _trimmed(args: argparse.Namespace, **options):
    sim = Simulation(args.aircraft)
    return sim, trim(sim, args.vt_mps, args.alt_m, **options)


def add_trim(commands) -> None:
    """``nfc trim``: trim wings-level, unaccelerated level flight."""
    p = commands.add_parser(
        "trim", help="trim the aircraft in level flight",
        description="Trim wings-level, unaccelerated level flight at a true airspeed and "
                    "altitude: solve the six force and moment equations for alpha, elevator, "
                    "throttle and the lateral unknowns (aileron, rudder and beta with phi = 0, "
                    "or phi with beta = 0).  A condition that cannot be trimmed is an error "
                    "saying why.",
        epilog="example: nfc trim --aircraft f16_tp1538 --vt-mps 152.4 --alt-m 1000 --json")
    _add_flight_condition(p)
    p.add_argument("--psi-deg", type=finite("deg"), default=0.0, metavar="X",
                   help="heading [deg] (default 0)")
    p.add_argument("--lateral", choices=LATERAL_MODES, default="beta",
                   help="lateral unknown: beta (wings level, default) or phi (zero sideslip)")
    _add_json(p, "the trim (state, controls, residuals)")
    p.set_defaults(handler=_trim)


def _trim(args: argparse.Namespace) -> int:
    _, point = _trimmed(args, psi_deg=args.psi_deg, lateral=args.lateral)
    result = point.to_dict()
    _print(args.json, result, lambda: format_trim(result))
    return EXIT_OK


def add_linearize(commands) -> None:
    """``nfc linearize``: the linear model about a level-flight trim."""
    p = commands.add_parser(
        "linearize", help="linearize the aircraft about a level-flight trim",
        description="Trim in level flight, then linearize by central differences: "
                    "x' = A x + B u, y = C x + D u with the states "
                    "[vt_mps, alpha_deg, beta_deg, phi_deg, theta_deg, psi_deg, p_dps, q_dps, "
                    "r_dps, alt_m], the surface deflections as inputs and the outputs "
                    "[alpha_deg, beta_deg, mu_dot_dps, p_dps, q_dps, r_dps, vt_mps].",
        epilog="example: nfc linearize --aircraft f16_tp1538 --vt-mps 70 --alt-m 1000")
    _add_flight_condition(p)
    p.add_argument("--throttle", action="store_true", help="add the throttle as a fourth input")
    _add_json(p, '{"trim": ..., "model": ...} with named rows and columns')
    p.set_defaults(handler=_linearize)


def _linearize(args: argparse.Namespace) -> int:
    sim, point = _trimmed(args)
    model = linearize(sim, point, throttle=args.throttle)
    trim_dict = point.to_dict()
    _print(args.json, {"trim": trim_dict, "model": model.to_dict()},
           lambda: format_linear_model(trim_dict, model))
    return EXIT_OK


def add_run(commands) -> None:
    """``nfc run``: fly one scenario and write its outputs."""
    p = commands.add_parser(
        "run", help="fly a scenario and write its time series and summary",
        description="Trim at the scenario's initial condition and fly it, open loop (surface "
                    "offsets; --controller none) or closed loop: with a built-in controller "
                    "designed at the scenario's design point, or with your own controller "
                    "class (README, 'Bring your own controller').  Writes DIR/timeseries.csv "
                    "(one row per frame) and DIR/summary.json, with --plots also "
                    "DIR/timeseries.png.  A run that leaves the range of the aerodynamic data "
                    "is still written; it exits with code 3 and prints the stop reason on "
                    "stderr.",
        epilog="examples: nfc run scenarios/doublet.yaml --out results/doublet --plots; "
               "nfc run scenarios/pid_doublet.yaml --out results/pid "
               "--controller examples.pid_controller:PidController")
    p.add_argument("scenario", metavar="SCENARIO",
                   help="scenario file, or the name of a shipped scenario (see 'nfc list')")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output directory (created if missing; its files are replaced)")
    p.add_argument("--controller", type=controller_spec, default="none", metavar="CONTROLLER",
                   help="none: open loop (default); p: the proportional controller; rbf: with "
                        "the fixed RBF network; grbf: with the growing RBF network; "
                        "grbf_paper: the GRBFN with the paper's rule as written (Eq. 34); "
                        "p_sched: P with K_p scheduled on the dynamic pressure; grbf_sched: "
                        "the GRBFN on top of p_sched; "
                        "package.module:Class or path/to/file.py:Class: your own controller "
                        "class (see nfc.control.protocol), constructed as Class(design, "
                        "settings), e.g. examples.pid_controller:PidController from the "
                        "repository's root")
    p.add_argument("--plots", action="store_true", help="also write the plot of the run")
    p.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    scenario = load_scenario(scenario_path(args.scenario))
    sim = scenario_simulation(scenario)  # an unknown aircraft fails here, before any design
    controller, settings = None, None
    if args.controller != "none":
        settings = scenario.controller
        controller = make_controller(args.controller, design_for(sim, settings.design), settings,
                                     sim=sim)
    try:
        result = run_scenario(scenario, controller)
    except TrimError as exc:  # the only trim of run_scenario: the initial condition
        raise TrimError(f"{scenario.where('initial')}: {exc}") from exc
    summary = write_run(result, args.out, plot=_run_plot(args.plots),
                        settings=settings.to_dict() if settings else None)
    for path in run_files(args.out, plots=args.plots):
        print(f"wrote {path}")
    print(format_run(summary))
    if not result.complete:
        print(f"nfc: run incomplete: {one_line(result.stop_reason)}", file=sys.stderr)
        return EXIT_INCOMPLETE
    return EXIT_OK


DEFAULT_MANEUVER = "stability_axis_roll"


def add_reproduce(commands) -> None:
    """``nfc reproduce``: the paper's four runs, figures and report."""
    p = commands.add_parser(
        "reproduce", help="reproduce the paper: P (linear, nonlinear), RBFN and GRBFN",
        description="Fly the high-alpha stability-axis roll four times -- the proportional "
                    "controller on the linearization (p_linear) and on the JSBSim model (p), "
                    "with the fixed 15-unit RBFN (rbf) and with the growing, fully tuned RBFN "
                    "(grbf) -- and write DIR/<run>/timeseries.csv and summary.json, "
                    "DIR/summary.json (keyed by run), DIR/design.json, DIR/report.md and the "
                    "paper's figures.",
        epilog="example: nfc reproduce --out results")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--scenario", default=DEFAULT_MANEUVER, metavar="SCENARIO",
                   help="the maneuver: a file or a shipped scenario name (default: "
                        f"{DEFAULT_MANEUVER})")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.set_defaults(handler=_reproduce)


def _reproduce(args: argparse.Namespace) -> int:
    from .campaign.reproduce import RUN_TITLES, run_all, targets, write_reproduction

    scenario = load_scenario(scenario_path(args.scenario))
    rep = run_all(scenario, progress=lambda key: print(f"flying {RUN_TITLES[key]} ...",
                                                       flush=True))
    plots = not args.no_plots
    summaries = write_reproduction(rep, args.out, plot_run=_run_plot(plots),
                                   plot_figures=_paper_figures() if plots else None)
    print(f"wrote {Path(args.out) / 'report.md'} and the runs under {args.out}/")
    for target, measured, met in targets(summaries):
        print(f"  [{'met ' if met else 'MISS'}] {target}: {measured}")
    return EXIT_OK if all(s["complete"] for s in summaries.values()) else EXIT_INCOMPLETE


def add_bench(commands) -> None:
    """``nfc bench``: wall time per simulated second, bare vs P vs GRBFN."""
    p = commands.add_parser(
        "bench", help="benchmark: bare JSBSim stepping vs the P controller vs the GRBFN",
        description="Fly the maneuver in one process with fixed inputs and no controller "
                    "(bare), with the P controller and with the GRBFN; report the wall time "
                    "of the frame loop per simulated second and the ratios to bare stepping.")
    p.add_argument("--scenario", default=DEFAULT_MANEUVER, metavar="SCENARIO",
                   help="the maneuver: a file or a shipped scenario name (default: "
                        f"{DEFAULT_MANEUVER})")
    p.add_argument("--repeat", type=int, default=3, help="repetitions, the best is kept")
    _add_json(p, "the timings")
    p.set_defaults(handler=_bench)


def _bench(args: argparse.Namespace) -> int:
    from .campaign.bench import run_bench

    if args.repeat < 1:
        raise ConfigError(f"--repeat must be >= 1, got {args.repeat}")
    result = run_bench(load_scenario(scenario_path(args.scenario)), repeat=args.repeat)
    _print(args.json, result, lambda: "\n".join(
        f"  {k:<26} {v:.6g}" if isinstance(v, float) else f"  {k:<26} {v}"
        for k, v in result.items()))
    return EXIT_OK


def add_sweep(commands) -> None:
    """``nfc sweep``: fly a grid or Monte Carlo sweep of runs in parallel, resumably."""
    p = commands.add_parser(
        "sweep", help="fly a grid or Monte Carlo sweep of a scenario (faults, conditions, "
                      "settings) with several controllers",
        description="Fly every (sample, controller) run of a sweep file (see nfc/config/sweepfile.py) "
                    "on local worker processes or on a Dask cluster, after checking every run's "
                    "scenario, faults and controller.  Each finished run is written at once as "
                    "DIR/runs/<run_id>.json: a re-run with the same DIR flies only the runs "
                    "missing there.  Writes DIR/results.parquet and DIR/results.csv (one row per "
                    "run: parameters, status, success, summary metrics) and, unless --no-plots, "
                    "DIR/metrics.png and DIR/success_map.png, then prints per controller the "
                    "runs, successes and median metrics.  Runs that fail or stop early are rows "
                    "of the table (status error or incomplete), not errors of the command.",
        epilog="example: nfc sweep scenarios/sweeps/elevator_effectiveness.yaml "
               "--out results/sweeps/elevator_effectiveness")
    p.add_argument("sweep", metavar="SWEEP",
                   help="sweep file (see nfc/config/sweepfile.py), or a shipped one by name, "
                        "e.g. sweeps/delta_b")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="output directory (created if missing; one sweep per directory)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="local worker processes (default: the number of CPUs)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="fly on the Dask distributed cluster whose scheduler is at ADDRESS "
                            "(e.g. tcp://10.0.0.5:8786) instead of local processes")
    p.add_argument("--no-plots", action="store_true", help="skip the plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(handler=_sweep)


def _sweep(args: argparse.Namespace) -> int:
    from .campaign.sweep import format_summary, prepare, run_sweep
    from .config.sweepfile import load_sweep

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be >= 1, got {args.workers}")
    plan = prepare(load_sweep(scenario_path(args.sweep)))
    outcome = run_sweep(plan, args.out, workers=args.workers, scheduler=args.scheduler,
                        plot=None if args.no_plots else _sweep_plot(), quiet=args.quiet)
    for path in outcome.files:
        print(f"wrote {path}")
    print(f"{plan.sweep.name}: {len(plan.runs)} runs ({outcome.flown} flown now, "
          f"{outcome.reused} already in {args.out})")
    print(format_summary(outcome.table))
    return EXIT_OK


def add_list(commands) -> None:
    """``nfc list``: the aircraft and scenarios the package ships."""
    p = commands.add_parser(
        "list", help="list the shipped aircraft profiles and scenarios",
        description="List the aircraft profiles (names for --aircraft and a scenario's "
                    "aircraft:) and the scenario, sweep and suite files (names for nfc run, "
                    "nfc sweep and --scenario) that come with the package, and where they are.")
    _add_json(p, '{"aircraft": [...], "scenarios": [...]}')
    p.set_defaults(handler=_list)


def _list(args: argparse.Namespace) -> int:
    from .resources import AIRCRAFT_ROOT, SCENARIO_ROOT

    result = {"aircraft": shipped_aircraft(), "scenarios": shipped_scenarios()}
    _print(args.json, result, lambda: "\n".join(
        [f"aircraft ({AIRCRAFT_ROOT}):"] + [f"  {name}" for name in result["aircraft"]]
        + [f"scenarios ({SCENARIO_ROOT}):"] + [f"  {name}" for name in result["scenarios"]]))
    return EXIT_OK


#: Functions adding one subcommand each to the subparsers of :func:`build_parser`.
COMMANDS: list[Callable] = [add_list, add_trim, add_linearize, add_run, add_reproduce, add_bench, add_sweep]


def build_parser() -> ArgumentParser:
    """The ``nfc`` parser with every subcommand of :data:`COMMANDS`."""
    parser = ArgumentParser(
        prog="nfc",
        description="Neuro-flight-control research on JSBSim: trim, linearize and fly "
                    "scenarios with conventional and RBF network controllers.",
        epilog="'nfc <command> --help' describes each command.  Exit codes: 0 ok, 2 error, "
               "3 run stopped early, 130 interrupted.")
    commands = parser.add_subparsers(dest="command", metavar="<command>", required=True)
    for add in COMMANDS:
        add(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``nfc`` command line on ``argv`` (default ``sys.argv[1:]``); the exit code.

    numpy's and scipy's RuntimeWarnings (overflow, invalid value) are not printed: a
    message of several lines on stderr is not a result; what they warn of shows in
    the result or in the one-line error.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return _main(argv)


def _main(argv: Sequence[str] | None) -> int:
    try:
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as exc:  # --help (0) and usage errors (2, already printed)
            return exc.code if isinstance(exc.code, int) else EXIT_ERROR
        return args.handler(args)
    except NfcError as exc:
        return _fail(str(exc))
    except PATH_ERRORS as exc:
        return _fail(f"{exc.strerror}: {exc.filename}" if exc.filename else str(exc))
    except KeyboardInterrupt:
        print("nfc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def _fail(message: str) -> int:
    print(f"nfc: error: {one_line(message)}", file=sys.stderr)
    return EXIT_ERROR


if __name__ == "__main__":
    sys.exit(main())
