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
