"""Plots of a run's time histories, from its written results.

Nothing in the library imports this module (only :func:`nfc.output.write_run`
on request), so matplotlib is needed only to plot.  Figures are built with
:class:`matplotlib.figure.Figure` and rendered by the Agg backend directly:
no display, no pyplot state, nothing left open.

Implemented here: :func:`render_run` (PNG bytes) and :func:`plot_run` (a PNG
file) of a multi-panel figure, two columns sharing the time axis:

* alpha, beta, mu_dot, each with its command dashed when the run has one;
* the body rates p, q, r;
* one panel per surface: position, network part ``*_nn_deg`` dashed when
  present, and the position limits;
* V_t, altitude, then the leading-edge flap, throttle and the number of
  neurons when those columns are present.

The title names the scenario and the controller and, in red, says
``incomplete`` with the stop reason if the run stopped early.
"""
from __future__ import annotations

import io
import os
from collections.abc import Mapping
from dataclasses import dataclass, field

from matplotlib.figure import Figure

from .output import write_bytes

DPI = 150
PANEL_SIZE_IN = (5.6, 2.0)
COLORS = ("#1f5fa8", "#c0392b", "#2e8b57")
DASHED_COLOR = "#222222"
LIMIT_COLOR = "#7f7f7f"
INCOMPLETE_COLOR = "#a93226"


@dataclass(frozen=True)
class Panel:
    """One axes: its title, y-axis label (with unit), solid and dashed columns
    (with their legend labels) and, for a surface panel, the surface."""

    title: str
    ylabel: str
    columns: Mapping[str, str | None]
    dashed: Mapping[str, str] = field(default_factory=dict)
    surface: str | None = None


def _surface_panel(surface: str) -> Panel:
    return Panel(surface, f"{surface} [deg]", {f"{surface}_deg": "position"},
                 {f"{surface}_nn_deg": "network part"}, surface)


PANELS = (
    Panel("angle of attack", r"$\alpha$ [deg]", {"alpha_deg": r"$\alpha$"},
          {"alpha_cmd_deg": "command"}),
    Panel("sideslip", r"$\beta$ [deg]", {"beta_deg": r"$\beta$"}, {"beta_cmd_deg": "command"}),
    Panel("stability-axis roll rate", r"$\dot\mu$ [deg/s]", {"mu_dot_dps": r"$\dot\mu$"},
          {"mu_dot_cmd_dps": "command"}),
    Panel("body rates", "[deg/s]", {"p_dps": "p", "q_dps": "q", "r_dps": "r"}),
    *(_surface_panel(s) for s in ("elevator", "aileron", "rudder")),
    Panel("true airspeed", r"$V_t$ [m/s]", {"vt_mps": None}),
    Panel("altitude", "h [m]", {"alt_m": None}),
    Panel("leading-edge flap", "LEF [deg]", {"lef_deg": None}),
    Panel("throttle", "throttle [0..1]", {"throttle": None}),
    Panel("hidden neurons", "neurons [count]", {"neurons": None}),
)


def render_run(frame, summary: Mapping, limits: Mapping | None = None) -> bytes:
    """The PNG of a run's time histories.

    ``frame`` has the columns of :meth:`nfc.runner.RunResult.to_frame`;
    ``summary`` the keys of :func:`nfc.metrics.summarize` (``scenario``,
    ``controller``, ``complete``, ``stop_reason`` are used); ``limits`` maps a
    surface (``elevator``, ...) to its position limits ``(lo_deg, hi_deg)``.
    """
    panels = [p for p in PANELS if next(iter(p.columns)) in frame.columns]
    rows = (len(panels) + 1) // 2
    fig = Figure(figsize=(2 * PANEL_SIZE_IN[0], rows * PANEL_SIZE_IN[1] + 0.8), dpi=DPI,
                 layout="constrained")
    axes = fig.subplots(rows, 2, sharex=True, squeeze=False).ravel()
    time_s = frame["time_s"].to_numpy()
    for ax, panel in zip(axes, panels):
        _draw_panel(ax, panel, frame, time_s, (limits or {}).get(panel.surface))
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    for ax in axes[len(panels) - 2:len(panels)]:
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel("time [s]")
    fig.suptitle(_title(summary), fontsize=11,
                 color="black" if summary["complete"] else INCOMPLETE_COLOR)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return buffer.getvalue()


def plot_run(frame, summary: Mapping, path: str | os.PathLike[str],
             limits: Mapping | None = None) -> None:
    """Write the PNG of :func:`render_run` to ``path`` (whole or not at all)."""
    write_bytes(path, render_run(frame, summary, limits))


def _title(summary: Mapping) -> str:
    title = f"{summary['scenario']}  |  controller: {summary['controller']}"
    if not summary["complete"]:
        title += f"\nincomplete: {summary['stop_reason']}"
    return title


def _draw_panel(ax, panel: Panel, frame, time_s, limits) -> None:
    for color, (name, label) in zip(COLORS, panel.columns.items()):
        ax.plot(time_s, frame[name].to_numpy(), color=color, lw=1.3, label=label)
    for name, label in panel.dashed.items():
        if name in frame.columns:
            ax.plot(time_s, frame[name].to_numpy(), color=DASHED_COLOR, lw=1.0, ls="--",
                    label=label)
    if limits is not None:
        _draw_limits(ax, limits)
    ax.set_title(panel.title, fontsize=9, loc="left")
    ax.set_ylabel(panel.ylabel, fontsize=8)
    ax.tick_params(labelsize=8)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.margins(x=0)
    if len(ax.get_lines()) > 1:
        ax.legend(fontsize=7, loc="best", frameon=False)


def _draw_limits(ax, limits) -> None:
    """Draw the position limits; a limit far outside the data stays out of view
    (it would flatten the trace) but is named in the legend."""
    lo, hi = limits
    data_lo, data_hi = ax.dataLim.y0, ax.dataLim.y1
    span = max(data_hi - data_lo, 1.0)
    view_lo, view_hi = data_lo - 0.1 * span, data_hi + 0.1 * span
    # A limit within two data spans of the trace is worth showing.
    view_lo = min(view_lo, lo - 0.05 * span) if lo > data_lo - 2 * span else view_lo
    view_hi = max(view_hi, hi + 0.05 * span) if hi < data_hi + 2 * span else view_hi
    for value in (lo, hi):
        ax.axhline(value, color=LIMIT_COLOR, lw=0.9, ls="-.")
    ax.lines[-1].set_label(f"limits [{lo:g}, {hi:g}] deg")
    ax.set_ylim(view_lo, view_hi)
