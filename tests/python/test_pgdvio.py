"""The pgdvio Python module: numpy in, numpy out, and the same numbers as the command line."""
import json
import subprocess
import sys

import numpy as np
import pytest

import pgdvio
from conftest import SOURCE_DIR, pgdvio_cli

OFFICE = str(SOURCE_DIR / "scenes/office.yaml")
CONFIG = str(SOURCE_DIR / "config/sim.yaml")


def feed(odo, events):
    poses = [np.empty((0, 8))]
    for ev in events:
        if ev[0] == "imu":
            poses.append(odo.add_imu(ev[1]))
        else:
            poses.append(odo.add_frame(ev[1], ev[2], ev[3]))
    return np.vstack(poses)


def test_version_and_calibration():
    assert pgdvio.__version__.count(".") == 2
    c = pgdvio.Calibration()
    c.intrinsics = [500, 501, 319.5, 239.5]
    c.R_ItoC = np.diag([1.0, -1.0, -1.0])
    c.time_offset = 0.004
    assert c.intrinsics == [500, 501, 319.5, 239.5]
    assert np.array_equal(c.R_ItoC, np.diag([1.0, -1.0, -1.0]))
    assert c.time_offset == pytest.approx(0.004)
    with pytest.raises(ValueError):
        c.distortion_model = "no_such_model"


def test_simulation_fed_frame_by_frame_tracks_the_truth():
    sim = pgdvio.Simulation(OFFICE, duration=6, width=320, height=240)
    odo = pgdvio.Odometry(sim.calibration, mode="planes")
    kinds = {"imu": 0, "frame": 0}
    events = []
    for ev in sim:
        kinds[ev[0]] += 1
        if ev[0] == "frame":
            assert ev[2].shape == (240, 320, 3) and ev[2].dtype == np.uint8
            assert ev[3].shape == (240, 320) and ev[3].dtype == np.float32
        events.append(ev)
    assert kinds["frame"] == len(sim) and kinds["imu"] > 5 * kinds["frame"]
    poses = feed(odo, events)
    assert poses.shape[1] == 8 and len(poses) > 150
    assert np.all(np.diff(poses[:, 0]) > 0)
    assert np.allclose(np.linalg.norm(poses[:, 4:], axis=1), 1.0)
    ate = pgdvio.evaluate(sim.ground_truth(), poses)
    assert ate["pairs"] == len(poses)
    assert ate["rmse"] < 0.05 and ate["rmse"] < 0.1 * ate["standing_still"]["rmse"]
    assert odo.initialized and odo.init_status == ""
    assert odo.health()["visual_update_share"] > 0.9
    planes = odo.plane_map()
    assert planes and all(abs(np.linalg.norm(p["n"]) - 1) < 1e-9 for p in planes)
    assert planes[0]["outline"].shape[1] == 3
    state = odo.latest_imu_state()
    assert state is not None and state["t"] >= poses[-1, 0]


def test_numpy_feeding_matches_run_dataset_and_the_cli(office_folder, tmp_path):
    ds = pgdvio.Dataset(str(office_folder), CONFIG, "points")
    assert ds.kind == "CID-SIMS folder" and ds.ground_truth_frame == "camera" and ds.mode == "points"
    fed = feed(pgdvio.Odometry(ds.calibration, mode="points", config_yaml=open(CONFIG).read()), ds)
    run = pgdvio.run_dataset(str(office_folder), CONFIG, "points")
    assert run["initialized"] and run["frame"] == "camera"
    assert np.array_equal(fed, run["poses"])
    pgdvio_cli("run", "--dataset", office_folder, "--config", CONFIG, "--mode", "points", "--quiet",
               "--out", tmp_path / "run")
    cli = pgdvio.read_trajectory(str(tmp_path / "run/trajectory.tum"))
    assert cli.shape == run["poses"].shape
    assert np.array_equal(cli[:, :4], run["poses"][:, :4])
    # The reader normalizes the quaternion once more: equal to the last bits.
    assert np.abs(cli[:, 4:] - run["poses"][:, 4:]).max() < 1e-15
    assert run["stats"]["frames_processed"] == len(cli)
    # The summary is summary.json's record, apart from the machine's timings and the input checks.
    summary = json.loads((tmp_path / "run/summary.json").read_text())
    for key in ("frames", "frames_processed", "poses", "landmarks", "observations", "warnings",
                "calibration_estimate", "mode", "data_duration_s"):
        assert run["summary"][key] == summary[key], key
    assert run["summary"]["health"]["visual_update_share"] == summary["health"]["visual_update_share"]


def test_evaluate_gives_the_numbers_of_pgdvio_eval(office_folder, tmp_path):
    run = pgdvio.run_dataset(str(office_folder), CONFIG, "points")
    est = tmp_path / "est.tum"
    pgdvio.write_trajectory(str(est), run["poses"])
    gt = run["ground_truth_file"]
    for align in ("se3", "sim3", "origin"):
        ours = pgdvio.evaluate(gt, str(est), align=align, rpe_delta=3)
        cli = json.loads(pgdvio_cli("eval", "--json", "--gt", gt, "--est", est, "--align", align,
                                    "--rpe-delta", 3).stdout)
        for key in ("rmse", "mean", "median", "max", "min", "std", "sse", "pairs", "evaluated", "scale"):
            assert ours[key] == cli[key], key
        for key in ("rotation_deg", "standing_still"):
            assert ours[key]["rmse"] == cli[key]["rmse"], key
        assert ours["rpe"]["translation"]["rmse"] == cli["rpe"]["translation"]["rmse"]
        assert np.array_equal(ours["alignment"]["rotation"], np.array(cli["alignment"]["rotation"]))
    # Arrays give what the files give.
    arrays = pgdvio.evaluate(pgdvio.read_trajectory(gt), run["poses"])
    assert arrays["rmse"] == pgdvio.evaluate(gt, str(est))["rmse"]


def test_bad_input_raises(office_folder, tmp_path):
    sim = pgdvio.Simulation(OFFICE, duration=1, width=320, height=240)
    odo = pgdvio.Odometry(sim.calibration)
    with pytest.raises(ValueError):
        odo.add_imu(np.zeros(6))
    with pytest.raises(ValueError):
        odo.add_frame(0.0, np.zeros((240, 320, 3), np.float32), np.zeros((240, 320), np.float32))
    with pytest.raises(ValueError):
        odo.add_frame(0.0, np.zeros((240, 320, 3), np.uint8), np.zeros((240, 320), np.float64))
    with pytest.raises(pgdvio.InputError, match="colour is 10x10"):
        odo.add_frame(0.0, np.zeros((10, 10, 3), np.uint8), np.zeros((10, 10), np.float32))
    with pytest.raises(pgdvio.InputError, match="bogus"):
        pgdvio.Odometry(sim.calibration, mode="bogus")
    with pytest.raises(pgdvio.InputError, match="estimator.no_such_key"):
        pgdvio.Odometry(sim.calibration, config_yaml="estimator:\n  no_such_key: 1\n")
    with pytest.raises(pgdvio.InputError, match="estimator.tracker.klt_window: must be at least 3"):
        pgdvio.Odometry(sim.calibration, config_yaml="estimator:\n  tracker:\n    klt_window: 1\n")
    with pytest.raises(pgdvio.InputError):
        pgdvio.Dataset(str(tmp_path / "missing"))
    bad = tmp_path / "bad.tum"
    bad.write_text("0 1 2 3\n")
    with pytest.raises(pgdvio.InputError, match="bad.tum:1"):
        pgdvio.read_trajectory(str(bad))
    assert odo.stats()["frames"] == 0


def test_readme_example_runs():
    out = subprocess.run([sys.executable, str(SOURCE_DIR / "examples/feed_simulation.py"), OFFICE, "4"],
                         check=True, capture_output=True, text=True).stdout
    assert "ATE RMSE" in out
