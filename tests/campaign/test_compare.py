"""Tests of nfc.campaign.compare: failures, the command flown, and who beats whom
(issues 10 and 32), on hand-written rows."""
from __future__ import annotations

from nfc.campaign.compare import EXCURSIONS, beats, beats_on, failed, failure, flew


def row(alpha=0.5, mu_dot=5.0, beta=2.0, **extra):
    return {"status": "ok", "unstable": False, "alpha_rms_err_deg": alpha,
            "mu_dot_rms_err_dps": mu_dot, "beta_max_abs_deg": beta} | extra


def test_issue10_a_failure_is_unstable_incomplete_or_beyond_a_stop_where_the_baseline_flew():
    base = row()
    assert not failed(row(), base)
    assert failed(row(unstable=True), base)
    assert failed(row(status="incomplete"), base)
    assert failed(row(rudder_cmd_position_limit_frac=0.0101), base)
    assert not failed(row(rudder_cmd_position_limit_frac=0.01), base)
    # command-rate saturation counts as much (issue 10: "count command saturation")
    assert failed(row(aileron_cmd_rate_limit_frac=0.0101), base)
    assert not failed(row(aileron_cmd_rate_limit_frac=0.01, elevator_rate_limit_frac=0.5), base)


def test_issue10_rate_saturation_fails_only_beyond_the_baselines_own():
    """Where P's steps themselves ask for more than the rate limit (sharp doublets),
    the candidate may too, up to P's fraction; beyond a stop stays absolute."""
    base = row(elevator_cmd_rate_limit_frac=0.05, rudder_cmd_position_limit_frac=0.05)
    assert not failed(row(elevator_cmd_rate_limit_frac=0.05), base)
    assert failed(row(elevator_cmd_rate_limit_frac=0.0501), base)
    assert failed(row(aileron_cmd_rate_limit_frac=0.0101), base)  # not P's surface
    assert failed(row(rudder_cmd_position_limit_frac=0.0101), base)


def test_issue10_a_departure_recovered_from_is_a_failure_where_the_baseline_did_not_depart():
    """Twice the metrics' departure bound (5 x 1 deg) on alpha and beta at any frame;
    not mu_dot: a fast roll's onset error (held-out sample 17: 30.9 deg/s against P's
    27.9 at a 58 deg/s command) is no departure."""
    assert EXCURSIONS == {"alpha_max_err_deg": 10.0, "beta_max_abs_deg": 10.0}
    calm = row(alpha_max_err_deg=4.0, mu_dot_max_err_dps=27.9)
    assert failed(row(alpha_max_err_deg=32.5), calm)  # tuning sample 51 of the eighth search
    assert failed(row(beta=10.5), calm)
    assert not failed(row(mu_dot_max_err_dps=30.9), calm)
    assert not failed(row(alpha_max_err_deg=10.0), calm)
    assert not failed(row(alpha_max_err_deg=34.0), row(alpha_max_err_deg=35.0))  # both depart
    assert not failed(row(unstable=True), row(status="incomplete"))  # the baseline failed too
    assert not failed(row(status="incomplete"), row(unstable=True))  # so it did here


def test_issue32_a_run_flies_its_command_if_it_completes_and_ends_its_roll():
    assert flew(row()) and flew(row(roll_flown=True))  # no roll commanded: None
    assert not flew(row(roll_flown=False))
    assert not flew(row(status="incomplete", roll_flown=True))


def test_issue32_a_run_that_does_not_fly_its_roll_beats_nothing():
    """The paper's roll of issue 32: the GRBFN rolled 129 of 180 deg with 0.90 deg of
    sideslip against P's 111 deg and 3.32 deg."""
    slow = row(0.85, 5.15, 0.90, roll_flown=False)
    assert not beats(slow, row(1.25, 7.12, 3.32, roll_flown=False))
    assert not beats_on(slow, row(1.25, 7.12, 3.32))


def test_issue32_flying_the_command_comes_before_accuracy():
    flown = row(1.0, 3.0, 1.5, roll_flown=True)
    assert beats(flown, row(0.5, 6.0, 0.9, roll_flown=False))  # it did not fly the roll
    assert not beats_on(flown, row(0.5, 6.0, 0.9, roll_flown=False))  # but is more accurate
    assert beats(flown, row(0.5, 2.0, 0.5, unstable=True))  # stability before accuracy
    assert not beats(row(unstable=True), row(2.0, 9.0, 5.0))


def test_issue32_between_two_flown_runs_every_metric_must_be_smaller():
    base = row(0.5, 5.0, 2.0)
    assert beats(row(0.4, 4.0, 1.0), base) and beats_on(row(0.4, 4.0, 1.0), base)
    for worse in (row(0.6, 4.0, 1.0), row(0.4, 5.0, 1.0), row(0.4, 4.0, 2.5)):
        assert not beats(worse, base)
    assert beats_on(row(0.4, 5.0, 2.5), base, ("alpha_rms_err_deg",))  # on one metric


def test_issue32_a_failure_says_why_in_one_line():
    base = row()
    assert failure(row(), base) is None
    assert failure(row(status="diverged", stop_reason="alpha beyond the tables"),
                   base) == "diverged: alpha beyond the tables"
    assert failure(row(unstable=True, unstable_reason="elevator command oscillates"),
                   base) == "unstable: elevator command oscillates"
    assert failure(row(alpha_max_err_deg=12.5), base) == "departed: alpha_max_err_deg 12.5 > 10"
    assert failure(row(rudder_cmd_rate_limit_frac=0.025), base) == (
        "rudder commanded beyond its rate limit in 2.5 % of the frames")
    assert failure(row(unstable=True), row(status="diverged")) is None
