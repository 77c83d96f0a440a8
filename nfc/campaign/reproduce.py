"""Reproduction of the paper's experiment (section 3.3).

Six runs of the high-alpha stability-axis roll, keyed as in ``summary.json``:

``p_linear``  the proportional controller on the linearization about the
              maneuver's initial trim (point A) -- Fig. 2, dashed;
``p``         the proportional controller alone on the JSBSim model -- Fig. 2;
``rbf``       P + the fixed 15-unit RBFN, weights only -- Fig. 3;
``grbf``      P + the growing, fully tuned RBFN -- Fig. 3, 4, 5;
``grbf_paper`` the same with Eq. (34) as written (no update beyond the weight bound);
``p_sched``   P with K_p interpolated on the dynamic pressure over LQR designs at
              several trims (not in the paper; a baseline for the adaptive ones).

:func:`run_all` flies them, after a warm-up of a few frames each so that
numba's compilation (or the loading of its cache) is not in any run's wall
time; :func:`targets` checks the paper's statements against the measured
metrics; :func:`report_markdown` writes the report; :func:`write_reproduction`
writes every file, whose names :data:`REPRODUCTION_LAYOUT` lists.  The
plant's integration (frame time ``dt_s`` and ``substeps``, JSBSim steps per
frame: the scenario's, else the profile's) is recorded in ``design.json``, the
report and each nonlinear run's ``summary.json``.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

from ..control.design import ProportionalDesign
from ..io.output import (RUN_LAYOUT, Layout, RunPlot, write_bytes, write_json, write_run,
                         write_text)
from ..control.factory import design_for, make_controller
from ..control.settings import ControllerSettings
from .metrics import FINAL_WINDOW_S, SURFACES
from .runner import RunResult, run_scenario, scenario_simulation
from ..config.scenario import Scenario

RUNS = ("p_linear", "p", "rbf", "grbf", "grbf_paper", "p_sched", "p_inner")
#: Runs whose controller has a network (the others have no neurons to count).
NETWORK_RUNS = ("rbf", "grbf", "grbf_paper")
#: The paper's figures (:func:`nfc.plots.plotting.render_paper_figures`).
FIG2_PNG = "fig2_p_linear_vs_nonlinear.png"
FIG3_PNG = "fig3_rbfn_vs_grbfn.png"
FIG4_PNG = "fig4_controls_grbfn.png"
FIG5_PNG = "fig5_flight_path_grbfn.png"
NEURONS_PNG = "neurons.png"
#: Beyond the paper: the GRBFN beside the baselines and the rule as written.
BASELINES_PNG = "baselines.png"
SUMMARY_JSON = "summary.json"
DESIGN_JSON = "design.json"
REPORT_MD = "report.md"
#: What :func:`write_reproduction` writes (anything else in its directory is refused).
REPRODUCTION_LAYOUT = Layout(frozenset({SUMMARY_JSON, DESIGN_JSON, REPORT_MD, FIG2_PNG, FIG3_PNG,
                                        FIG4_PNG, FIG5_PNG, NEURONS_PNG, BASELINES_PNG}),
                             {key: RUN_LAYOUT for key in RUNS})
#: Simulated time of each warm-up flight [s].
WARM_UP_S = 0.05
RUN_TITLES = {"p_linear": "P, linear model", "p": "P, nonlinear", "rbf": "P + RBFN (15, weights)",
              "grbf": "P + GRBFN (fully tuned)", "grbf_paper": "P + GRBFN, Eq. 34 as written",
              "p_sched": "P, K_p scheduled on q_bar", "p_inner": "P on the GRBFN's inner loop"}
PAPER = {
    "p_linear": "performs quite well on the linear model (Fig. 2)",
    "p": "tracking deteriorates greatly on the nonlinear model; beta about 5 deg (Fig. 2)",
    "rbf": "poor performance with weights-only tuning, 15 fixed units (Fig. 3)",
    "grbf": "good alpha and mu_dot tracking, beta within 1 deg, no saturation, 12 units "
            "(Fig. 3-4)",
    "grbf_paper": "the tuning rule of Eq. (34): no update while ||W|| > sqrt(h) N",
    "p_sched": "(not in the paper: K_p from LQR designs at several trims)",
    "p_inner": "(not in the paper: the GRBFN's K_p alone, designed at inner.speed_ratio "
               "times the design speed; what the GRBFN adds to it is the network's)",
}


@dataclass(frozen=True)
class Reproduction:
    results: dict[str, RunResult]
    design: ProportionalDesign
    settings: ControllerSettings
    scenario: Scenario
    #: The JSBSim model's frame time [s] and integration steps per frame.
    dt_s: float
    substeps: int


def run_all(scenario: Scenario, settings: ControllerSettings | None = None,
            runs=RUNS, progress=None) -> Reproduction:
    """Fly ``runs`` of :data:`RUNS` on ``scenario`` with one design of K_p and P;
    ``settings`` default to the scenario's (``controller:`` block over the defaults)."""
    settings = settings or scenario.controller
    sim = scenario_simulation(scenario)
    design = design_for(sim, settings.design)
    short = dataclasses.replace(scenario, duration_s=min(WARM_UP_S, scenario.duration_s))
    for key in runs:  # warm-up: compile the kernels before anything is timed
        _fly(short, key, design, settings, sim)
    results = {}
    for key in runs:
        if progress:
            progress(key)
        results[key] = _fly(scenario, key, design, settings, sim)
    return Reproduction(results, design, settings, scenario, sim.dt_s, sim.substeps)


def _fly(scenario: Scenario, key: str, design: ProportionalDesign,
         settings: ControllerSettings, sim) -> RunResult:
    """Run ``key`` of :data:`RUNS`; ``sim`` designs the gain schedule of ``p_sched``."""
    name = "p" if key == "p_linear" else key
    return run_scenario(scenario, make_controller(name, design, settings, sim=sim),
                        linear=key == "p_linear")


def targets(summaries: dict[str, dict]) -> list[tuple[str, str, bool]]:
    """The paper's targets: (target, measured, met) for each."""
    g, r, p = summaries.get("grbf"), summaries.get("rbf"), summaries.get("p")
    inner = summaries.get("p_inner")
    out = []
    if g:
        out.append(("GRBFN: beta within 1 deg throughout", f"max abs(beta) = {g['beta_max_abs_deg']:.2f} deg",
                    g["beta_max_abs_deg"] < 1.0))
        # The positions lag the commands: a command past a stop (or faster than the
        # rate limit) is saturation even while the surface has not reached the stop.
        pos = ", ".join(f"{s} {100 * g[f'{s}_limit_frac']:.1f} %" for s in SURFACES)
        cmd = ", ".join(f"{s} {100 * g[f'{s}_cmd_limit_frac']:.1f} % (peak "
                        f"{g[f'{s}_cmd_max_abs_deg']:.1f} deg)" for s in SURFACES)
        saturated = any(g[f"{s}_limit_frac"] or g[f"{s}_cmd_limit_frac"] for s in SURFACES)
        out.append(("GRBFN without actuator saturation",
                    f"frames with the position at a limit: {pos}; with the command beyond "
                    f"one: {cmd}", not saturated))
        out.append(("GRBFN ends stable: no limit cycle, no surface command on a stop",
                    g["unstable_reason"] or "no oscillation in the final "
                    f"{FINAL_WINDOW_S:g} s, no command on a stop at the end",
                    g["unstable"] is False))
        out.append(("GRBFN about 12 neurons, fewer than the RBFN's 15",
                    f"{g['neurons_final']} neurons", g["neurons_final"] < 15))
    for other, label in ((r, "weights-only RBFN"), (p, "P controller"),
                         (inner, "P on the same inner loop")):
        if g and other:
            better = (g["alpha_rms_err_deg"] < other["alpha_rms_err_deg"]
                      and g["mu_dot_rms_err_dps"] < other["mu_dot_rms_err_dps"]
                      and g["beta_max_abs_deg"] < other["beta_max_abs_deg"])
            out.append((f"GRBFN errors below the {label}'s",
                        f"alpha RMS {g['alpha_rms_err_deg']:.2f} vs {other['alpha_rms_err_deg']:.2f}"
                        f" deg, mu_dot RMS {g['mu_dot_rms_err_dps']:.2f} vs "
                        f"{other['mu_dot_rms_err_dps']:.2f} deg/s, max abs(beta) "
                        f"{g['beta_max_abs_deg']:.2f} vs {other['beta_max_abs_deg']:.2f} deg",
                        better))
    if p:
        out.append(("P alone lets beta exceed 1 deg (the paper: about 5 deg)",
                    f"max abs(beta) = {p['beta_max_abs_deg']:.2f} deg", p["beta_max_abs_deg"] > 1.0))
    return out


def _fmt(value, digits=2) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    return f"{value:.{digits}f}"


ROWS = [("alpha RMS error [deg]", "alpha_rms_err_deg"), ("alpha max error [deg]", "alpha_max_err_deg"),
        ("mu_dot RMS error [deg/s]", "mu_dot_rms_err_dps"),
        ("mu_dot max error [deg/s]", "mu_dot_max_err_dps"), ("max abs beta [deg]", "beta_max_abs_deg"),
        ("neurons at the end", "neurons_final"),
        ("max abs elevator [deg] (limit 25)", "elevator_max_abs_deg"),
        ("max abs aileron [deg] (limit 20)", "aileron_max_abs_deg"),
        ("max abs rudder [deg] (limit 30)", "rudder_max_abs_deg"),
        ("elevator frames at a limit [%]", "elevator_limit_frac"),
        ("aileron frames at a limit [%]", "aileron_limit_frac"),
        ("rudder frames at a limit [%]", "rudder_limit_frac"),
        ("peak elevator command [deg]", "elevator_cmd_max_abs_deg"),
        ("peak aileron command [deg]", "aileron_cmd_max_abs_deg"),
        ("peak rudder command [deg]", "rudder_cmd_max_abs_deg"),
        ("elevator command beyond a limit [% of frames]", "elevator_cmd_limit_frac"),
        ("aileron command beyond a limit [% of frames]", "aileron_cmd_limit_frac"),
        ("rudder command beyond a limit [% of frames]", "rudder_cmd_limit_frac"),
        ("unstable (limit cycle or on a stop)", "unstable"),
        ("diverged", "diverged"), ("wall time [s]", "wall_time_s")]


def metrics_table(summaries: dict[str, dict]) -> str:
    keys = [k for k in RUNS if k in summaries]
    lines = ["| metric | " + " | ".join(RUN_TITLES[k] for k in keys) + " |",
             "|---|" + "---|" * len(keys)]
    for label, key in ROWS:
        cells = []
        for k in keys:
            v = summaries[k].get(key)
            if key == "neurons_final" and k not in NETWORK_RUNS:
                cells.append("–")
            else:
                cells.append(_fmt(100 * v, 1) if key.endswith("limit_frac") else _fmt(v))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def report_markdown(summaries: dict[str, dict], design: dict, settings: dict, scenario: str,
                    figures: list[str], integration: dict) -> str:
    """report.md: metrics beside the paper's statements, targets, design and settings;
    ``integration`` holds the JSBSim model's ``dt_s`` and ``substeps``."""
    lines = [f"# Reproduction: {scenario}", "",
             "Generated by `nfc reproduce`; every number below was measured in this run.", "",
             "## Metrics", "", metrics_table(summaries), "",
             "Wall times are of whole runs (loading the model, trim, the linearization of "
             f"p_linear, the frame loop), after a warm-up of {WARM_UP_S:g} s of each run "
             "that compiles the numba kernels.", "",
             _integration_text(integration), "",
             "## Beside the paper", "", "| run | the paper says | measured here |", "|---|---|---|"]
    for k in RUNS:
        if k in summaries:
            s = summaries[k]
            lines.append(f"| {RUN_TITLES[k]} | {PAPER[k]} | alpha RMS {_fmt(s['alpha_rms_err_deg'])} "
                         f"deg, mu_dot RMS {_fmt(s['mu_dot_rms_err_dps'])} deg/s, max abs beta "
                         f"{_fmt(s['beta_max_abs_deg'])} deg |")
    lines += ["", "## Targets", "", "| target | measured | met |", "|---|---|---|"]
    lines += [f"| {t} | {m} | {'yes' if ok else '**no**'} |" for t, m, ok in targets(summaries)]
    eig = ", ".join(f"{re:.2f}{im:+.2f}j" for re, im in design["closed_loop_eigenvalues"])
    lines += ["", "## Conventional controller", "",
              f"LQR at the design point V_t = {design['design_point'].get('vt_mps')} m/s, "
              f"h = {design['design_point'].get('alt_m')} m (alpha = "
              f"{design['design_point'].get('alpha_deg', float('nan')):.4f} deg, elevator = "
              f"{design['design_point'].get('elevator_deg', float('nan')):.4f} deg); error states "
              f"{', '.join(design['error_states'])}; Q = {design['Q']}, R = {design['R']}; "
              f"Lyapunov Q_P = {design['Q_lyapunov']}.", "",
              f"Closed-loop eigenvalues of J = A + B K_p: {eig}.", "",
              _inner_text(summaries, settings), "",
              "## Settings", "", "```json", _json(settings), "```", ""]
    if figures:
        lines += ["## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(lines)


def _inner_text(summaries: dict[str, dict], settings: dict) -> str:
    """Where the GRBFN's and p_inner's K_p was designed (``inner`` settings)."""
    inner = settings.get("inner", {})
    vt = next((summaries[k]["design_vt_mps"] for k in ("grbf", "p_inner")
               if "design_vt_mps" in summaries.get(k, {})), None)
    where = f"V_t = {vt:g} m/s" if vt is not None else "the inner loop's trim"
    pitch = inner.get("pitch_speed_ratio")
    apart = (f"; the elevator's loop apart, at `inner.pitch_speed_ratio` = {pitch} of it"
             if pitch else "")
    weight = inner.get("beta_weight_scale", 1.0)
    fade = (f", faded to 1 in V_t from `inner.beta_weight_fade_start` = "
            f"{inner.get('beta_weight_fade_start')} to `inner.beta_weight_fade_end` = "
            f"{inner.get('beta_weight_fade_end')} times the design speed"
            if weight != 1.0 and inner.get("beta_weight_fade_start") else "")
    priced = (f", beta's weight times `inner.beta_weight_scale` = {weight}{fade}"
              if weight != 1.0 else "")
    return (f"The GRBFN and p_inner fly K_p, B_0 and P designed at {where} "
            f"(`inner.speed_ratio` = {inner.get('speed_ratio')} of the design speed, same "
            f"altitude and weights{priced}{apart}), each surface's row scaled by min(1, (q_bar_d / "
            f"q_bar)^m), m = `inner.qbar_exponent` = {inner.get('qbar_exponent')} for the "
            f"aileron and rudder and `inner.elevator_qbar_exponent` = "
            f"{inner.get('elevator_qbar_exponent')} for the elevator, and track a roll-rate "
            f"command limited to L sqrt(q_bar / q_bar_d), L = `inner.roll_rate_limit_dps` = "
            f"{inner.get('roll_rate_limit_dps')} deg/s (0: none), and an alpha command "
            f"rate-limited to `inner.alpha_rate_limit_dps` = "
            f"{inner.get('alpha_rate_limit_dps')} deg/s (0: none); P, the RBFN and the "
            "paper's rule fly the design point's, on the pilot's command.")


def _integration_text(integration: dict) -> str:
    n, dt = integration["substeps"], integration["dt_s"]
    return (f"Plant integration: JSBSim integrates {n} step{'s' if n != 1 else ''} of "
            f"{dt / n:g} s per {dt:g} s frame of the controller (`substeps` = {n}; the "
            "linear model of p_linear is discretised exactly).")


def write_reproduction(rep: Reproduction, out_dir, *, plot_run: RunPlot | None = None,
                       plot_figures: Callable[..., dict[str, bytes]] | None = None) -> dict:
    """Write every run under ``out_dir/<run>/`` (with ``plot_run``'s plot),
    ``summary.json`` (the runs' summaries keyed by run), ``design.json`` (K_p, P,
    settings, ``dt_s``, ``substeps``, targets), ``report.md`` and the figures of ``plot_figures``
    (e.g. :func:`nfc.plots.plotting.render_paper_figures`: frames keyed by run
    and the position limits to PNG bytes keyed by file name); returns the
    summaries."""
    from pathlib import Path

    out = Path(out_dir)
    settings = rep.settings.to_dict()
    summaries = {key: write_run(result, out / key, plot=plot_run)
                 for key, result in rep.results.items()}
    figures = {}
    if plot_figures:
        limits = next(iter(rep.results.values())).position_limits()
        figures = plot_figures({k: r.to_frame() for k, r in rep.results.items()}, limits)
    for name, png in figures.items():
        write_bytes(out / name, png)
    write_json(out / SUMMARY_JSON, summaries)
    integration = {"dt_s": rep.dt_s, "substeps": rep.substeps}
    write_json(out / DESIGN_JSON, {"design": rep.design.to_dict(), "settings": settings,
                                     **integration,
                                     "targets": [{"target": t, "measured": m, "met": ok}
                                                 for t, m, ok in targets(summaries)]})
    write_text(out / REPORT_MD, report_markdown(summaries, rep.design.to_dict(), settings,
                                                  rep.scenario.name, sorted(figures),
                                                  integration))
    return summaries


def _json(obj) -> str:
    import json

    return json.dumps(obj, indent=2)
