"""The command line's batch work from Python: run_sweep writes the rows `biped sweep` writes and
resumes, reproduce writes the reproduction `biped reproduce` writes, Run.animate and animate write
the animation and positions `biped simulate --animate` and `biped animate` write."""
import json

import pytest

import biped
from conftest import run_cli

TIMING = ("wall_time", "real_time_factor")


def rows_without_timing(directory):
    rows = sorted((json.loads(line) for line in (directory / "results.jsonl").read_text().splitlines()),
                  key=lambda row: row["index"])
    for row in rows:
        row.pop("wall_time", None)
        for key in TIMING:
            (row.get("metrics") or {}).pop(key, None)
    return rows


def test_run_sweep_writes_the_clis_rows_and_resumes(tmp_path):
    done = biped.run_sweep("throughput", tmp_path / "py", jobs=2)
    assert done == {"runs": 24, "selected": 24, "skipped": 0, "finished": 24, "failed": 0, "interrupted": False}
    run_cli("sweep", "throughput", "--out", tmp_path / "cli", "--quiet")
    assert rows_without_timing(tmp_path / "py") == rows_without_timing(tmp_path / "cli")
    again = biped.run_sweep("throughput", tmp_path / "py")
    assert again["skipped"] == 24 and again["finished"] == 0
    shard = biped.run_sweep("throughput", tmp_path / "shard", shard="2/3")
    assert shard["selected"] == 8 and len(biped.read_sweep(tmp_path / "shard")) == 8


def test_run_sweep_bad_arguments_are_named(tmp_path):
    with pytest.raises(biped.InputError, match="did you mean 'throughput'"):
        biped.run_sweep("throughputt", tmp_path)
    with pytest.raises(biped.InputError, match="shard"):
        biped.run_sweep("throughput", tmp_path, shard="4/3")
    with pytest.raises(biped.InputError, match="jobs = 0"):
        biped.run_sweep("throughput", tmp_path, jobs=0)


def test_reproduce_writes_the_clis_reproduction(tmp_path):
    short = {"duration": 0.05}
    biped.reproduce(tmp_path / "py", overrides=short, controllers=["ctc"], dpi=30, progress=False)
    run_cli("reproduce", "--out", tmp_path / "cli", "--set", "duration=0.05", "--controllers", "ctc", "--dpi", "30")
    for directory in ("py", "cli"):
        assert (tmp_path / directory / "report.md").is_file()
        assert (tmp_path / directory / "figures").is_dir()

    def summary(directory):
        s = json.loads((tmp_path / directory / "ctc" / "summary.json").read_text())
        return {k: v for k, v in s.items() if k not in TIMING}

    assert summary("py") == summary("cli")
    with pytest.raises(biped.InputError, match="dpi"):
        biped.reproduce(tmp_path / "bad", dpi=5)


def test_a_run_animates_as_the_cli_animates_it(tmp_path):
    run = biped.simulate("rabbit_walk", {"gait.steps": 2}, controller="ctc", out=tmp_path / "run")
    run.animate(tmp_path / "walk.html")
    page = (tmp_path / "walk.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "ctc: gait hzd, status ok" in page
    biped.animate(tmp_path / "run", positions=tmp_path / "py.csv")
    run_cli("animate", tmp_path / "run", "--positions", tmp_path / "cli.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    with pytest.raises(biped.InputError, match="unknown extension '.svg'"):
        run.animate(tmp_path / "walk.svg")
    with pytest.raises(biped.InputError, match="fps"):
        run.animate(tmp_path / "walk.html", fps=-1)
