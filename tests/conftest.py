"""Fixtures shared across the test suite."""
from __future__ import annotations

import pytest

from nfc.cli import main


@pytest.fixture
def nfc(capsys):
    """Run ``nfc ARGS`` in-process: (exit code, stdout, stderr)."""
    def run(*args):
        code = main([str(a) for a in args])
        out, err = capsys.readouterr()
        return code, out, err

    return run
