"""The Python module `radarcal` (tools/python/) against the command line: the
same flight gives the same calibration, options mean what the flags mean, bad
input raises with the CLI's `path:line: reason`, results are NumPy arrays and
pandas tables, solves release the GIL, and threads change nothing.

Run by CTest (/usr/bin/python3 -m pytest) with PYTHONPATH holding build/python
and RADARCAL_BINARY the CLI of the same build.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pandas as pd
import pytest

import radarcal
import same_calibration

CLI = os.environ["RADARCAL_BINARY"]
SOURCE = os.environ["RADARCAL_SOURCE_DIR"]
SHORT = os.path.join(SOURCE, "problems", "stress_short_90s.json")


def run_cli(*args):
    return subprocess.run([CLI, *args], check=True, capture_output=True,
                          text=True)


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """A short simulated flight written by the CLI: its folder."""
    folder = tmp_path_factory.mktemp("flight")
    run_cli("simulate", f"--problem={SHORT}", "--seed=3",
            f"--output_dir={folder}")
    return folder


def read(folder):
    return radarcal.read_flight(str(folder / "network.json"),
                                str(folder / "measurements.csv"))


def cli_calibration(folder, out, *flags):
    subprocess.run([CLI, "calibrate", f"--network={folder}/network.json",
                    f"--measurements={folder}/measurements.csv",
                    f"--output_dir={out}", *flags], check=True,
                   capture_output=True)
    return (out / "calibration.json").read_text()


def test_module_and_cli_give_identical_calibrations(logged, tmp_path):
    expected = cli_calibration(logged, tmp_path / "cli", "--estimator=both")
    results = radarcal.calibrate(read(logged), "both")
    assert [r.estimator for r in results] == ["batch", "epoch_average"]
    assert all(r.converged for r in results)
    assert same_calibration.same(radarcal.calibration_json(results),
                                 expected) is None
    table = json.loads(expected)["results"][0]["radars"]
    np.testing.assert_array_equal(
        results[0].corrections_deg,
        [r["azimuth_correction_deg"] for r in table])


def test_keyword_options_are_the_flags(logged, tmp_path):
    expected = cli_calibration(logged, tmp_path / "cli", "--loss=huber",
                               "--loss_scale=2.5", "--knot_interval_s=2")
    result = radarcal.calibrate(read(logged), loss="huber", loss_scale=2.5,
                                knot_interval_s=2)
    assert same_calibration.same(result.to_json(), expected) is None
    default = radarcal.calibrate(read(logged))
    assert not np.array_equal(default.corrections_deg, result.corrections_deg)


def test_option_defaults_are_the_cli_defaults():
    defaults = radarcal.option_defaults()
    help_text = run_cli("help", "calibrate").stdout
    assert defaults["loss"] == "mixture" and defaults["loss_scale"] == "3"
    for name in ("loss", "loss_scale", "knot_interval_s", "max_gap_s"):
        assert f"--{name}" in help_text
        line = next(l for l in help_text.splitlines() if f"--{name}" in l)
        assert defaults[name] in line, (name, line)


def test_bad_options_raise():
    flight = radarcal.simulate(SHORT, 1).flight
    with pytest.raises(TypeError, match="unknown option 'los'"):
        radarcal.calibrate(flight, los="huber")
    with pytest.raises(radarcal.InputError, match="loss"):
        radarcal.calibrate(flight, loss="nonsense")
    with pytest.raises(ValueError, match="estimator must be"):
        radarcal.calibrate(flight, "kalman")
    # A value each option parses but the options' check refuses: the message
    # carries the check's reason, not an empty one.
    with pytest.raises(radarcal.InputError,
                       match="batch options: loss_scale must be > 0"):
        radarcal.calibrate(flight, loss_scale=-1)


def test_bad_input_raises_with_the_cli_message(logged, tmp_path):
    bad = tmp_path / "measurements.csv"
    lines = (logged / "measurements.csv").read_text().splitlines()
    lines[5] = lines[5].replace(",", ",x", 1)
    bad.write_text("\n".join(lines) + "\n")
    cli = subprocess.run([CLI, "calibrate", f"--network={logged}/network.json",
                          f"--measurements={bad}",
                          f"--output_dir={tmp_path}/out"],
                         capture_output=True, text=True)
    assert cli.returncode == 2
    with pytest.raises(radarcal.InputError) as error:
        radarcal.read_flight(str(logged / "network.json"), str(bad))
    message = str(error.value)
    assert message.startswith(f"{bad}:6: "), message
    assert message == cli.stderr.strip()
    assert isinstance(error.value, ValueError)


def test_results_are_numpy_arrays_and_pandas_tables(logged):
    flight = read(logged)
    result = radarcal.calibrate(flight)
    residuals = result.residuals()
    assert isinstance(residuals["azimuth_residual_deg"], np.ndarray)
    assert residuals["azimuth_residual_deg"].dtype == np.float64
    assert len(residuals["time_s"]) == len(flight)
    assert residuals["outlier"].dtype == np.bool_
    trajectory = result.trajectory()
    assert trajectory["east_m"].shape == trajectory["time_s"].shape
    assert np.all(np.diff(trajectory["time_s"]) > 0)
    table = result.to_pandas()
    assert isinstance(table, pd.DataFrame)
    assert list(table["radar_id"]) == flight.radar_ids
    assert result.residuals_to_pandas().shape[0] == len(flight)
    assert flight.radar_positions_enu_m.shape == (len(flight.radar_ids), 3)
    measurements = flight.to_pandas()
    assert list(measurements.columns[:4]) == [
        "time_s", "radar_id", "range_m", "azimuth_deg"]


def test_simulate_matches_the_cli(logged):
    simulation = radarcal.simulate(SHORT, 3)
    cli = pd.read_csv(logged / "measurements.csv", comment="#")
    ours = simulation.flight.to_pandas()
    assert len(ours) == len(cli)
    np.testing.assert_allclose(ours["range_m"], cli["range_m"], atol=5e-4)
    truth = json.loads((logged / "truth.json").read_text())["radars"]
    np.testing.assert_allclose(simulation.truth()["azimuth_bias_deg"],
                               [r["azimuth_bias_deg"] for r in truth],
                               atol=1e-9)


def test_crlb_matches_the_cli(tmp_path):
    run_cli("crlb", f"--problem={SHORT}", "--seed=3",
            f"--output_dir={tmp_path}")
    cli = json.loads((tmp_path / "crlb.json").read_text())
    ours = radarcal.crlb(radarcal.simulate(SHORT, 3))
    expected = [r["crlb_deg"] for r in cli["radars"]]
    np.testing.assert_allclose(ours["crlb_deg"], expected, rtol=1e-6)


def test_threads_give_the_sequential_results():
    flights = [radarcal.simulate(SHORT, seed).flight for seed in range(1, 5)]
    sequential = [radarcal.calibrate(f).to_json() for f in flights]
    parallel = [None] * len(flights)

    def work(i):
        parallel[i] = radarcal.calibrate(flights[i]).to_json()

    threads = [threading.Thread(target=work, args=(i,))
               for i in range(len(flights))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(sequential, parallel):
        assert same_calibration.same(a, b) is None


def test_a_solve_releases_the_gil():
    flight = radarcal.simulate("paper_4radar", 2).flight
    options = {"knot_interval_s": 0.25}  # a longer solve: ~0.1 s here
    start = time.perf_counter()
    radarcal.calibrate(flight, **options)
    solve_s = time.perf_counter() - start
    # While solves run in another thread, this one keeps the interpreter: with
    # the GIL held, its longest pause would be a whole solve.
    worker = threading.Thread(
        target=lambda: [radarcal.calibrate(flight, **options) for _ in range(3)])
    ticks = [time.perf_counter()]
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    longest_pause_s = max(np.diff(ticks))
    assert solve_s > 0.03, solve_s
    assert longest_pause_s < 0.5 * solve_s, (longest_pause_s, solve_s)


def test_small_study_matches_the_cli(tmp_path):
    run_cli("study", f"--problem={SOURCE}/problems/paper_3radar.json",
            "--runs=2",
            "--seed=5", "--threads=1", "--progress=none",
            f"--output_dir={tmp_path}")
    one = radarcal.study("paper_3radar", runs=2, seed=5, threads=1)
    two = radarcal.study("paper_3radar", runs=2, seed=5, threads=2)
    cli = pd.read_csv(tmp_path / "runs.csv")
    pd.testing.assert_frame_equal(one.to_pandas(), cli)
    pd.testing.assert_frame_equal(two.to_pandas(), cli)
    summary = one.summary()
    assert summary["paper"], "no paper numbers for paper_3radar"
    assert summary == json.loads((tmp_path / "summary.json").read_text())


def test_small_study_takes_the_solver_as_the_cli_does(tmp_path):
    # The two solvers differ in the last bits, so each summary must match
    # the CLI's with the same solver exactly.
    run_cli("study", f"--problem={SOURCE}/problems/paper_3radar.json",
            "--runs=2", "--seed=5", "--threads=1", "--progress=none",
            "--solver=ceres", f"--output_dir={tmp_path}")
    ceres = radarcal.study("paper_3radar", runs=2, seed=5, solver="ceres")
    assert ceres.summary() == json.loads(
        (tmp_path / "summary.json").read_text())
    banded = radarcal.study("paper_3radar", runs=2, seed=5)
    assert banded.summary() != ceres.summary()


def test_data_dir_is_the_build_trees_share():
    here = radarcal.data_dir()
    assert os.path.isfile(os.path.join(here, "problems", "paper_4radar.json"))
    with pytest.raises(radarcal.InputError, match="not a radarcal data folder"):
        radarcal.data_dir("/nonexistent")


def test_the_readme_example_runs(tmp_path):
    subprocess.run(["/usr/bin/python3",
                    os.path.join(SOURCE, "tests", "readme_examples.py"),
                    os.path.join(SOURCE, "README.md"), str(tmp_path),
                    "python/example.py"], check=True)
    done = subprocess.run(["/usr/bin/python3", str(tmp_path / "python" /
                                                   "example.py")],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "azimuth_correction_deg" in done.stdout
