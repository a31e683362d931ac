"""Robots from URDF and MJCF in Python: import_robot writes the robot file `biped import` writes,
Robot() loads a pinned model directly, and an imported third-party-style walker runs a controller
written in Python; bad options are named."""
import os

import numpy as np
import pytest

import biped
from conftest import SOURCE_DIR, run_cli
from laws import ComputedTorque

WALKER = os.path.join(SOURCE_DIR, "tests", "fixtures", "import", "five_link_walker.xml")


def test_import_robot_is_biped_import(tmp_path):
    text = biped.import_robot(WALKER, tmp_path / "py.toml", contact="shin", contact_point="foot")
    run_cli("import", WALKER, "--contact", "shin", "--contact-point", "foot", "--out", tmp_path / "cli.toml")
    assert (tmp_path / "py.toml").read_text() == text == (tmp_path / "cli.toml").read_text()
    robot = biped.Robot(tmp_path / "py.toml")
    assert robot.name == "five_link_walker" and robot.joint_names == ["contact", "knee", "hip", "hip_left", "knee_left"]
    same = biped.import_robot(WALKER, contact="shin", contact_point=[0.0, 0.0, -0.4])  # the site, in the shin's frame
    assert same == text


def test_an_imported_walker_runs_a_python_controller(tmp_path):
    biped.import_robot(WALKER, tmp_path / "walker.toml", contact="shin", contact_point="foot")
    run = biped.simulate(overrides={"gait": "hold", "mode": "single-support", "duration": 0.5},
                         robot=tmp_path / "walker.toml", controller=ComputedTorque())
    assert run.status == "ok", run.error
    assert run.summary["samples"] == 2001
    assert max(run.summary["max_abs_error"]) < 1e-12
    with pytest.raises(biped.InputError, match="controller 'ctc' needs the gains files of robot 'five_link_walker'"):
        biped.simulate(overrides={"gait": "hold", "mode": "single-support"}, robot=tmp_path / "walker.toml", controller="ctc")


def test_a_pinned_model_loads_directly(tmp_path):
    path = tmp_path / "rabbit.xml"
    path.write_text(biped.Robot("rabbit").export("mjcf"))
    direct = biped.Robot(path)
    q = [1.6, 0.1, -0.2, 0.3, -0.6]
    np.testing.assert_allclose(direct.nominal(q)["M"], biped.Robot("rabbit").nominal(q)["M"], rtol=1e-13, atol=1e-13)


def test_bad_import_options_are_named():
    with pytest.raises(biped.InputError, match="floating base"):
        biped.import_robot(WALKER)
    with pytest.raises(biped.InputError, match="no body named 'shinn'"):
        biped.import_robot(WALKER, contact="shinn", contact_point="foot")
    with pytest.raises(TypeError, match="mirror"):
        biped.import_robot(WALKER, contact="shin", contact_point="foot", mirror=[("thigh", "thigh_left")])
    with pytest.raises(TypeError, match="contact_point"):
        biped.import_robot(WALKER, contact="shin", contact_point=[1j, 0, 0])
