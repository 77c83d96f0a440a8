"""Issue 35: nothing outside ``--out`` is touched, files saved into it during a run
survive, and only nfc's own staging directories are removed (nfc.io.output)."""
from __future__ import annotations

import json
import os
import time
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


# ------------------------------------------- 2. files saved during a run survive
SWEEPISH = output.Layout(frozenset({"results.csv", "sweep.json"}),
                         {"runs": output.Layout(patterns=("*.json",))})


def first_set(out: Path, layout=RUN_LAYOUT, files=None) -> None:
    with OutputDirectory(out, layout) as held, held.replace() as stage:
        for name, text in (files or {"summary.json": "old\n", "timeseries.png": "old"}).items():
            (stage / name).parent.mkdir(parents=True, exist_ok=True)
            write_text(stage / name, text)


def save_like_a_user(out: Path) -> None:
    """What a user saves into an output directory while nfc runs."""
    (out / "notes.md").write_text("my notes\n")
    (out / "analysis").mkdir()
    (out / "analysis" / "fit.py").write_text("print(1)\n")
    (out / "shortcut").symlink_to("/etc/hostname")


def test_issue35_2_files_saved_into_out_while_nfc_runs_are_moved_into_the_new_set(tmp_path):
    out = tmp_path / "o"
    first_set(out)
    with OutputDirectory(out, RUN_LAYOUT) as held:
        save_like_a_user(out)
        with held.replace() as stage:
            write_text(stage / "summary.json", "new\n")
    assert tree(out) == {"analysis": "dir", "analysis/fit.py": "print(1)\n",
                         "notes.md": "my notes\n", "shortcut": "-> /etc/hostname",
                         "summary.json": "new\n"}  # the old plot is gone, the user's kept
    assert sorted(os.listdir(tmp_path)) == ["o"]


def test_issue35_2_files_saved_into_a_kept_directory_survive(tmp_path):
    out = tmp_path / "o"
    with OutputDirectory(out, SWEEPISH) as held:
        (out / "runs").mkdir()
        write_text(out / "runs" / "0.json", "{}\n")  # written in place, as a sweep does
        write_text(out / "sweep.json", "{}\n")
        (out / "runs" / "notes.txt").write_text("mine\n")
        (out / "runs" / "mine.json").write_text("mine too\n")
        with held.replace(keep=("sweep.json", "runs")) as stage:
            write_text(stage / "results.csv", "table\n")
    assert tree(out) == {"results.csv": "table\n", "runs": "dir", "runs/0.json": "{}\n",
                         "runs/mine.json": "mine too\n", "runs/notes.txt": "mine\n",
                         "sweep.json": "{}\n"}


def test_issue35_2_a_saved_file_in_a_directory_the_new_set_drops_survives(tmp_path):
    layout = output.Layout(frozenset({"report.md"}), {"a": RUN_LAYOUT, "b": RUN_LAYOUT})
    out = tmp_path / "o"
    first_set(out, layout, {"report.md": "old\n", "a/summary.json": "a\n"})
    with OutputDirectory(out, layout) as held:
        (out / "a" / "notes.md").write_text("about a\n")
        with held.replace() as stage:
            (stage / "b").mkdir()
            write_text(stage / "b" / "summary.json", "b\n")
    assert tree(out) == {"a": "dir", "a/notes.md": "about a\n", "b": "dir",
                         "b/summary.json": "b\n"}


@pytest.mark.parametrize("change", ["new file", "edited output"])
def test_issue35_2_a_saved_file_named_like_a_new_output_stops_the_swap(tmp_path, change):
    out = tmp_path / "o"
    first_set(out, files={"timeseries.png": "old plot"})
    name = "summary.json" if change == "new file" else "timeseries.png"
    with pytest.raises(OutputError, match=rf"^{out}: {name} appeared or changed while nfc "
                                          "ran, and the new outputs have entries of that name"):
        with OutputDirectory(out, RUN_LAYOUT) as held:
            time.sleep(0.01)  # a later mtime, whatever the file system's resolution
            (out / name).write_text("the user's\n")
            with held.replace() as stage:
                write_text(stage / "summary.json", "new\n")
                write_text(stage / "timeseries.png", "new plot")
    assert (out / name).read_text() == "the user's\n"
    assert sorted(os.listdir(tmp_path)) == ["o"]


def test_issue35_2_a_file_saved_during_the_exchange_is_moved_or_kept(tmp_path, monkeypatch):
    out = tmp_path / "o"
    first_set(out)
    exchange = output._exchange

    def late(a, b):  # saved after the check, just before the exchange
        (out / "late.md").write_text("late\n")
        (out / "summary.json").unlink()
        (out / "summary.json").write_text("clashing\n")
        exchange(a, b)

    monkeypatch.setattr(output, "_exchange", late)
    with OutputDirectory(out, RUN_LAYOUT) as held, held.replace() as stage:
        write_text(stage / "summary.json", "new\n")
    kept = [p for p in tmp_path.iterdir() if p.name.startswith("o.nfc-kept-")]
    assert tree(out) == {"late.md": "late\n", "summary.json": "new\n"}
    assert len(kept) == 1 and tree(kept[0]) == {"summary.json": "clashing\n"}


def test_issue35_2_an_out_moved_away_and_replaced_while_nfc_runs_is_not_swapped(tmp_path):
    out = tmp_path / "o"
    first_set(out)
    (tmp_path / "elsewhere").mkdir()
    with pytest.raises(OutputError, match="was moved or replaced while nfc ran"):
        with OutputDirectory(out, RUN_LAYOUT) as held:
            out.rename(tmp_path / "moved")
            out.symlink_to(tmp_path / "elsewhere")
            with held.replace() as stage:
                write_text(stage / "summary.json", "new\n")
    assert tree(tmp_path / "elsewhere") == {}
    moved = tree(tmp_path / "moved")
    moved.pop(LOCK_FILE)  # this process's: it locks nothing once it has ended
    assert moved == {"summary.json": "old\n", "timeseries.png": "old"}


# ----------------------------- 3. only staging directories with nfc's marker are touched
def mark(directory: Path, of: Path, **more) -> None:
    write_text(directory / output.STAGE_MARKER,
               json.dumps({"nfc": "staging directory", "of": str(of), **more}))


def test_issue35_3_a_directory_of_the_staging_pattern_without_the_marker_is_kept(tmp_path):
    mine = tmp_path / ".o.nfc-new-backup"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine\n")
    other = tmp_path / ".o.nfc-new-other"  # marked, but for another directory
    other.mkdir()
    mark(other, tmp_path / "elsewhere")
    first_set(tmp_path / "o")
    first_set(tmp_path / "o")
    assert tree(mine) == {"notes.txt": "mine\n"}
    assert sorted(os.listdir(other)) == [output.STAGE_MARKER]


def test_issue35_3_a_symlink_of_the_staging_pattern_is_not_followed(tmp_path):
    target = tmp_path / "victim_dir"
    target.mkdir()
    mark(target, tmp_path / "o")  # even a marked directory behind the link
    (target / "summary.json").write_text("the user's\n")
    (tmp_path / ".o.nfc-new-linked").symlink_to(target)
    first_set(tmp_path / "o")
    assert (target / "summary.json").read_text() == "the user's\n"
    assert (tmp_path / ".o.nfc-new-linked").is_symlink()


def test_issue35_3_a_marked_leftover_loses_nfcs_files_only(tmp_path):
    out = tmp_path / "o"
    first_set(out)
    leftover = tmp_path / ".o.nfc-new-0123abcd"
    (leftover / "deep").mkdir(parents=True)
    mark(leftover, out, written=["deep/listed.bin"])
    for name in ("summary.json", "timeseries.csv", "deep/listed.bin", "notes.txt"):
        (leftover / name).write_text("x")
    (leftover / "link.png").symlink_to(tmp_path / "o" / "summary.json")
    first_set(out)
    assert tree(leftover) == {"link.png": f"-> {tmp_path / 'o' / 'summary.json'}",
                              "notes.txt": "x"}
    assert tree(out) == {"summary.json": "old\n", "timeseries.png": "old"}


@pytest.mark.parametrize("marker", [b"[" * 100_000, b"\xff", b"{\"of\": 3}", b"null"])
def test_issue35_3_a_damaged_marker_marks_nothing(tmp_path, marker):
    leftover = tmp_path / ".o.nfc-new-0123abcd"
    leftover.mkdir()
    (leftover / output.STAGE_MARKER).write_bytes(marker)
    first_set(tmp_path / "o")
    assert sorted(os.listdir(leftover)) == [output.STAGE_MARKER]


def test_issue35_3_the_staging_directory_is_marked_and_the_marker_does_not_stay(tmp_path):
    seen = {}
    with OutputDirectory(tmp_path / "o", RUN_LAYOUT) as held, held.replace() as stage:
        seen = json.loads((stage / output.STAGE_MARKER).read_text())
        write_text(stage / "summary.json", "{}\n")
    assert seen == {"nfc": "staging directory", "of": str(tmp_path / "o")}
    assert sorted(os.listdir(tmp_path / "o")) == ["summary.json"]


# ------------------------------------------------- 9. an --out that cannot be renamed
def test_issue35_9_a_mount_point_is_refused_before_anything(tmp_path, monkeypatch):
    out = tmp_path / "mnt"
    out.mkdir()
    monkeypatch.setattr(output, "_is_mount_point", lambda path: path == out)
    for check in (output.check_output_directory,
                  lambda p: OutputDirectory(p, RUN_LAYOUT).__enter__()):
        with pytest.raises(OutputError, match=rf"^{out} is a mount point: nfc replaces its "
                                              "output directory by renaming"):
            check(out)
    assert os.listdir(out) == []


def test_issue35_9_a_bind_mount_is_found_in_mountinfo(tmp_path, monkeypatch):
    out = tmp_path / "with space"
    out.mkdir()
    escaped = str(out).replace(" ", "\\040").encode()
    table = b"36 35 98:0 / " + escaped + b" rw,relatime shared:1 - ext4 /dev/x rw\n"
    real_open = open
    monkeypatch.setattr("builtins.open", lambda path, *a, **k: __import__("io").BytesIO(table)
                        if path == "/proc/self/mountinfo" else real_open(path, *a, **k))
    assert output._is_mount_point(out) and not output._is_mount_point(tmp_path)
