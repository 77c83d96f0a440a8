"""Evaluation files: which data a set of controllers is flown on to report (issue 32).

An evaluation names its data once, so that every table of the docs comes from one
command (``nfc evaluate FILE --out DIR``) and no number is copied by hand.  Format
(YAML 1.2, read strictly: unknown keys are errors, each with its file and line)::

    name: validation                  # required: names the output's tables
    description: >-                   # optional
      The spent halves and the recorded validation draws.
    controllers: [p, p_inner, p_sched, grbf, grbf_frozen, grbf_paper, rbf]
    sets:                             # required, at least one
      - {suite: suites/envelope, half: validation}    # a half of a split suite
      - {suite: suites/envelope, draw: 44683}         # a draw recorded in the ledger
      - {suite: suites/faults}                        # an unsplit suite, whole

Each set is a sweep file (a path relative to the evaluation file, or a shipped name as
``nfc sweep`` takes it) with at
most one of ``half`` (of a split file, :data:`~nfc.config.sweepfile.HALVES`) and
``draw`` (a seed recorded for that suite in its ledger of draws,
:func:`~nfc.config.ledger.load_drawn`; ``samples`` takes fewer than recorded).  The
controllers replace each sweep file's own (``p_inner`` must be among them: it is the
baseline every failure is judged against, :mod:`nfc.campaign.compare`).  Two sets may not
resolve to the same sweep name.
"""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated

from pydantic import AfterValidator, Field, model_validator

from ..errors import ConfigError
from ..io.schema import Model, integer, invalid, validate
from ..io.yamlio import load_yaml, located
from .sweepfile import HALVES, Sweep, closed_loop_controller, load_sweep

#: The baseline of every comparison in an evaluation's tables.
BASELINE = "p_inner"


class _Set(Model):
    suite: Annotated[str, Field(min_length=1)]
    half: str | None = None
    draw: integer(ge=0) | None = None
    samples: integer(ge=1) | None = None

    @model_validator(mode="after")
    def _one_choice(self) -> _Set:
        if self.half is not None and self.draw is not None:
            raise invalid("takes half or draw, not both", "draw")
        if self.half is not None and self.half not in HALVES:
            raise invalid(f"must be one of: {', '.join(HALVES)}, got {self.half!r}", "half")
        if self.samples is not None and self.draw is None:
            raise invalid("is an option of a draw: give draw", "samples")
        return self


class _EvaluationFile(Model):
    name: Annotated[str, Field(min_length=1)]
    description: str = ""
    controllers: Annotated[tuple[Annotated[str, AfterValidator(closed_loop_controller)], ...],
                           Field(min_length=1)]
    sets: Annotated[tuple[_Set, ...], Field(min_length=1)]

    @model_validator(mode="after")
    def _baseline(self) -> _EvaluationFile:
        if BASELINE not in self.controllers:
            raise invalid(f"must include {BASELINE}, the baseline of every comparison",
                          "controllers")
        if len(set(self.controllers)) != len(self.controllers):
            raise invalid("must not repeat a controller", "controllers")
        return self


@dataclass(frozen=True)
class Evaluation:
    """An evaluation file's name, description, controllers and sweeps (each with the
    evaluation's controllers), in file order."""

    name: str
    description: str
    controllers: tuple[str, ...]
    sweeps: tuple[Sweep, ...]
    source: str


def load_evaluation(path: str | os.PathLike[str]) -> Evaluation:
    """Load and check the evaluation file ``path`` (module docstring); every set's sweep
    file, half and draw is loaded (and refused) before anything is flown."""
    from ..resources import scenario_path
    from .ledger import load_drawn

    source = str(path)
    doc = load_yaml(path, error=ConfigError)
    spec = validate(_EvaluationFile, doc, ConfigError, "evaluation")
    sweeps, seen = [], {}
    for i, item in enumerate(spec.sets):
        beside = Path(source).parent / item.suite
        suite = beside if beside.is_file() else scenario_path(item.suite)
        sweep = (load_drawn(suite, item.draw, item.samples) if item.draw is not None
                 else load_sweep(suite, half=item.half))
        line = doc["sets"][i].line
        if sweep.name in seen:
            raise located(ConfigError, source, line, f"sets[{i}] is {sweep.name!r} again "
                          f"(as sets[{seen[sweep.name]}]): fly each set once", f"sets[{i}]")
        seen[sweep.name] = i
        sweeps.append(dataclasses.replace(sweep, controllers=spec.controllers))
    return Evaluation(spec.name, spec.description, spec.controllers, tuple(sweeps), source)
