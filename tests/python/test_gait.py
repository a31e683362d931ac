"""biped.Gait: the gait registry's references against the CSV `biped gait` writes; parameters
and errors as the CLI's."""
import csv

import numpy as np
import pytest

import biped
from conftest import run_cli


def cli_text(v):
    return "%.10g" % (v + 0.0)  # experiments/cli/cli_gait.cpp: number()


def test_steady_gait_equals_biped_gait_csv(tmp_path):
    path = tmp_path / "plan.csv"
    run_cli("gait", "--pattern", "steady", "--steps", 3, "--dt", 0.01, "--out", path)
    with open(path) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    gait = biped.Gait("steady", {"steps": 3})
    assert gait.step_count == 3
    t = gait.times(0.01)
    assert len(t) == len(rows)
    s = gait.sample(t)
    n = 9
    assert s["q"].shape == s["qdot"].shape == s["qddot"].shape == (len(t), n)
    assert s["hip"].shape == (len(t), 2)
    expected_header = (["t", "step", "stance"] + [f"{p}{j}" for p in ("qd", "dqd", "ddqd") for j in range(n)]
                       + ["hip_x", "hip_y", "swing_tip_x", "swing_tip_y"])
    assert header == expected_header
    for i, row in enumerate(rows):
        ours = ([cli_text(s["t"][i]), str(s["step"][i]), str(s["stance"][i])]
                + [cli_text(v) for key in ("q", "qdot", "qddot") for v in s[key][i]]
                + [cli_text(v) for v in (*s["hip"][i], *s["swing_toe_tip"][i])])
        assert ours == row, f"row {i}"


def test_gait_properties_and_scalar_samples():
    gait = biped.Gait("steady", {"steps": 4, "step_length": 0.25})
    assert gait.parameters["steps"] == "4"
    assert gait.stances == ["right", "left", "right", "left"]
    np.testing.assert_allclose(gait.step_start_times, np.concatenate([[0.0], np.cumsum(gait.step_durations)[:-1]]))
    assert gait.duration == pytest.approx(gait.step_durations.sum())
    assert gait.pivots.shape == (5, 2)
    one = gait.sample(0.3)
    assert one["q"].shape == (9,) and one["stance"] == "right" and one["step"] == 0
    np.testing.assert_array_equal(one["q"], gait.sample([0.3])["q"][0])
    assert not gait.state_dependent


def test_rabbit_hold_gait_holds_the_standing_posture():
    robot = biped.Robot("rabbit")
    gait = biped.Gait("hold", robot=robot)
    s = gait.sample(np.linspace(0.0, gait.duration, 5))
    assert s["q"].shape == (5, 5)
    np.testing.assert_allclose(s["q"], np.tile(robot.standing_posture, (5, 1)))
    np.testing.assert_array_equal(s["qdot"], 0.0)


def test_registry_lists_the_gaits_and_controllers():
    gaits = biped.gaits()
    assert {"steady", "gather", "hold", "hzd"} <= set(gaits)
    assert gaits["steady"]["parameters"]["steps"]["kind"] == "integer"
    controllers = biped.controllers()
    assert {"iabc", "ctc", "backstepping", "ctc_matched"} <= set(controllers)
    assert controllers["iabc"]["parameters"]["K1"]["kind"] == "real list"
    assert "alpha" in biped.scenario_keys()


def test_gait_errors_are_the_cli_messages():
    done = run_cli("gait", "--pattern", "steady", "--set", "stride=3", "--out", "/dev/null", check=False)
    assert done.returncode != 0
    with pytest.raises(biped.InputError) as caught:
        biped.Gait("steady", {"stride": 3})
    assert str(caught.value) in done.stderr
    assert "unknown parameter 'stride'" in str(caught.value)
    with pytest.raises(biped.InputError, match="unknown gait 'moonwalk'; valid: "):
        biped.Gait("moonwalk")
    with pytest.raises(biped.InputError, match="steps"):
        biped.Gait("steady", {"steps": 0})


def test_a_table_larger_than_the_guard_is_refused_before_anything_is_sampled():
    gait = biped.Gait("steady", {"steps": 200})
    with pytest.raises(biped.InputError, match=r"the table would have 160000001 rows .* above max_output_bytes = 2e\+09"):
        gait.times(dt=1e-6)
    assert len(gait.times(dt=1e-3, max_output_bytes=0)) == 160001  # 0: no limit, as the CLI's


def test_a_long_sampling_answers_a_signal():
    """Ctrl-C (here a timer's SIGALRM whose handler raises) ends Gait.sample, which checks for
    signals while it samples; it ignored them (issue 23)."""
    import signal

    class Interrupted(Exception):
        pass

    def interrupt(signum, frame):
        raise Interrupted()

    gait = biped.Gait("steady", {"steps": 200})
    times = np.linspace(0.0, gait.duration, 300_000)  # about 0.7 s of sampling
    previous = signal.signal(signal.SIGALRM, interrupt)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.02)
        with pytest.raises(Interrupted):
            gait.sample(times)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
