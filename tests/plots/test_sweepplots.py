"""Tests of nfc.plots.sweepplots on a synthetic results table (no simulation needed)."""
import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from nfc.campaign.sweep import KEY_METRICS
from nfc.plots import sweepplots

#: The controllers of a sweep with long names side by side (issue 34: "grbfgrbf_paper").
CONTROLLERS = ("p", "p_sched", "p_inner", "rbf", "grbf", "grbf_paper")


def table_of(controllers=CONTROLLERS, cells=((140, 1000), (160, 1000), (140, 2000), (160, 2000))):
    rows = [{"controller": c, "initial.vt_mps": vt, "initial.alt_m": alt,
             "success": (k + i) % 2 == 0,
             **{m: 0.5 + 0.1 * (k + i + j) for j, m in enumerate(KEY_METRICS)}}
            for k, c in enumerate(controllers) for i, (vt, alt) in enumerate(cells)]
    return pd.DataFrame(rows)


def drawn(fig):
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def labels_overlap(ticks, renderer) -> bool:
    """Whether neighbouring tick labels overlap: side by side when level; when
    rotated, parallel strips of the text's height, apart by the tick spacing times
    the sine of the angle."""
    angle = np.radians(ticks[0].get_rotation())
    if angle == 0.0:
        boxes = [t.get_window_extent(renderer) for t in ticks]
        return any(a.overlaps(b) for a, b in zip(boxes, boxes[1:]))
    x = [t.get_window_extent(renderer).x1 for t in ticks]  # the anchor, right-aligned
    ticks[0].set_rotation(0)
    height = ticks[0].get_window_extent(renderer).height
    ticks[0].set_rotation(np.degrees(angle))
    return min(np.diff(x)) * np.sin(angle) < height


def test_issue34_metrics_axes_have_y_labels_with_units_and_apart_tick_labels():
    fig = sweepplots.metrics_figure(table_of(), KEY_METRICS)
    renderer = drawn(fig)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == list(KEY_METRICS)
    labels = [ax.get_ylabel() for ax in axes]
    assert labels == [r"max $|\beta|$ [deg]", r"RMS $\alpha$ error [deg]",
                      r"RMS $\dot\mu$ error [deg/s]"]
    for ax in axes:
        ticks = [t for t in ax.get_xticklabels() if t.get_text()]
        assert [t.get_text() for t in ticks] == list(CONTROLLERS)
        assert not labels_overlap(ticks, renderer)


@pytest.mark.parametrize("metric, label", [("roll_lag_max_deg", "roll_lag_max_deg [deg]"),
                                           ("alpha_settle_time_s", "alpha_settle_time_s [s]"),
                                           ("aileron_limit_frac", "aileron_limit_frac [fraction]"),
                                           ("settled", "settled")])
def test_metric_label_takes_the_unit_of_the_key(metric, label):
    assert sweepplots.metric_label(metric) == label


@pytest.mark.parametrize("controllers", [CONTROLLERS[:1], CONTROLLERS[:5], CONTROLLERS])
def test_issue34_success_map_has_a_readable_size_and_font(controllers):
    # six controllers in a row made a 21 x 3.4 in (3150 x 510 px) strip of 7-point text
    fig = sweepplots.success_map_figure(table_of(controllers), "initial.vt_mps",
                                        "initial.alt_m", {"beta_max_abs_deg": 1.0})
    width, height = fig.get_size_inches()
    assert width <= 12.0 and height <= 8.0 and width / height <= 1.8
    assert fig.dpi * width <= 1800
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.get_title() in controllers]
    assert [ax.get_title() for ax in panels] == list(controllers)
    for ax in panels:
        assert min(t.get_fontsize() for t in ax.texts) >= 9  # the cells' rates
        assert min(t.get_fontsize() for t in ax.get_xticklabels() + ax.get_yticklabels()) >= 8
        assert ax.xaxis.label.get_fontsize() >= 9 and ax.get_ylabel() == "initial.alt_m"
