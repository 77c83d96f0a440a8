"""What the package ships: aircraft profiles and models, scenarios, sweep and suite files.

The files live in the repository's top-level ``aircraft/`` and ``scenarios/``;
``nfc/data/`` links to them, and the wheel carries them as package data, so an
installed ``nfc`` finds them through :mod:`importlib.resources` from any
directory.  A shipped scenario can be named without its directory or suffix
(``stability_axis_roll``, ``sweeps/delta_b``).
"""
from __future__ import annotations

import importlib.resources
from pathlib import Path

from .errors import ConfigError

YAML_SUFFIXES = (".yaml", ".yml")
#: The file name of a ledger of drawn samples (:mod:`nfc.config.ledger`): YAML beside
#: the suites, but not a scenario.
LEDGER_NAME = "draws.yaml"


def _data(name: str) -> Path:
    return Path(str(importlib.resources.files("nfc") / "data" / name))


#: Aircraft profiles (``<name>.yaml``) and the models they name.
AIRCRAFT_ROOT = _data("aircraft")
#: Shipped scenarios; ``sweeps/`` and ``suites/`` hold sweep files.
SCENARIO_ROOT = _data("scenarios")


def shipped_aircraft() -> list[str]:
    """Names of the shipped aircraft profiles."""
    return sorted(p.stem for p in AIRCRAFT_ROOT.glob("*.yaml"))


def shipped_scenarios() -> list[str]:
    """Names of the shipped scenario, sweep and suite files, relative to the
    scenario root and without suffix (``doublet``, ``sweeps/delta_b``); ledgers of
    draws (:data:`LEDGER_NAME`) are none of them."""
    return sorted(str(p.relative_to(SCENARIO_ROOT).with_suffix(""))
                  for p in SCENARIO_ROOT.rglob("*.yaml") if p.name != LEDGER_NAME)


def shipped_files() -> dict[str, list[tuple[str, Path]]]:
    """Every shipped aircraft profile and scenario, sweep and suite file by folder
    (``aircraft``, ``scenarios``, ``scenarios/sweeps``, ...): (name, path) pairs, the
    names as :func:`shipped_aircraft` and :func:`shipped_scenarios` give them."""
    folders: dict[str, list[tuple[str, Path]]] = {
        "aircraft": [(name, AIRCRAFT_ROOT / f"{name}.yaml") for name in shipped_aircraft()]}
    for name in shipped_scenarios():
        parent = Path(name).parent
        folder = "scenarios" if parent == Path(".") else f"scenarios/{parent.as_posix()}"
        folders.setdefault(folder, []).append((name, SCENARIO_ROOT / f"{name}.yaml"))
    return folders


def scenario_path(name_or_path: str) -> Path:
    """A file given by path, or else a shipped scenario given by name.

    A path that exists wins; otherwise ``name_or_path`` (with or without its
    suffix) is looked up among :func:`shipped_scenarios`.
    """
    path = Path(name_or_path)
    if path.exists() or path.suffix in YAML_SUFFIXES and path.is_absolute():
        return path
    stem = str(path.with_suffix("")) if path.suffix in YAML_SUFFIXES else str(path)
    stem = stem.removeprefix("scenarios/")
    if stem in shipped_scenarios():
        return SCENARIO_ROOT / f"{stem}.yaml"
    if path.suffix in YAML_SUFFIXES:  # a path the user meant: let the reader say it is missing
        return path
    raise ConfigError(f"no file and no shipped scenario named '{name_or_path}' (shipped: "
                      f"{', '.join(shipped_scenarios())}; see 'nfc list')")
