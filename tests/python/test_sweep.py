"""biped.read_sweep / sweep_table / read_sweep_info on a tiny sweep run by `biped sweep`."""
import json
import shutil

import numpy as np
import pytest

import biped
from conftest import run_cli

SWEEP = """
[base]
set = { mode = "single-support", duration = 0.01, plant = "closed-form" }

[[axis]]
key = "controller"
values = ["ctc", "iabc"]

[[axis]]
key = "alpha"
values = [0.0, 1.0]
"""


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("sweep")
    (base / "tiny.toml").write_text(SWEEP)
    out = base / "out"
    run_cli("sweep", base / "tiny.toml", "--out", out, "--jobs", 2, "--quiet")
    return out


def file_rows(directory):
    with open(directory / "results.jsonl") as f:
        return [json.loads(line) for line in f]


def test_rows_are_the_results_file_in_run_order(sweep_dir):
    rows = biped.read_sweep(sweep_dir)
    assert [r["index"] for r in rows] == [0, 1, 2, 3]
    assert sorted(file_rows(sweep_dir), key=lambda r: r["index"]) == rows
    assert biped.read_sweep(str(sweep_dir / "results.jsonl")) == rows
    assert [(r["parameters"]["controller"], r["parameters"]["alpha"]) for r in rows] == [
        ("ctc", 0.0), ("ctc", 1.0), ("iabc", 0.0), ("iabc", 1.0)]
    assert all(r["status"] == "ok" for r in rows)


def test_table_has_one_array_per_key(sweep_dir):
    rows = biped.read_sweep(sweep_dir)
    table = biped.sweep_table(sweep_dir)
    np.testing.assert_array_equal(table["index"], [0, 1, 2, 3])
    assert table["index"].dtype.kind == "i"
    assert list(table["parameters.controller"]) == ["ctc", "ctc", "iabc", "iabc"]
    np.testing.assert_array_equal(table["parameters.alpha"], [0.0, 1.0, 0.0, 1.0])
    np.testing.assert_array_equal(table["metrics.worst_rms_error"], [r["metrics"]["worst_rms_error"] for r in rows])
    assert table["metrics.rms_error"].shape == (4, 8)
    np.testing.assert_array_equal(table["metrics.rms_error"][2], rows[2]["metrics"]["rms_error"])
    assert table["metrics.fell"].dtype == bool
    assert set(table) >= {"id", "status", "wall_time", "metrics.steps_completed"}
    # The same from the rows, and a row without metrics (a run that threw) gives NaN there.
    errored = dict(rows[0], status="error", error="boom", metrics=None)
    mixed = biped.sweep_table(rows[1:] + [errored])
    assert np.isnan(mixed["metrics.worst_rms_error"][-1])
    assert np.isnan(mixed["metrics.rms_error"][-1]).all()
    np.testing.assert_array_equal(mixed["metrics.worst_rms_error"][:-1], table["metrics.worst_rms_error"][1:])


def test_sweep_info(sweep_dir):
    info = biped.read_sweep_info(sweep_dir)
    with open(sweep_dir / "sweep.json") as f:
        assert info["sweep"] == json.load(f)
    assert info["sweep"]["runs_total"] == 4 and "runs" not in info["sweep"]  # runs are made from their index
    assert [a["size"] for a in info["sweep"]["axes"]] == [2, 2]
    assert sorted(r["index"] for r in biped.read_sweep(sweep_dir)) == [0, 1, 2, 3]
    assert info["base_configuration"]["mode"] == "single-support"


def test_torn_last_line_is_dropped_with_a_warning(sweep_dir, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(sweep_dir, copy, ignore=shutil.ignore_patterns(".biped-lock"))
    with open(copy / "results.jsonl", "a") as f:
        f.write('{"id": "00004-cut')
    with pytest.warns(RuntimeWarning, match="partial row"):
        rows = biped.read_sweep(copy)
    assert len(rows) == 4


def test_bad_results_are_input_errors(tmp_path):
    with pytest.raises(biped.InputError, match="no results.jsonl"):
        biped.read_sweep(tmp_path)
    (tmp_path / "results.jsonl").write_text('{"id": "a", "index": 0}\nnot json\n{"id": "b", "index": 1}\n')
    with pytest.raises(biped.InputError, match=r"results.jsonl:2: not a results row"):
        biped.read_sweep(tmp_path)
    with pytest.raises(biped.InputError, match="no such sweep"):
        biped.read_sweep(tmp_path / "missing")
