"""biped.simulate: a short run of the paper's scenario against `biped simulate` (time series to
the CSV's ten digits, summary.json, the files written), overrides and their errors as the CLI's,
the GIL released during the run, plugins."""
import csv
import json
import os
import threading
import time

import numpy as np
import pytest

import biped
from conftest import SOURCE_DIR, cli_error, run_cli

SHORT = {"duration": 0.05}  # 201 samples, 0.25 ms apart
TIMING = ("wall_time", "real_time_factor")


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def csv_text(value):
    """A number as writeRunOutputs writes it (ostream, precision 10); NaN: the empty cell."""
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)):
        return str(value)
    return "" if np.isnan(value) else "%.10g" % value


def without_timing(summary):
    return {k: v for k, v in summary.items() if k not in TIMING}


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    run_cli("simulate", "--set", "duration=0.05", "--out", out)
    return out


@pytest.fixture(scope="module")
def run():
    return biped.simulate(overrides=SHORT)


def test_short_paper_run_is_ok(run):
    assert run.status == "ok" and run.error == ""
    assert run.controller == "iabc" and run.gait == "steady"
    assert run.summary["status"] == "ok"
    assert run.summary["samples"] == 201  # t = 0, 0.25 ms, ..., 0.05 s
    assert run.summary["configuration"]["duration"] == 0.05
    assert len(run.timeseries["time"]) == 201
    assert run.timeseries["time"][0] == 0.0


def test_timeseries_has_the_csv_columns_and_values(run, cli_run):
    header, rows = read_csv(cli_run / "timeseries.csv")
    series = run.timeseries
    assert list(series) == header
    assert [c["name"] for c in run.columns] == header
    with open(cli_run / "timeseries.columns.json") as f:
        assert run.columns == json.load(f)["columns"]
    assert all(len(a) == len(rows) for a in series.values())
    assert series["stance"].dtype.kind == "U" and series["step"].dtype.kind == "i"
    assert series["q3"].dtype == np.float64
    for j in range(9):  # error = q - q_d, to the bit
        np.testing.assert_array_equal(series[f"error{j}"], series[f"q{j}"] - series[f"q_d{j}"])
    # Every cell: the CSV's ten significant digits of our value, so the values agree to 5e-11
    # relative (and the runs are the same run).
    for i, row in enumerate(rows):
        ours = [csv_text(series[name][i].item() if series[name].dtype.kind != "U" else str(series[name][i]))
                for name in header]
        assert ours == row, f"row {i}"
    for name in header:
        if name == "stance":
            continue
        cells = [r[header.index(name)] for r in rows]
        theirs = np.array([float(c) if c else np.nan for c in cells])
        np.testing.assert_allclose(series[name], theirs, rtol=1e-9, atol=1e-300, equal_nan=True, err_msg=name)


def test_summary_is_summary_json(run, cli_run):
    with open(cli_run / "summary.json") as f:
        cli = json.load(f)
    assert without_timing(run.summary) == without_timing(cli)
    assert list(run.summary) == list(cli)
    assert run.configuration == cli["configuration"]
    assert run.summary["wall_time"] > 0


def test_written_outputs_are_the_cli_files(run, cli_run, tmp_path):
    run.write(tmp_path / "written")
    again = biped.simulate(overrides=SHORT, out=str(tmp_path / "out"))
    for directory in (tmp_path / "written", tmp_path / "out"):
        for name in ("timeseries.csv", "timeseries.columns.json"):
            assert (directory / name).read_bytes() == (cli_run / name).read_bytes(), f"{directory}/{name}"
        with open(directory / "summary.json") as f:
            assert without_timing(json.load(f)) == without_timing(run.summary)
    assert without_timing(again.summary) == without_timing(run.summary)


def test_overrides_as_dict_list_and_typed_values_are_the_same_run():
    base = dict(SHORT, mode="single-support", plant="closed-form", **{"controller.K1": [700] * 8})
    as_dict = biped.simulate(overrides=base, controller="backstepping")
    as_text = biped.simulate(overrides=[f"{k}={','.join(map(str, v)) if isinstance(v, list) else v}" for k, v in base.items()],
                             controller="backstepping")
    as_numpy = biped.simulate(overrides=dict(base, **{"controller.K1": np.full(8, 700.0)}), controller="backstepping")
    for other in (as_text, as_numpy):
        assert without_timing(other.summary) == without_timing(as_dict.summary)
    assert as_dict.configuration["controller"]["parameters"]["K1"] == ",".join(["700"] * 8)
    assert as_dict.configuration["mode"] == "single-support"


def test_controller_gait_seed_and_scenario_file_as_in_the_cli(tmp_path):
    out = tmp_path / "cli"
    args = ["--config", os.path.join(SOURCE_DIR, "experiments/scenarios/rabbit_hold.toml"), "--controller", "ctc",
            "--seed", 3, "--set", "duration=0.02"]
    run_cli("simulate", *args, "--out", out)
    run = biped.simulate(os.path.join(SOURCE_DIR, "experiments/scenarios/rabbit_hold.toml"), {"duration": 0.02},
                         controller="ctc", seed=3)
    with open(out / "summary.json") as f:
        assert without_timing(run.summary) == without_timing(json.load(f))
    assert run.configuration["seed"] == 3 and run.controller == "ctc"


@pytest.mark.parametrize("overrides", [
    {"alpha": -1},
    {"alpha": "nan"},
    {"no_such_key": 1},
    {"mode": "flying"},
    {"controller.K9": 1},
    {"controller": "nonesuch"},
    {"gait.steps": 0},
    {"duration": 10000, "sample_period": 1e-6},  # a time series above max_timeseries_bytes
])
def test_override_errors_are_the_cli_messages(overrides):
    args = [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
    message = cli_error("simulate", *args, "--out", "/tmp/biped-python-never-written")
    with pytest.raises(biped.InputError) as caught:
        biped.simulate(overrides=overrides)
    assert str(caught.value) == message
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, biped.Error)


def test_other_input_errors(tmp_path):
    with pytest.raises(biped.InputError, match="not a valid value"):
        biped.simulate(overrides={"alpha": {"x": 1}})
    with pytest.raises(biped.InputError, match="'alpha' is not an assignment; write key=value"):
        biped.simulate(overrides=["alpha"])
    with pytest.raises(biped.InputError, match="nonexistent.toml"):
        biped.simulate(str(tmp_path / "nonexistent.toml"))
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(biped.InputError, match="out: cannot write in"):
        biped.simulate(overrides=SHORT, out=str(blocker / "run"))


def test_check_raises_for_a_stopped_run():
    stopped = biped.simulate(overrides=dict(SHORT, max_wall_time=1e-9))
    assert stopped.status == "wall-time-limit"
    with pytest.raises(biped.RunError, match="^run stopped: ") as caught:
        biped.simulate(overrides=dict(SHORT, max_wall_time=1e-9), check=True)
    assert isinstance(caught.value, RuntimeError)


def test_the_gil_is_released_during_a_run():
    """Another Python thread runs while simulate() does (it could not if the GIL were held)."""
    stamps, stop = [], threading.Event()

    def tick():
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    ticker = threading.Thread(target=tick)
    ticker.start()
    try:
        time.sleep(0.01)
        start = time.perf_counter()
        biped.simulate(overrides={"duration": 0.25})
        end = time.perf_counter()
    finally:
        stop.set()
        ticker.join()
    third = (end - start) / 3
    middle = [s for s in stamps if start + third < s < end - third]
    assert middle, f"no tick in the middle third of a {end - start:.3f} s run"


def test_threads_run_independent_simulations():
    settings = [dict(SHORT, alpha=a, mode="single-support", plant="closed-form") for a in (0.0, 1.0, 2.0)]
    sequential = [biped.simulate(overrides=s).summary for s in settings]
    results = [None] * len(settings)

    def work(i):
        results[i] = biped.simulate(overrides=settings[i]).summary

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(settings))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for ours, theirs in zip(results, sequential):
        assert without_timing(ours) == without_timing(theirs)


def test_plugin_controller_runs_as_in_the_cli(tmp_path):
    plugin = os.environ.get("BIPED_EXAMPLE_PD_PLUGIN")
    if not plugin or not os.path.exists(plugin):
        pytest.skip("BIPED_EXAMPLE_PD_PLUGIN not built")
    assert "pd_limited" in biped.controllers(plugins=[plugin])
    run_cli("simulate", "--plugin", plugin, "--controller", "pd_limited", "--set", "duration=0.02", "--out", tmp_path)
    run = biped.simulate(overrides={"duration": 0.02}, controller="pd_limited", plugins=[plugin])
    assert run.status == "ok"
    with open(tmp_path / "summary.json") as f:
        assert without_timing(run.summary) == without_timing(json.load(f))
    with pytest.raises(biped.PluginError):
        biped.simulate(overrides=SHORT, plugins=[os.path.join(SOURCE_DIR, "README.md")])


def test_a_plugin_that_crashes_while_loading_raises_and_the_interpreter_goes_on():
    plugin = os.environ.get("BIPED_CRASHING_PLUGIN")
    if not plugin or not os.path.exists(plugin):
        pytest.skip("BIPED_CRASHING_PLUGIN not built")
    with pytest.raises(biped.PluginError, match=r"crashed with signal 11 \(SIGSEGV"):
        biped.controllers(plugins=[plugin])
    assert "ctc" in biped.controllers()


def test_scenarios_and_robots_by_name_or_data_path_from_any_directory(tmp_path, monkeypatch):
    """The one rule of docs/experiments.md "Names and paths", as the command line has it."""
    monkeypatch.chdir(tmp_path)  # outside the source tree: nothing of the data here
    settings = {"gait.steps": 1, "plant": "closed-form"}
    by_name = biped.simulate("rabbit_walk", settings)
    by_path = biped.simulate("experiments/scenarios/rabbit_walk.toml", settings)
    assert by_name.status == by_path.status == "ok"
    assert by_name.configuration == by_path.configuration
    assert by_name.configuration["robot"] == "biped/robots/rabbit.toml"
    assert biped.Robot("biped/robots/rabbit.toml").name == biped.Robot("rabbit").name == "rabbit"
    with pytest.raises(biped.InputError, match="did you mean 'rabbit_walk'"):
        biped.simulate("rabbit_wlak", settings)
    with pytest.raises(biped.InputError, match="did you mean 'rabbit'"):
        biped.Robot("rabit")


def test_a_matrix_where_one_list_is_expected_is_a_type_error():
    with pytest.raises(TypeError, match=r"controller.K1: a 2-dimensional array; give one value or a list \(1-D\)"):
        biped.simulate(overrides={"controller.K1": np.ones((2, 4)), "duration": 0.01})
    with pytest.raises(biped.InputError, match="out: the path is empty"):
        biped.simulate(overrides=SHORT, out="")


def test_joint_arrays_are_the_per_joint_columns(run):
    arrays = run.arrays
    samples, n = len(run.timeseries["time"]), 9
    assert list(arrays) == ["q", "q_d", "error", "qdot", "tau", "tau_commanded", "Gamma", "Gamma_hat", "W_norm"]
    for field, matrix in arrays.items():
        assert matrix.shape == (samples, n)
        for j in range(n):
            np.testing.assert_array_equal(matrix[:, j], run.timeseries[f"{field}{j}"])
    assert np.all(np.isnan(arrays["Gamma_hat"][:, 0]))  # joint 0 has no observer: its column is empty


def test_record_format_hdf5_is_read_by_h5py_with_the_arrays_columns(tmp_path):
    h5py = pytest.importorskip("h5py", reason="python3-h5py (scripts/install-deps.sh) reads timeseries.h5")
    run = biped.simulate("rabbit_walk", {"gait.steps": 1, "record_format": "hdf5"}, controller="ctc", out=tmp_path)
    assert run.configuration["record_format"] == "hdf5"
    assert not (tmp_path / "timeseries.csv").exists()
    with h5py.File(tmp_path / "timeseries.h5", "r") as f:
        assert f.attrs["format"] == b"biped timeseries 1" or f.attrs["format"] == "biped timeseries 1"
        names = [c["name"] for c in run.columns]
        assert sorted(f) == sorted(names)
        for column in run.columns:
            name = column["name"]
            data = f[name][:]
            assert f[name].attrs["unit"].decode() in (column["unit"], " ")
            if name == "stance":
                assert [s.decode() for s in data] == list(run.timeseries["stance"])
            else:
                np.testing.assert_array_equal(data, run.timeseries[name])  # full precision, NaN where empty
        assert f["q1"].compression == "gzip" and f["q1"].chunks is not None


def test_ctrl_c_ends_a_long_run_of_a_built_in_controller_with_its_partial_results(tmp_path):
    """SIGINT while the GIL is released for a built-in controller's run: the run ends at its next
    sample (status interrupted, partial results written, as biped simulate), then Python's handler
    raises KeyboardInterrupt. Before, nothing saw the signal until the run's end (issue 23)."""
    import signal
    import threading
    import time

    def interrupt():
        time.sleep(0.2)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        biped.simulate("rabbit_walk", {"gait.steps": 200, "record_every": 100, "plant": "closed-form"},
                       controller="ctc", out=tmp_path)
    assert time.monotonic() - started < 20  # not the whole walk (143 s simulated), however slow the build
    with open(tmp_path / "summary.json") as f:
        summary = json.load(f)
    assert summary["status"] == "interrupted"
    assert summary["error"].startswith("interrupted by SIGINT at t = ")
    assert summary["end_time"] < 100
