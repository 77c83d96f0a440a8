"""Whole-or-nothing output files of nfc.

Every writer serialises its content completely in memory, writes it to a
temporary file in the target's directory and renames that over the target
(:func:`os.replace`), so a file is either complete or absent -- never half
written -- and an existing file is replaced whole.  The temporary file is
removed if anything fails, including an interrupt.

Implemented here:

* :func:`write_bytes`, :func:`write_text`, :func:`write_json` (indent 2, keys in
  insertion order, NaN and infinities written as ``null``) and
  :func:`write_csv` (a DataFrame without its index; floats as the shortest
  text that reads back to the same double, so identical runs give
  byte-identical files);
* :func:`json_text`, the JSON text :func:`write_json` writes (also used for
  JSON on stdout);
* :func:`write_run`, the files of one run (:func:`run_files`): ``timeseries.csv``,
  ``summary.json`` and, on request, the plot ``timeseries.png``.
"""
from __future__ import annotations

import json
import math
import os
import uuid
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

#: Renders a run's plot: (time histories frame, summary, position limits) -> PNG bytes.
RunPlot = Callable[..., bytes]

TIMESERIES_CSV = "timeseries.csv"
SUMMARY_JSON = "summary.json"
PLOT_PNG = "timeseries.png"


def write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file, then rename)."""
    path = Path(path)
    temp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:12]}.tmp")
    # os.open with mode 0o666 lets the umask decide the permissions, as for a
    # file opened normally (tempfile would create it 0o600).
    fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())  # the rename must not overtake the data
        os.replace(temp, path)
    except BaseException:
        temp.unlink(missing_ok=True)
        raise


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    write_bytes(path, text.encode("utf-8"))


def jsonable(obj):
    """``obj`` with NaN and infinities as None, tuples and arrays as lists,
    NumPy scalars as Python numbers; mapping keys become strings."""
    if isinstance(obj, Mapping):
        return {str(key): jsonable(value) for key, value in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [jsonable(value) for value in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def json_text(obj) -> str:
    """The JSON text of ``obj`` (indent 2, insertion order, non-finite numbers as null)."""
    return json.dumps(jsonable(obj), indent=2, allow_nan=False) + "\n"


def write_json(path: str | os.PathLike[str], obj) -> None:
    """Write ``obj`` as JSON (:func:`json_text`) to ``path`` atomically."""
    write_text(path, json_text(obj))


def write_csv(path: str | os.PathLike[str], frame) -> None:
    """Write the :class:`pandas.DataFrame` ``frame`` as CSV, without its index, atomically.

    pandas writes floats with :func:`repr`, the shortest text that reads back
    to the same double: full precision, and the same bytes for the same data.
    NaN is written as an empty field.
    """
    write_text(path, frame.to_csv(index=False, lineterminator="\n"))


def run_files(out_dir: str | os.PathLike[str], *, plots: bool = False) -> list[Path]:
    """The files :func:`write_run` writes into ``out_dir``, in the order written."""
    names = [TIMESERIES_CSV, SUMMARY_JSON] + ([PLOT_PNG] if plots else [])
    return [Path(out_dir) / name for name in names]


def write_run(result, out_dir: str | os.PathLike[str], *, plot: RunPlot | None = None,
              settings: Mapping | None = None) -> dict:
    """Write the files of a :class:`~nfc.campaign.runner.RunResult` into ``out_dir`` (created
    with its parents) and return the summary written.

    ``summary.json`` is :meth:`RunResult.summary` plus ``settings`` under the key
    ``"settings"`` when given.  An incomplete run is written all the same (its
    summary says ``"complete": false`` and the ``"stop_reason"``).  With
    ``plot`` (e.g. :func:`nfc.plots.plotting.render_run`: the frame, the summary
    and the position limits to PNG bytes) the plot is rendered before any file
    is written, so a failing plot leaves no file of this run behind.
    """
    frame = result.to_frame()
    summary = result.summary()
    if settings is not None:
        summary["settings"] = dict(settings)
    png = plot(frame, summary, result.position_limits()) if plot else None
    paths = run_files(out_dir, plots=plot is not None)
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    write_csv(paths[0], frame)
    write_json(paths[1], summary)
    if png is not None:
        write_bytes(paths[2], png)
    return summary
