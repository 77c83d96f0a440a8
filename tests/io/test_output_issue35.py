"""Issue 35: nothing outside ``--out`` is touched, files saved into it during a run
survive, and only nfc's own staging directories are removed (nfc.io.output)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from nfc.io import output
from nfc.io.output import LOCK_FILE, RUN_LAYOUT, OutputDirectory, OutputError, write_text

VICTIM = "precious data\n"


def victim(tmp_path: Path) -> Path:
    path = tmp_path / "victim.txt"
    path.write_text(VICTIM)
    return path


def tree(root: Path) -> dict[str, str]:
    """Every entry under ``root``: files by content, links by target, directories."""
    out = {}
    for path in sorted(root.rglob("*")):
        rel = str(path.relative_to(root))
        if path.is_symlink():
            out[rel] = f"-> {os.readlink(path)}"
        elif path.is_dir():
            out[rel] = "dir"
        else:
            out[rel] = path.read_text(errors="replace")
    return out


# ----------------------------------------------------------- 1. the lock file
@pytest.mark.parametrize("target", ["../victim.txt", "../missing.txt"])
def test_issue35_a_symlinked_lock_file_is_refused_and_nothing_is_written_through_it(
        tmp_path, target):
    victim(tmp_path)
    out = tmp_path / "o"
    out.mkdir()
    (out / LOCK_FILE).symlink_to(target)
    before = tree(tmp_path)
    with pytest.raises(OutputError, match=rf"^{out}: \.nfc\.lock is a symbolic link, not "
                                          "nfc's lock file"):
        OutputDirectory(out, RUN_LAYOUT).__enter__()
    assert tree(tmp_path) == before  # the victim holds its text; no missing.txt was created


def test_issue35_a_hard_linked_lock_file_is_refused_and_not_truncated(tmp_path):
    (tmp_path / "o").mkdir()
    os.link(victim(tmp_path), tmp_path / "o" / LOCK_FILE)
    with pytest.raises(OutputError, match="is a file with 2 hard links, not nfc's lock file"):
        OutputDirectory(tmp_path / "o", RUN_LAYOUT).__enter__()
    assert (tmp_path / "victim.txt").read_text() == VICTIM


@pytest.mark.parametrize("kind, make", [("a FIFO", os.mkfifo), ("a directory", os.mkdir)])
def test_issue35_a_lock_that_is_no_regular_file_is_refused_without_blocking(tmp_path, kind,
                                                                            make):
    (tmp_path / "o").mkdir()
    make(tmp_path / "o" / LOCK_FILE)
    with pytest.raises(OutputError, match=f"is {kind}, not nfc's lock file"):
        OutputDirectory(tmp_path / "o", RUN_LAYOUT).__enter__()
    assert sorted(os.listdir(tmp_path / "o")) == [LOCK_FILE]


def test_issue35_symlinks_among_nfcs_files_are_refused_not_followed(tmp_path):
    victim(tmp_path)
    out = tmp_path / "o"
    out.mkdir()
    (out / "summary.json").symlink_to(tmp_path / "victim.txt")
    with pytest.raises(OutputError, match=r"holds files nfc does not write there "
                                          r"\(summary\.json \(a symbolic link\)\)"):
        with OutputDirectory(out, RUN_LAYOUT) as held, held.replace() as stage:
            write_text(stage / "summary.json", "{}\n")
    assert (tmp_path / "victim.txt").read_text() == VICTIM
    assert (out / "summary.json").is_symlink()
