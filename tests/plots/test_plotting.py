"""Tests of nfc.plots.plotting on synthetic time histories (no simulation needed)."""
import io
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure
from PIL import Image

from nfc.plots import plotting
from nfc.plots.plotting import DPI, PANEL_SIZE_IN, plot_run, render_run

ROOT = Path(__file__).resolve().parents[2]
OPEN_LOOP = ("time_s", "vt_mps", "alt_m", "north_m", "east_m", "alpha_deg", "beta_deg",
             "mu_dot_dps", "phi_deg", "theta_deg", "psi_deg", "p_dps", "q_dps", "r_dps",
             "elevator_deg", "aileron_deg", "rudder_deg", "throttle", "lef_deg")
CLOSED_LOOP = OPEN_LOOP + ("alpha_cmd_deg", "beta_cmd_deg", "mu_dot_cmd_dps",
                           "elevator_cmd_deg", "aileron_cmd_deg", "rudder_cmd_deg",
                           "elevator_nn_deg", "aileron_nn_deg", "rudder_nn_deg", "neurons")
LIMITS = {"elevator": (-25.0, 25.0), "aileron": (-20.0, 20.0), "rudder": (-30.0, 30.0)}


def frame_of(columns, n=201):
    time_s = np.linspace(0.0, 2.0, n)
    data = {name: np.sin(time_s * (k + 1)) for k, name in enumerate(columns)}
    data["time_s"] = time_s
    if "neurons" in data:
        data["neurons"] = np.floor(time_s * 3)
    return pd.DataFrame(data)


def summary_of(complete=True):
    return {"scenario": "test-maneuver", "controller": "grbf", "complete": complete,
            "stop_reason": None if complete else "t = 2.00 s: angle of attack 90.1 deg left "
                                                 "the range"}


def png_size(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return Image.open(io.BytesIO(data)).size


def test_closed_loop_plot_has_every_panel():
    # 13 panels in two columns: 7 rows; an incomplete run's last row lacks the controller's
    frame = frame_of(CLOSED_LOOP)
    frame.loc[frame.index[-1], ["elevator_cmd_deg", "elevator_nn_deg", "neurons"]] = np.nan
    width, height = png_size(render_run(frame, summary_of(complete=False), LIMITS))
    assert width == round(2 * PANEL_SIZE_IN[0] * DPI)
    assert height == round((7 * PANEL_SIZE_IN[1] + 0.8) * DPI)


def test_panels_of_absent_columns_are_left_out():
    # open loop without the flap: 11 panels, 6 rows; a run stopped after its first frame
    columns = tuple(c for c in OPEN_LOOP if c != "lef_deg")
    _, height = png_size(render_run(frame_of(columns, n=2), summary_of()))
    assert height == round((6 * PANEL_SIZE_IN[1] + 0.8) * DPI)


def test_issue8_roll_angle_is_the_integral_of_the_roll_rate():
    # 30 deg/s for 6 s after 1 s at rest: mu = 180 deg (the paper's roll), trapezoidal
    time_s = np.linspace(0.0, 8.0, 801)
    rate = np.where((time_s > 1.0) & (time_s <= 7.0), 30.0, 0.0)
    frame = pd.DataFrame({"time_s": time_s, "mu_dot_dps": rate, "mu_dot_cmd_dps": rate / 2,
                          "phi_deg": np.full_like(time_s, 170.0)})
    derived = plotting.with_roll_angles(frame)
    assert derived["mu_deg"].iloc[0] == 0.0
    assert derived["mu_deg"].iloc[-1] == pytest.approx(180.0, abs=0.2)
    assert derived["mu_cmd_deg"].iloc[-1] == pytest.approx(90.0, abs=0.1)
    assert "mu_deg" not in frame  # the caller's frame is left alone


def test_issue34_run_plot_has_the_roll_angle_mu_and_no_bank_angle():
    # phi jumps by ~180 deg where theta passes 90 deg: the run plot shows mu beside
    # its command instead, mu computed as the summary's roll_deg is
    from nfc.campaign.completion import roll_completion
    titles = [p.title for p in plotting.PANELS]
    assert "roll angle about the velocity vector" in titles
    assert not any("bank" in t or "phi_deg" in p.columns for t, p in zip(titles, plotting.PANELS))
    mu_panel = next(p for p in plotting.PANELS if "mu_deg" in p.columns)
    assert set(mu_panel.dashed) == {"mu_cmd_deg"}
    frame = frame_of(CLOSED_LOOP)
    derived = plotting.with_roll_angles(frame)
    completion = roll_completion(*(frame[c].to_numpy()
                                   for c in ("time_s", "mu_dot_dps", "mu_dot_cmd_dps")))
    assert derived["mu_deg"].iloc[-1] == completion["roll_deg"]
    assert derived["mu_cmd_deg"].iloc[-1] == completion["roll_cmd_deg"]
    assert list(derived["phi_deg"]) == list(frame["phi_deg"])  # phi left as flown


def test_issue8_sideslip_panel_shades_the_one_degree_target():
    ax = Figure().add_subplot()
    frame = frame_of(CLOSED_LOOP)
    sideslip = next(p for p in plotting.PANELS if "beta_deg" in p.columns)
    plotting._draw_panel(ax, sideslip, frame, frame["time_s"].to_numpy(), None)
    (band,) = ax.patches  # a Polygon or a Rectangle, by matplotlib's version
    y = band.get_patch_transform().transform(band.get_path().vertices)[:, 1]
    assert (y.min(), y.max()) == (-1.0, 1.0)
    assert "<= 1 deg" in band.get_label()


def test_title_marks_an_incomplete_run():
    assert "incomplete" not in plotting._title(summary_of())
    title = plotting._title(summary_of(complete=False))
    assert "test-maneuver" in title and "grbf" in title
    assert "incomplete: t = 2.00 s" in title


@pytest.mark.parametrize("peak_deg, shown", [(22.0, True), (2.0, False)])
def test_limits_in_view_only_near_the_data(peak_deg, shown):
    ax = Figure().add_subplot()
    ax.plot([0.0, 1.0, 2.0], [0.0, peak_deg, -1.0])
    plotting._draw_limits(ax, (-25.0, 25.0))
    lo, hi = ax.get_ylim()
    assert bool(lo <= -25.0 and hi >= 25.0) == shown
    assert lo <= -1.0 and hi >= peak_deg
    labels = [line.get_label() for line in ax.get_lines()]
    assert ("limits [-25, 25] deg" if shown else "limits [-25, 25] deg, outside the axes") \
        in labels


@pytest.mark.parametrize("trace, outside", [((0.0, 22.0, -1.0), []), ((0.0, 2.0, -1.0), [-25, 25]),
                                            ((0.0, 10.0, 9.0), [-25])])
def test_issue34_legend_names_no_limit_line_off_the_axes(trace, outside):
    # the doublet's aileron (+-2 deg against +-20): the legend listed limit lines
    # that were off the axes; a line drawn is within the axes, one outside is said to be
    ax = Figure().add_subplot()
    ax.plot([0.0, 1.0, 2.0], trace)
    plotting._draw_limits(ax, (-25.0, 25.0))
    lo, hi = ax.get_ylim()
    limit_lines = [line for line in ax.get_lines()[1:]]
    drawn = [line.get_ydata()[0] for line in limit_lines if len(line.get_xdata())]
    assert all(lo <= value <= hi for value in drawn)
    (label,) = [line.get_label() for line in limit_lines if not line.get_label().startswith("_")]
    assert [value for value in (-25.0, 25.0) if value not in drawn] == outside
    assert ("outside the axes" in label) == bool(outside)
    assert label.startswith("limits [-25, 25] deg")


def test_an_unlimited_side_is_not_drawn():
    ax = Figure().add_subplot()
    ax.plot([0.0, 1.0], [0.0, 1.0])
    plotting._draw_limits(ax, (-math.inf, 2.0))
    assert [line.get_ydata()[0] for line in ax.get_lines()[1:]] == [2.0]
    assert ax.get_ylim()[0] > -1.0


def test_plot_run_writes_a_png_whole_or_not_at_all(tmp_path):
    plot_run(frame_of(OPEN_LOOP), summary_of(), tmp_path / "run.png", LIMITS)
    assert png_size((tmp_path / "run.png").read_bytes())[0] > 0
    with pytest.raises(KeyError):
        plot_run(frame_of(OPEN_LOOP), {"complete": True}, tmp_path / "broken.png")
    assert os.listdir(tmp_path) == ["run.png"]


def test_library_does_not_import_plotting_or_matplotlib():
    code = ("import sys, nfc.cli, nfc.io.output, nfc.campaign.runner, nfc.control.factory; "
            "bad = [m for m in ('nfc.plots.plotting', 'matplotlib') if m in sys.modules]; "
            "sys.exit(str(bad) if bad else 0)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, timeout=60)
    assert proc.returncode == 0, proc.stderr


def test_issue34_tracking_legend_is_below_the_axes_and_covers_no_trace():
    # the baselines figure's legend covered the beta traces: one figure legend now,
    # outside every axes, naming the command and every run
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    runs = list(plotting.BASELINE_RUNS)
    frames = {run: frame_of(CLOSED_LOOP) for run in runs}
    fig = plotting.tracking_figure(frames, runs, "baselines")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "command", *(plotting.RUN_STYLE[run][2] for run in runs)]
    assert all(ax.get_legend() is None for ax in fig.axes)
    box = legend.get_window_extent(renderer)
    assert not any(box.overlaps(ax.get_window_extent(renderer)) for ax in fig.axes)
    assert box.y1 <= min(ax.get_window_extent(renderer).y0 for ax in fig.axes)
