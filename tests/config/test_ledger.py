"""Tests of nfc.config.ledger (issue 32): the ledger of drawn samples read strictly, a draw
recorded once, and only recorded draws flown."""
import datetime
import random
import shutil
import subprocess
from pathlib import Path

import pytest
from error_cases import marked_line

from nfc.config.ledger import (Entry, format_ledger, load_drawn, load_ledger, record_draw)
from nfc.config.sweepfile import Draw, load_sweep
from nfc.errors import ConfigError

DATA = Path(__file__).parents[1] / "data"
SUITE = DATA / "suites" / "short_draw.yaml"
INVALID = DATA / "ledgers" / "invalid"
ROOT = Path(__file__).resolve().parents[2]


def entry(seed: int, suite: str = "short-draw", samples: int = 2) -> Entry:
    return Entry(suite, seed, samples, datetime.date(2026, 12, 21), "abc1234", "test")


def ledger_with(tmp_path, *entries: Entry) -> Path:
    path = tmp_path / "draws.yaml"
    path.write_text(format_ledger(entries), encoding="utf-8")
    return path


def suite_copy(tmp_path) -> Path:
    """The short suite and its base in ``tmp_path``: outside any git checkout."""
    for name in ("short_draw.yaml", "short_roll.yaml"):
        shutil.copy(DATA / "suites" / name, tmp_path / name)
    return tmp_path / "short_draw.yaml"


# --------------------------------------------------------------------------
# Recording a draw


def test_issue32_a_draw_is_recorded_with_its_date_commit_and_purpose(tmp_path):
    ledger = tmp_path / "book" / "draws.yaml"
    ledger.parent.mkdir()
    recorded = record_draw(SUITE, 901, "test: issue 32", ledger=ledger)
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True,
                          capture_output=True, check=True).stdout.strip()
    assert recorded == Entry("short-draw", 901, 2, datetime.date.today(), head,
                             "test: issue 32")
    assert recorded.where == f"{ledger}:7"
    again = record_draw(SUITE, 902, "validation", samples=5, ledger=ledger)
    assert load_ledger(ledger).entries == (recorded, again)
    assert again.samples == 5


def test_issue32_outside_a_git_checkout_the_commit_is_unknown(tmp_path):
    suite = suite_copy(tmp_path)
    assert record_draw(suite, 903, "test").commit == "unknown"
    assert load_ledger(tmp_path / "draws.yaml").find(903).commit == "unknown"  # the default


def test_issue32_a_seed_the_ledger_holds_is_refused_for_any_suite(tmp_path):
    ledger = ledger_with(tmp_path, entry(904, suite="another-suite"))
    before = ledger.read_bytes()
    with pytest.raises(ConfigError) as info:
        record_draw(SUITE, 904, "test", ledger=ledger)
    assert str(info.value) == (f"{ledger}:7: seed 904 is already drawn (from another-suite, "
                               "2 samples, 2026-12-21, for 'test'): choose another seed")
    assert ledger.read_bytes() == before


def test_issue32_a_private_ledger_refuses_a_seed_the_shipped_one_holds(tmp_path):
    """envelope_unseen21.yaml's seed, spent in the shipped ledger, is not drawn again
    into a ledger of one's own (an installed wheel's user's)."""
    ledger = tmp_path / "mine.yaml"
    with pytest.raises(ConfigError, match=r"suites/draws.yaml:\d+: seed 44683 is already drawn "
                                          r"\(from envelope, 120 samples, 2026-12-21, for "
                                          r"'validation \(was envelope_unseen21.yaml\)'\)"):
        record_draw(SUITE, 44683, "test", ledger=ledger)
    assert not ledger.exists()


@pytest.mark.parametrize("seed, where", [
    (6, "short_draw.yaml:6: sampling.random.seed"),  # the suite's own samples
    (3, "short_suite.yaml:6: sampling.random.seed"),  # a file beside it
    (2026, r"suites/envelope.yaml:\d+: sampling.random.seed"),  # shipped
    (10, r"suites/envelope.yaml:\d+: split.seed"),
])
def test_issue32_a_seed_a_suite_file_uses_itself_is_refused(tmp_path, seed, where):
    ledger = ledger_with(tmp_path, entry(905))
    before = ledger.read_bytes()
    with pytest.raises(ConfigError, match=rf"{where} is {seed}: a seed a suite file uses "
                                          r"itself is not drawn .*: choose another seed$"):
        record_draw(SUITE, seed, "test", ledger=ledger)
    assert ledger.read_bytes() == before
    with pytest.raises(ConfigError):
        record_draw(SUITE, seed, "test", ledger=tmp_path / "new.yaml")
    assert not (tmp_path / "new.yaml").exists()


@pytest.mark.parametrize("suite, purpose, message", [
    (SUITE, "two\nlines", r"^purpose must be one line of printable text, got 'two\\nlines'$"),
    (SUITE, " ", r"^purpose must be one line of printable text"),
    (DATA / "sweeps" / "grid.yaml", "test", r"grid.yaml:1: grid-test samples a grid"),
])
def test_issue32_a_bad_purpose_or_a_grid_suite_is_refused(tmp_path, suite, purpose, message):
    ledger = ledger_with(tmp_path, entry(906))
    before = ledger.read_bytes()
    with pytest.raises(ConfigError, match=message):
        record_draw(suite, 907, purpose, ledger=ledger)
    assert ledger.read_bytes() == before


def test_issue32_the_ledger_is_written_atomically(tmp_path, monkeypatch):
    """A failed write leaves the old ledger and no temporary file (nfc.io.output)."""
    from nfc.io import output

    ledger = ledger_with(tmp_path, entry(908))
    before = ledger.read_bytes()

    def full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output.os, "fsync", full)
    with pytest.raises(OSError, match="No space left"):
        record_draw(SUITE, 909, "test", ledger=ledger)
    assert ledger.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["draws.yaml"]


def test_issue32_a_ledger_that_cannot_be_written_says_to_give_another(tmp_path, monkeypatch):
    from nfc.io import output

    ledger = ledger_with(tmp_path, entry(916))
    before = ledger.read_bytes()

    def read_only(*args):
        raise OSError(30, "Read-only file system", str(tmp_path / ".draws.yaml.x.tmp"))

    monkeypatch.setattr(output.os, "open", read_only)
    with pytest.raises(ConfigError) as info:
        record_draw(SUITE, 917, "test", ledger=ledger)
    assert str(info.value) == (f"{ledger}: cannot write the ledger (Read-only file system): "
                               "record the draw in a ledger of your own (--ledger PATH)")
    assert ledger.read_bytes() == before


# --------------------------------------------------------------------------
# Reading it strictly: each invalid file marks its line with "# <- error"

INVALID_CASES = {
    "unknown_key.yaml": "unknown key 'note' in draws[1] (expected one of: commit, date, "
    "purpose, samples, seed, suite)",
    "unknown_top_key.yaml": "unknown key 'entries' in ledger (expected one of: draws)",
    "seed_not_integer.yaml": "'draws[1].seed' must be an integer, got 'abc'",
    "seed_fraction.yaml": "'draws[0].seed' must be an integer, got 1.5",
    "negative_seed.yaml": "'draws[0].seed' must be >= 0, got -3",
    "zero_samples.yaml": "'draws[0].samples' must be >= 1, got 0",
    "date_unquoted.yaml": "unsupported YAML value '2026-12-21' of type timestamp (quote it if "
    "it is text)",
    "bad_date.yaml": "draws[1].date: must be an ISO date (YYYY-MM-DD), got '2026-13-01'",
    "commit_number.yaml": "'draws[0].commit' must be a string, got 1234567",
    "missing_purpose.yaml": "missing key 'purpose' in draws[1]",
    "purpose_empty.yaml": "draws[0].purpose: must be one line of printable text, got ''",
    "duplicate_seed.yaml": "seed 1 again (first drawn at line 2): a seed is drawn once",
    "not_a_list.yaml": "'draws' must be a list, got {'suite': 's', 'seed': 3}",
}


def test_issue32_every_invalid_ledger_has_a_case():
    assert sorted(path.name for path in INVALID.glob("*.yaml")) == sorted(INVALID_CASES)


@pytest.mark.parametrize("file_name", sorted(INVALID_CASES))
def test_issue32_a_broken_ledger_is_one_line_naming_file_line_and_key(file_name):
    path = INVALID / file_name
    with pytest.raises(ConfigError) as info:
        load_ledger(path)
    assert str(info.value) == f"{path}:{marked_line(path)}: {INVALID_CASES[file_name]}"
    assert info.value.source == str(path) and info.value.line == marked_line(path)


def test_issue32_a_broken_ledger_refuses_every_draw_and_stays_as_it_was(tmp_path):
    ledger = tmp_path / "draws.yaml"
    shutil.copy(INVALID / "seed_not_integer.yaml", ledger)
    before = ledger.read_bytes()
    for attempt in (lambda: record_draw(SUITE, 910, "test", ledger=ledger),
                    lambda: load_drawn(SUITE, 1, ledger=ledger)):
        with pytest.raises(ConfigError, match=r"draws.yaml:3: 'draws\[1\].seed' must be"):
            attempt()
    assert ledger.read_bytes() == before


def test_issue32_a_ledger_reads_back_what_it_wrote(tmp_path):
    """Texts are written double-quoted, so that any one-line text reads back as text."""
    entries = (entry(1), Entry("a: b", 2, 3, datetime.date(2026, 1, 2), "unknown",
                               'quotes " and \\ and β, 12'))
    assert format_ledger(entries).endswith('purpose: "quotes \\" and \\\\ and β, 12"}\n')
    assert load_ledger(ledger_with(tmp_path, *entries)).entries == entries
    assert load_ledger(ledger_with(tmp_path)).entries == ()  # draws: []
    assert load_ledger(tmp_path / "absent.yaml").entries == ()


# --------------------------------------------------------------------------
# Flying a recorded draw


def test_issue32_a_recorded_draw_loads_its_recorded_samples(tmp_path):
    ledger = ledger_with(tmp_path, entry(911, samples=3))
    sweep = load_drawn(SUITE, 911, ledger=ledger)
    assert sweep.name == "short-draw-draw911" and len(sweep.samples) == 3
    rng = random.Random(911)
    assert [tuple(s.values.values()) for s in sweep.samples] == [
        (rng.uniform(140, 160), rng.uniform(10, 20)) for _ in range(3)]
    assert load_drawn(SUITE, 911, samples=2, ledger=ledger).samples == sweep.samples[:2]
    assert sweep.samples == load_sweep(SUITE, draw=Draw(911, 3)).samples


def test_issue32_an_unrecorded_draw_is_refused_with_how_to_record_it(tmp_path):
    ledger = ledger_with(tmp_path, entry(912))
    with pytest.raises(ConfigError) as info:
        load_drawn(SUITE, 913, ledger=ledger)
    assert str(info.value) == (f"{ledger}: seed 913 is not in this ledger of draws: record "
                               f"it first with 'nfc draw {SUITE} --seed 913 --purpose TEXT "
                               f"--ledger {ledger}'")
    with pytest.raises(ConfigError, match=r"absent.yaml: seed 913 cannot be flown: there is "
                                          r"no such ledger of draws: record it first"):
        load_drawn(SUITE, 913, ledger=tmp_path / "absent.yaml")


def test_issue32_a_draw_of_another_suite_or_of_more_samples_is_refused(tmp_path):
    ledger = ledger_with(tmp_path, entry(914, suite="short-suite"), entry(915))
    with pytest.raises(ConfigError) as info:
        load_drawn(SUITE, 914, ledger=ledger)
    assert str(info.value) == (f"{ledger}:7: seed 914 was drawn from suite 'short-suite', not "
                               f"from 'short-draw' ({SUITE}:3): record a draw of this suite "
                               "with 'nfc draw'")
    with pytest.raises(ConfigError, match=r"draws.yaml:8: seed 915 was drawn for 2 samples, "
                                          r"not 3: draws past those were never recorded"):
        load_drawn(SUITE, 915, samples=3, ledger=ledger)
