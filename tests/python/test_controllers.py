"""Controllers written in Python and the stepped closed loop (biped.Simulation): a Python law runs in
the same loop as the C++ laws (a Python computed-torque law is the built-in `ctc` to rounding), is
reset at every stance exchange, its exceptions reach the caller, what it returns is checked; a
Simulation stepped to its end is simulate()'s run, steps by samples or to a time, applies given
torques, resets, and stops on Ctrl-C."""
import _thread
import json
import threading

import numpy as np
import pytest

import biped
from laws import ComputedTorque

RABBIT = "rabbit_walk"  # ComputedTorque() with its default gains is RABBIT's built-in ctc


@pytest.fixture(scope="module")
def python_walk():
    law = ComputedTorque()
    return law, biped.simulate(RABBIT, {"gait.steps": 10}, controller=law)


def test_a_python_controller_walks_rabbit_ten_steps(python_walk):
    law, run = python_walk
    assert run.status == "ok", run.error
    assert run.summary["steps_completed"] == 10
    assert len(run.summary["touchdowns"]) == 10
    assert run.controller == "python:ComputedTorque"
    assert run.configuration["controller"] == {"name": "python:ComputedTorque", "parameters": {}}


def test_the_python_law_is_the_builtin_ctc_to_rounding(python_walk):
    _, run = python_walk
    cpp = biped.simulate(RABBIT, {"gait.steps": 10}, controller="ctc")
    assert cpp.summary["samples"] == run.summary["samples"]
    for j in range(5):
        assert np.max(np.abs(run.timeseries[f"q{j}"] - cpp.timeseries[f"q{j}"])) < 1e-9
        assert np.max(np.abs(run.timeseries[f"tau{j}"] - cpp.timeseries[f"tau{j}"])) < 1e-6


def test_reset_at_the_start_and_at_every_stance_exchange(python_walk):
    law, run = python_walk
    stances = [stance for _, stance in law.resets]
    assert [first for first, _ in law.resets] == [True] + [False] * 9  # no exchange after the last step
    assert stances[:3] == ["right", "left", "right"]
    assert all(a != b for a, b in zip(stances, stances[1:]))


def test_the_nominal_model_is_the_robots():
    seen = {}

    class Probe:
        def reset(self, model, first_run):
            seen["model"] = model

        def compute(self, t, q, qdot, ref):
            seen.setdefault("q", (q.copy(), qdot.copy()))
            return np.zeros(len(q))

    biped.simulate(RABBIT, {"duration": 0.001}, controller=Probe())
    model, (q, qdot) = seen["model"], seen["q"]
    assert model.dof == 5 and model.robot_name == "rabbit" and model.stance_toe == "passive"
    assert model.joint_names == biped.Robot("rabbit").joint_names
    expected = biped.Robot("rabbit").nominal(q, qdot, stance=model.stance)
    for key in "MCGF":
        np.testing.assert_array_equal(model.terms(q, qdot)[key], expected[key])


def test_a_python_exception_reaches_the_caller_with_the_partial_results_written(tmp_path):
    class Failing(ComputedTorque):
        def compute(self, t, q, qdot, ref):
            if t >= 0.01:
                raise ZeroDivisionError("the law's own bug")
            return super().compute(t, q, qdot, ref)

    with pytest.raises(ZeroDivisionError, match="the law's own bug"):
        biped.simulate(RABBIT, controller=Failing(), out=tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "error" and "ZeroDivisionError" in summary["error"]
    assert summary["end_time"] == pytest.approx(0.01)


def test_an_exception_in_reset_reaches_the_caller():
    class FailingReset(ComputedTorque):
        def reset(self, model, first_run):
            raise KeyError("no gains for " + model.robot_name)

    with pytest.raises(KeyError, match="rabbit"):
        biped.simulate(RABBIT, controller=FailingReset())
    with pytest.raises(KeyError, match="rabbit"):
        biped.Simulation(RABBIT, controller=FailingReset())


def returning(value):
    class Law:
        def compute(self, t, q, qdot, ref):
            return value

    return Law()


@pytest.mark.parametrize("value, error, text", [
    ("tau", TypeError, "returned a str"),
    (None, TypeError, "returned a NoneType"),
    (np.zeros(5) + 1j, TypeError, "dtype complex128"),
    (np.zeros(4), TypeError, "returned 4 values"),
    (np.zeros((5, 1)), TypeError, "2 dimensions"),
    ([0.0, 1.0, np.nan, 0.0, 0.0], ValueError, r"tau\[2\] = nan \(joint 'stance_hip'\)"),
    ([1.0, 0.0, 0.0, 0.0, 0.0], ValueError, r"tau\[0\] = 1 .* passive"),
])
def test_what_compute_returns_is_checked(value, error, text):
    with pytest.raises(error, match=text):
        biped.simulate(RABBIT, controller=returning(value))


def test_a_controller_argument_that_is_no_controller_is_a_type_error():
    with pytest.raises(TypeError, match="controller: expected a registered controller's name"):
        biped.simulate(RABBIT, controller=5)
    with pytest.raises(biped.InputError, match="controller.Kp is set, but the controller is supplied"):
        biped.simulate(RABBIT, {"controller.Kp": 1.0}, controller=ComputedTorque())


def test_integer_and_list_torques_are_accepted():
    run = biped.simulate(RABBIT, {"duration": 0.01}, controller=returning([0, 0, 0, 0, 0]))
    assert run.status == "ok" and np.all(run.timeseries["tau1"] == 0.0)


def test_a_simulation_stepped_to_its_end_is_simulates_run():
    sim = biped.Simulation(RABBIT, {"gait.steps": 3}, controller="ctc")
    assert sim.t == 0.0 and sim.step_index == 0 and sim.stance == "right" and not sim.done
    samples = 0
    while sim.step():
        samples += 1
    assert sim.done and sim.step_index == 2 and len(sim.touchdowns) == 3
    run = sim.result()
    ref = biped.simulate(RABBIT, {"gait.steps": 3}, controller="ctc")
    assert run.summary["samples"] == ref.summary["samples"]
    assert run.summary["touchdowns"] == ref.summary["touchdowns"]
    for column in ("time", "q1", "q4", "qdot2", "tau3"):
        np.testing.assert_array_equal(run.timeseries[column], ref.timeseries[column])
    assert [td["t"] for td in sim.touchdowns] == [td["t"] for td in ref.summary["touchdowns"]]


def test_steps_by_samples_and_to_a_time():
    sim = biped.Simulation(RABBIT, controller="ctc")
    q0 = sim.q
    assert sim.step(4)
    assert sim.t == pytest.approx(4 * 0.00025, abs=1e-15)
    assert not np.array_equal(sim.q, q0)
    assert sim.run(until=0.5)
    assert sim.t == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_array_equal(sim.reference.q.shape, (5,))
    sim.reset()
    assert sim.t == 0.0
    np.testing.assert_array_equal(sim.q, q0)


def test_given_torques_replace_the_controller():
    law = ComputedTorque()
    calls = []
    original = law.compute
    law.compute = lambda *a: calls.append(a[0]) or original(*a)
    sim = biped.Simulation(RABBIT, controller=law)
    sim.step(3, tau=[0.0, 1.0, -2.0, 3.0, -4.0])
    assert calls == []
    np.testing.assert_array_equal(sim.tau, [0.0, 1.0, -2.0, 3.0, -4.0])
    sim.step()
    assert len(calls) == 1 and calls[0] == pytest.approx(3 * 0.00025)
    with pytest.raises(biped.InputError, match=r"tau\[0\] = 1, but the stance toe \(joint 0\) is passive"):
        sim.step(tau=[1.0, 0, 0, 0, 0])
    with pytest.raises(biped.InputError, match="tau: expected 5 values"):
        sim.step(tau=[0.0, 1.0])


def test_a_simulation_ends_with_its_result():
    sim = biped.Simulation(RABBIT, {"duration": 0.01}, controller="ctc")
    assert not sim.run()
    run = sim.result()
    assert run.status == "ok" and run.summary["end_time"] == pytest.approx(0.01)
    with pytest.raises(RuntimeError, match="already taken"):
        sim.result()
    with pytest.raises(RuntimeError, match="reset"):
        sim.step()
    sim.reset()
    assert sim.step()


def test_ctrl_c_stops_a_python_controller_and_a_long_step():
    law = ComputedTorque()
    original = law.compute

    def interrupting(t, *rest):
        if t >= 0.005:
            _thread.interrupt_main()
        return original(t, *rest)

    law.compute = interrupting
    with pytest.raises(KeyboardInterrupt):
        biped.simulate(RABBIT, controller=law)

    sim = biped.Simulation(RABBIT, controller="ctc")  # 50 steps, about 36 s of walking
    threading.Timer(0.02, _thread.interrupt_main).start()
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    assert 0.0 < sim.t < 30.0 and not sim.done
