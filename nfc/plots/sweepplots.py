"""Plots of a sweep, from its results table (:mod:`nfc.campaign.sweep`).

Nothing in the library imports this module: the command line hands
:func:`render_sweep` to the sweep writer when plots are requested, so
matplotlib is needed only to plot.  Figures are
:class:`matplotlib.figure.Figure` rendered by the Agg backend directly (no
pyplot state).

Implemented here, each returning PNG bytes:

* :func:`render_metrics`: one panel per metric, per controller a box plot of
  the runs that have the metric with every run drawn over it as a point; the
  panel is titled by the metric's key and its y axis says what it measures,
  with the unit (:func:`metric_label`);
* :func:`render_success_map`: one panel per controller, the success rate in
  each cell of the first two swept parameters, at most :data:`MAP_COLUMNS`
  panels to a row.  A parameter with at most
  :data:`MAX_LEVELS` distinct values has one cell per value; one with more
  (random sampling) is cut into :data:`BINS` equal bins, labelled by their
  centres.
"""
from __future__ import annotations

import io
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from ..campaign.sweep import METRICS_PNG, SUCCESS_MAP_PNG

DPI = 150
MAX_LEVELS = 8
BINS = 6
COLORS = ("#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad")
#: The success map: panels to a row, and a panel's size (width, height) [in].
MAP_COLUMNS = 3
MAP_PANEL_IN = (3.4, 3.0)
_JITTER = 0.12  # half-width of the spread of the points over a box
#: Axis labels of the key metrics (:data:`nfc.campaign.sweep.KEY_METRICS`).
METRIC_LABELS = {"beta_max_abs_deg": r"max $|\beta|$ [deg]",
                 "alpha_rms_err_deg": r"RMS $\alpha$ error [deg]",
                 "mu_dot_rms_err_dps": r"RMS $\dot\mu$ error [deg/s]"}
#: Units of the other metrics, by the suffix of their key (:mod:`nfc.campaign.metrics`).
SUFFIX_UNITS = {"deg": "deg", "dps": "deg/s", "s": "s", "mps": "m/s", "frac": "fraction"}


def _png(fig: Figure) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return buffer.getvalue()


def metric_label(metric: str) -> str:
    """The y-axis label of ``metric``: what it measures and its unit, or the key with
    the unit of its suffix."""
    unit = SUFFIX_UNITS.get(metric.rsplit("_", 1)[-1])
    return METRIC_LABELS.get(metric, f"{metric} [{unit}]" if unit else metric)


def render_metrics(table: pd.DataFrame, metrics: Sequence[str]) -> bytes:
    """Distributions of ``metrics`` per controller (columns of ``table`` it lacks are skipped)."""
    return _png(metrics_figure(table, metrics))


def metrics_figure(table: pd.DataFrame, metrics: Sequence[str]) -> Figure:
    """The figure of :func:`render_metrics`."""
    metrics = [m for m in metrics if m in table]
    controllers = list(dict.fromkeys(table["controller"]))
    width = max(3.6, 0.2 + 0.55 * len(controllers))  # room for each controller's tick label
    fig = Figure(figsize=(width * max(len(metrics), 1), 4.0), dpi=DPI, layout="constrained")
    axes = fig.subplots(1, max(len(metrics), 1), squeeze=False)[0]
    for ax, metric in zip(axes, metrics):
        data = [table.loc[table["controller"] == c, metric].astype(float).dropna().to_numpy()
                for c in controllers]
        ax.boxplot(data, showfliers=False)
        ax.set_xticks(range(1, len(controllers) + 1), controllers, rotation=30, ha="right",
                      rotation_mode="anchor", fontsize=8)
        for k, values in enumerate(data):
            # Evenly spread, not random, so the same table gives the same picture.
            offsets = np.linspace(-_JITTER, _JITTER, len(values)) if len(values) > 1 else [0.0]
            ax.scatter(k + 1 + np.asarray(offsets), values, s=9, alpha=0.6,
                       color=COLORS[k % len(COLORS)], zorder=3)
        ax.set_title(metric, fontsize=9)
        ax.set_ylabel(metric_label(metric), fontsize=9)
        ax.tick_params(axis="y", labelsize=8)
        ax.grid(True, axis="y", lw=0.4, alpha=0.5)
    fig.suptitle(f"metrics of {len(table)} runs", fontsize=11)
    return fig


def _levels(values: pd.Series) -> tuple[np.ndarray, list[str]]:
    """Cell index of each value and the cells' labels."""
    numbers = values.to_numpy(dtype=float)
    distinct = np.unique(numbers)
    if len(distinct) <= MAX_LEVELS:
        return np.searchsorted(distinct, numbers), [f"{v:.4g}" for v in distinct]
    codes, edges = pd.cut(values, BINS, labels=False, retbins=True)
    return codes.to_numpy(), [f"{(lo + hi) / 2:.4g}" for lo, hi in zip(edges[:-1], edges[1:])]


def criterion_text(success: Mapping[str, float]) -> str:
    """The success criterion in words, for titles."""
    bounds = " and ".join(f"{metric} <= {bound:g}" for metric, bound in success.items())
    return f"complete{' and ' + bounds if bounds else ''}"


def render_success_map(table: pd.DataFrame, x: str, y: str,
                       success: Mapping[str, float] | None = None) -> bytes:
    """Success rate over the parameters ``x`` and ``y`` (columns of ``table``), per
    controller; ``success`` (the criterion) is stated in the title."""
    return _png(success_map_figure(table, x, y, success))


def success_map_figure(table: pd.DataFrame, x: str, y: str,
                       success: Mapping[str, float] | None = None) -> Figure:
    """The figure of :func:`render_success_map`: a panel per controller, at most
    :data:`MAP_COLUMNS` to a row."""
    x_codes, x_labels = _levels(table[x])
    y_codes, y_labels = _levels(table[y])
    controllers = list(dict.fromkeys(table["controller"]))
    columns = min(len(controllers), MAP_COLUMNS)
    rows = -(-len(controllers) // columns)
    fig = Figure(figsize=(1.0 + MAP_PANEL_IN[0] * columns, 1.0 + MAP_PANEL_IN[1] * rows),
                 dpi=DPI, layout="constrained")
    axes = fig.subplots(rows, columns, squeeze=False).ravel()
    image = None
    for ax, controller in zip(axes, controllers):
        mine = (table["controller"] == controller).to_numpy()
        cells = pd.DataFrame({"y": y_codes[mine], "x": x_codes[mine],
                              "success": table["success"].to_numpy(dtype=float)[mine]})
        rate = np.full((len(y_labels), len(x_labels)), np.nan)
        for (j, i), value in cells.groupby(["y", "x"])["success"].mean().items():
            rate[j, i] = value
        image = ax.imshow(rate, origin="lower", cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
        for (j, i), value in np.ndenumerate(rate):
            ax.text(i, j, "-" if np.isnan(value) else f"{value:.0%}", ha="center",
                    va="center", fontsize=9 if len(x_labels) <= 5 else 7)
        ax.set_xticks(range(len(x_labels)), x_labels, fontsize=8,
                      rotation=45 if len(x_labels) > 4 else 0)
        ax.set_yticks(range(len(y_labels)), y_labels, fontsize=8)
        ax.set_xlabel(x, fontsize=9)
        ax.set_ylabel(y, fontsize=9)
        ax.set_title(controller, fontsize=10)
    for ax in axes[len(controllers):]:
        ax.set_visible(False)
    fig.colorbar(image, ax=list(axes[:len(controllers)]), label="success rate", shrink=0.9)
    criterion = f"\nsuccess: {criterion_text(success)}" if success is not None else ""
    fig.suptitle(f"success over {x} and {y}{criterion}", fontsize=11)
    return fig


def render_sweep(table: pd.DataFrame, metrics: Sequence[str], parameters: Sequence[str],
                 success: Mapping[str, float]) -> dict[str, bytes]:
    """The sweep's plots keyed by file name (:data:`~nfc.campaign.sweep.SweepPlot`):
    the metric distributions, and the success map over the first two parameters
    when two or more are swept."""
    pngs = {METRICS_PNG: render_metrics(table, metrics)}
    if len(parameters) >= 2:
        pngs[SUCCESS_MAP_PNG] = render_success_map(table, parameters[0], parameters[1], success)
    return pngs
