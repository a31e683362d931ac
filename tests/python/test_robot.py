"""biped.Robot: properties, the nominal and actual terms against the symbolic reference
(tests/fixtures/symbolic_dynamics_*.json) and against `biped model`, errors as the CLI's."""
import os

import numpy as np
import pytest

import biped
from conftest import SOURCE_DIR, cli_error, cli_json, fixture, run_cli

Q = [1.92, 1.92, 1.57, 0.1, -0.2, 0.3, -0.4, 1.57, 1.92]
QDOT = [0.3, -0.2, 0.1, 0.5, -0.7, 0.2, 0.4, -0.1, 0.6]


def vec(values):
    return ",".join(repr(float(v)) for v in values)


def test_the_module_names_its_version_and_licence_as_the_cli_does():
    lines = run_cli("--version").stdout.splitlines()
    assert lines[0] == "biped " + biped.__version__
    assert biped.__license__ == "Apache-2.0"
    assert lines[2] == "licence: " + biped.__license__


def test_nine_link_properties_match_the_robot_file():
    sym = fixture("symbolic_dynamics_nine_link.json")
    robot = biped.Robot()
    assert robot.name == "nine_link"
    assert robot.dof == 9
    assert robot.joint_names == sym["coordinates"]
    assert robot.link_names == sym["links"]
    assert robot.actuated.dtype == bool and robot.actuated.shape == (9,)
    assert not robot.actuated[0] and robot.actuated[1:].all()  # the paper's passive stance toe
    assert robot.actuated_joints == sym["coordinates"][1:]
    assert robot.gravity == sym["gravity"]
    assert os.path.samefile(robot.source, os.path.join(SOURCE_DIR, "biped/robots/nine_link.toml"))
    assert robot.nominal_masses.shape == (9,) and robot.nominal_masses[4] == 49.0
    assert robot.joint_limits.shape == (9, 2)
    assert robot.tree_link_names("left") == sym["links"][::-1]


def test_robots_by_name_and_by_path_are_the_same():
    by_name = biped.Robot("rabbit")
    by_path = biped.Robot(os.path.join(SOURCE_DIR, "biped/robots/rabbit.toml"))
    assert by_name.name == by_path.name == "rabbit"
    assert by_name.dof == 5
    assert by_name.joint_names == by_path.joint_names
    q = np.array([1.5869752, 0, 0, 0.3, -0.6])
    np.testing.assert_array_equal(by_name.nominal(q)["M"], by_path.nominal(q)["M"])


@pytest.mark.parametrize("name", ["nine_link", "rabbit"])
def test_terms_match_the_symbolic_derivation(name):
    sym = fixture(f"symbolic_dynamics_{name}.json")
    robot = biped.Robot(name, mass_policy="allow")  # nine_link at t = 2 has m1 < 0: the literal model too
    checked = {"nominal": 0, "actual": 0}
    for case in sym["cases"]:
        if case["masses_kind"] == "nominal":
            terms = robot.nominal(case["q"], case["qdot"], stance=case["stance"])
        else:
            terms = robot.actual(case["q"], case["qdot"], t=case["t"], alpha=1.0, beta=1.0, stance=case["stance"])
            np.testing.assert_allclose(terms["masses"], case["masses_by_chain_position"], rtol=1e-12)
        M = terms["M"]
        assert M.shape == (robot.dof, robot.dof) and M.dtype == np.float64
        np.testing.assert_allclose(M, case["M"], rtol=1e-9, atol=1e-9 * np.abs(case["M"]).max())
        np.testing.assert_allclose(terms["C"], case["C"], rtol=1e-9, atol=1e-9 * max(1.0, np.abs(case["C"]).max()))
        np.testing.assert_allclose(terms["G"], case["G"], rtol=1e-9, atol=1e-9 * np.abs(case["G"]).max())
        assert np.abs(M - M.T).max() <= 1e-14 * np.abs(M).max()  # as tests/biped/test_symbolic_dynamics.cpp
        if min(case["masses_by_chain_position"]) > 0:
            assert np.linalg.eigvalsh(M).min() > 0
        checked[case["masses_kind"]] += 1
    assert checked["nominal"] >= 24 and checked["actual"] >= 12


def test_posture_and_energies_match_the_symbolic_derivation():
    sym = fixture("symbolic_dynamics_nine_link.json")
    robot = biped.Robot()
    case = next(c for c in sym["cases"] if c["masses_kind"] == "nominal" and c["stance"] == "left")
    p = robot.posture(case["q"], stance="left")
    np.testing.assert_allclose(p["joints"], case["joints"], atol=1e-12)
    np.testing.assert_allclose(p["ends"], case["ends"], atol=1e-12)
    np.testing.assert_allclose(p["com"], case["coms"], atol=1e-12)
    np.testing.assert_allclose(p["swing_contact"], case["swing_contact"], atol=1e-12)
    assert robot.kinetic_energy(case["q"], case["qdot"], stance="left") == pytest.approx(case["kinetic_energy"], rel=1e-9)
    assert robot.potential_energy(case["q"], stance="left") == pytest.approx(case["potential_energy"], rel=1e-9)


@pytest.mark.parametrize("stance,t,alpha,beta", [("right", 0.5, 1.0, 1.0), ("left", 0.3, 0.5, 2.0)])
def test_terms_equal_biped_model(stance, t, alpha, beta):
    cli = cli_json("model", "--q", vec(Q), "--qdot", vec(QDOT), "--t", t, "--stance", stance,
                   "--alpha", alpha, "--beta", beta)
    robot = biped.Robot()
    nominal = robot.nominal(np.array(Q), np.array(QDOT), stance=stance)
    actual = robot.actual(Q, QDOT, t=t, alpha=alpha, beta=beta, stance=stance)
    for key in ("M", "C", "G", "F"):
        np.testing.assert_array_equal(nominal[key], np.array(cli[key]), err_msg=key)
        np.testing.assert_array_equal(actual[key], np.array(cli[key + "_actual"]), err_msg=key + "_actual")
    np.testing.assert_array_equal(actual["masses"], cli["masses_actual"])
    np.testing.assert_array_equal(actual["disturbance"], cli["disturbance"])
    assert actual["clamped_links"] == cli["clamped_links"]
    assert robot.kinetic_energy(Q, QDOT, stance) == cli["kinetic_energy"]
    assert robot.potential_energy(Q, stance) == cli["potential_energy"]
    posture = robot.posture(Q, stance)
    np.testing.assert_array_equal(posture["joints"], np.array(cli["points"][:-1]))
    np.testing.assert_array_equal(posture["swing_contact"], cli["swing_contact"])


def test_qdot_defaults_to_zero_and_uncertainty_closes_the_equation():
    robot = biped.Robot()
    np.testing.assert_array_equal(robot.nominal(Q)["C"], robot.nominal(Q, np.zeros(9))["C"])
    tau = np.linspace(-5.0, 5.0, 9)
    u = robot.uncertainty(Q, QDOT, tau, t=0.4)
    a = robot.actual(Q, QDOT, t=0.4)
    n = robot.nominal(Q, QDOT)
    # Mbar qdd_a + Cbar + Gbar + Fbar + tau_d = tau, and Gamma = qdd_a - M^-1 (tau - C - G - F).
    np.testing.assert_allclose(a["M"] @ u["qdd_actual"] + a["C"] + a["G"] + a["F"] + a["disturbance"], tau, atol=1e-9)
    np.testing.assert_allclose(u["Gamma"], u["qdd_actual"] - np.linalg.solve(n["M"], tau - n["C"] - n["G"] - n["F"]),
                               rtol=1e-9, atol=1e-9)


def test_negative_actual_mass_is_the_cli_error():
    message = cli_error("model", "--q", vec(Q), "--t", 2.0, "--mass-policy", "error")
    with pytest.raises(biped.UnphysicalModelError) as caught:
        biped.Robot(mass_policy="error").actual(Q, t=2.0)
    assert str(caught.value) == message
    assert isinstance(caught.value, biped.Error) and isinstance(caught.value, RuntimeError)
    clamped = biped.Robot(mass_policy="clamp").actual(Q, t=2.0)
    assert clamped["clamped_links"]


def test_defective_robot_file_is_the_cli_error(tmp_path):
    text = open(os.path.join(SOURCE_DIR, "biped/robots/rabbit.toml")).read()
    bad = tmp_path / "bad.toml"
    bad.write_text(text + "\nnot_a_key = 1\n")
    message = cli_error("model", "--robot", bad, "--q", "0,0,0,0,0")
    with pytest.raises(biped.InputError) as caught:
        biped.Robot(str(bad))
    assert str(caught.value) == message
    assert isinstance(caught.value, ValueError)
    with pytest.raises(biped.InputError):
        biped.Robot(bad)  # a pathlib.Path works like a str


def test_bad_arguments_raise_input_errors():
    robot = biped.Robot()
    with pytest.raises(biped.InputError, match=r"q: expected 9 values"):
        robot.nominal([0.0, 1.0])
    with pytest.raises(biped.InputError, match=r"qdot\[2\] = nan is not finite"):
        robot.nominal(Q, [0, 0, float("nan"), 0, 0, 0, 0, 0, 0])
    with pytest.raises(biped.InputError, match="stance 'up' is not valid; valid: right, left"):
        robot.nominal(Q, stance="up")
    with pytest.raises(biped.InputError, match=r"alpha = -1 is out of range; valid: \[0, 1000\]"):
        robot.actual(Q, alpha=-1)
    with pytest.raises(ValueError):  # biped.InputError is a ValueError
        biped.Robot(mass_policy="sometimes")


@pytest.mark.parametrize("name,stance,fmt", [("nine_link", "right", "mjcf"), ("rabbit", "left", "urdf")])
def test_export_is_the_cli_file(tmp_path, name, stance, fmt):
    out = tmp_path / f"{name}.{fmt}"
    run_cli("export", "--robot", os.path.join(SOURCE_DIR, f"biped/robots/{name}.toml"), "--stance", stance,
            "--format", fmt, "--out", out)
    assert biped.Robot(name).export(fmt, stance=stance) == out.read_text()


def test_export_refuses_unknown_format_and_stance():
    robot = biped.Robot("rabbit")
    with pytest.raises(biped.InputError, match="export format 'sdf' is not valid; valid: urdf, mjcf"):
        robot.export("sdf")
    with pytest.raises(biped.InputError, match="stance 'middle' is not valid; valid: right, left"):
        robot.export("urdf", stance="middle")
