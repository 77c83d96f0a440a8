"""Controllers named by the user: a built-in name or the user's own class.

A controller spec is one of

* a built-in name, :data:`~nfc.control.settings.CONTROLLERS` (``none``, ``p``,
  ``rbf``, ``grbf``; built by :func:`nfc.control.factory.make_controller`);
* ``package.module:Class`` -- a class imported with :mod:`importlib`, the
  current directory first on the import path while it is imported (as
  ``python -m`` has it), so ``examples.pid_controller:PidController`` works
  from the repository's root (elsewhere, e.g. with an installed wheel, the
  error says so: ``examples/`` is not part of the package);
* ``path/to/file.py:Class`` -- a class of a Python file (relative to the
  current directory), loaded as a module of its own.

The class follows :mod:`nfc.control.protocol` and is constructed as
``Class(design, settings)``.  :func:`check_controller_spec` checks a spec's
syntax without importing anything (for reading files);
:func:`resolve_controller` imports the class and :func:`build_controller`
constructs and checks it.  Every problem is a :class:`~nfc.errors.ConfigError`
of one line naming the spec.  Importing this module imports neither JSBSim
nor numba.
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib
import importlib.util
import os
import re
import sys
from pathlib import Path

from ..errors import ConfigError
from .protocol import check_class, check_controller, described, raised
from .settings import CONTROLLERS

_IDENTIFIER = r"[A-Za-z_][A-Za-z0-9_]*"
_MODULE_SPEC = re.compile(rf"(?P<module>{_IDENTIFIER}(?:\.{_IDENTIFIER})*):(?P<cls>{_IDENTIFIER})")
_PATH_SPEC = re.compile(rf"(?P<path>.+\.py):(?P<cls>{_IDENTIFIER})")
#: The forms of a spec, for messages.
SPEC_FORMS = f"one of: {', '.join(CONTROLLERS)}, or package.module:Class, or path/to/file.py:Class"


def check_controller_spec(text) -> str:
    """``text`` if it is a built-in name or has the syntax of a ``module:Class`` or
    ``file.py:Class`` spec; else a :class:`~nfc.errors.ConfigError`.  Imports nothing."""
    if isinstance(text, str) and (text in CONTROLLERS or _MODULE_SPEC.fullmatch(text)
                                  or _PATH_SPEC.fullmatch(text)):
        return text
    raise ConfigError(f"unknown controller {text!r} (expected {SPEC_FORMS})")


def is_builtin(spec: str) -> bool:
    """Whether ``spec`` names a built-in controller."""
    return spec in CONTROLLERS


def resolve_controller(spec: str) -> type | None:
    """The class of the user spec ``spec`` (``module:Class`` or ``file.py:Class``),
    imported and checked to have the protocol's methods; None for a built-in name."""
    if is_builtin(check_controller_spec(spec)):
        return None
    module_text, cls_name = spec.rsplit(":", 1)
    module = _import(spec, module_text)
    try:
        cls = getattr(module, cls_name)
    except AttributeError:
        raise ConfigError(f"controller {spec!r}: {module_text} has no {cls_name!r}") from None
    check_class(cls, f"controller {spec!r}")
    return cls


def build_controller(spec: str, design, settings):
    """``Class(design, settings)`` of the user spec ``spec``, checked against the protocol."""
    cls = resolve_controller(spec)
    try:
        controller = cls(design, settings)
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # the user's constructor, sys.exit() too: a bad controller
        raise ConfigError(str(raised(f"controller {spec!r}",
                                     f"{cls.__name__}(design, settings)", exc))) from exc
    check_controller(controller, f"controller {spec!r}")
    return controller


def _import(spec: str, module_text: str):
    """The module of a spec: a file (``.py``) or a dotted module name."""
    try:
        if module_text.endswith(".py"):
            return _import_file(spec, Path(module_text))
        with _current_directory_importable():
            return importlib.import_module(module_text)
    except (ConfigError, KeyboardInterrupt):
        raise
    except ModuleNotFoundError as exc:
        if _is_missing_example(module_text, exc):
            raise ConfigError(_missing_example(spec, module_text)) from None
        raise ConfigError(f"controller {spec!r}: cannot import {module_text}: "
                          f"{described(exc)}") from exc
    except BaseException as exc:  # whatever the user's module raises, sys.exit() too
        raise ConfigError(f"controller {spec!r}: cannot import {module_text}: "
                          f"{described(exc)}") from exc


#: The package of the repository's example controllers (``examples/``, not shipped).
EXAMPLES_PACKAGE = "examples"


def _is_missing_example(module_text: str, exc: ModuleNotFoundError) -> bool:
    """Whether ``exc`` says that the example module ``module_text`` itself (or its
    package ``examples``) is not on the import path, rather than a module it imports."""
    parts = module_text.split(".")
    prefixes = {".".join(parts[:i]) for i in range(1, len(parts) + 1)}
    return parts[0] == EXAMPLES_PACKAGE and exc.name in prefixes


def _missing_example(spec: str, module_text: str) -> str:
    """The one line for an example controller asked for where ``examples/`` is not (an
    installed wheel run from another directory)."""
    cls = spec.rsplit(":", 1)[1]
    file = "/".join(module_text.split(".")[1:]) or "FILE"
    return (f"controller {spec!r}: the example controllers are in the nfc repository's "
            f"{EXAMPLES_PACKAGE}/ directory, not in the installed package: run nfc from the "
            f"repository's root, or give the file's path, --controller "
            f"path/to/{file}.py:{cls}")


def _import_file(spec: str, path: Path):
    """The module of the file ``path``, loaded once per process under a name of its
    own (its stem and a hash of its absolute path)."""
    if not path.is_file():
        raise ConfigError(f"controller {spec!r}: no such file: {path}")
    absolute = path.resolve()
    digest = hashlib.sha256(str(absolute).encode("utf-8")).hexdigest()[:12]
    stem = re.sub(r"\W", "_", absolute.stem)
    name = f"nfc_user_controller_{stem}_{digest}"
    if name in sys.modules:
        return sys.modules[name]
    module_spec = importlib.util.spec_from_file_location(name, absolute)
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[name] = module  # before running it, as import does (dataclasses need it)
    try:
        module_spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


@contextlib.contextmanager
def _current_directory_importable():
    """The current directory first on :data:`sys.path` while importing (``python -m``)."""
    cwd = os.getcwd()
    if "" in sys.path or cwd in sys.path:
        yield
        return
    sys.path.insert(0, cwd)
    try:
        yield
    finally:
        sys.path.remove(cwd)
