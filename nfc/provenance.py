"""What produced a result (issue 34): the versions of nfc and of what it flies on, and the
platform, recorded in every ``summary.json``, ``sweep.json`` and ``best.json``.

Two installations that give different numbers can then be told apart by their files.
Versions are read from the installed distributions' metadata (:mod:`importlib.metadata`),
so nothing is imported to learn them: ``None`` for a distribution that is not installed.
"""
from __future__ import annotations

import platform
from importlib import metadata

#: The distributions whose versions are recorded, by the key they are recorded under.
DISTRIBUTIONS = ("nfc", "jsbsim", "numpy", "scipy", "numba")


def _version(distribution: str) -> str | None:
    try:
        return metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return None


def provenance() -> dict:
    """``{"versions": {nfc, jsbsim, numpy, scipy, numba, python}, "platform": ...}``:
    the distributions' versions, Python's (:func:`platform.python_version`) and
    :func:`platform.platform` (system, release, machine, C library)."""
    versions = {name: _version(name) for name in DISTRIBUTIONS}
    versions["python"] = platform.python_version()
    return {"versions": versions, "platform": platform.platform()}
