"""VINS on the simulated 350 m route (configs/sim/route_350m.yaml, default seed) with the simulated
foot IMU (issue 5).

What is asserted, and why:
  * the heading-free end error -- the estimate's increments rotated by the filter's own attitude
    yaw error against the truth (so a pure heading drift drops out) -- is at most 0.5 % of the
    distance. This is the part the filter and the detector are responsible for (stride length,
    missed or false stances, lever-arm ZUPT, tilt); route seeds 1-6 and the default give 0.2-0.6 %.
  * the end error as the issue measures it is at most 1 % (the issue's target), with the
    shipped config's torso heading (heading_source: torso; measured on this seed 0.51 %
    uncalibrated, 0.18 % calibrated; route seeds default and 1-20, calibrated: 0.09-0.85 %).
The foot's own heading is not asserted: it drifts with the ICM-20948's datasheet gyro
scale-factor, cross-axis and bias errors (drawn per seed by the simulator) through the calf's
1-2 rad strides, so its raw end error passes or fails 1 % by the draw of the seed (calibrated:
19 of 21 seeds). With the foot IMU calibrated (vins_calibrate_imu on the route's calibration
recording) the heading-free error must stay within 0.5 % too, and the end error within 1 %.
The metrics say which heading was used and how many foot-sample gaps were bridged.
Skips when vins_simulate is not built."""
import json
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

BUILD = os.environ.get("VINS_BUILD_DIR", "build")
SRC = os.environ.get("VINS_SOURCE_DIR", ".")


def rot_wxyz(q):
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def heading_free_end_error(h5_path, tum_path):
    """End error [m] after rotating each estimated step by the yaw of R_true R_est^T."""
    with h5py.File(h5_path, "r") as f:
        t = f["foot/t"][:]
        tr = f["truth"]
        tau = tr["tau"][:]
        a = 1.0 + tr.attrs["foot_clock_drift_ppm"] * 1e-6
        tt = (t - tr.attrs["foot_clock_offset_s"]) / a
        p_true = np.stack([np.interp(tt, tau, tr["p_w_foot"][:, i]) for i in range(3)], 1)
        q_true = tr["q_w_foot"][:][np.clip(np.searchsorted(tau, tt), 0, len(tau) - 1)]
    est = np.loadtxt(tum_path)
    assert est.shape[0] == len(t), (est.shape, len(t))
    q_est = est[:, [7, 4, 5, 6]]  # TUM: qx qy qz qw -> w x y z
    r_err = rot_wxyz(q_true) @ np.transpose(rot_wxyz(q_est), (0, 2, 1))
    yaw = np.arctan2(r_err[:, 1, 0], r_err[:, 0, 0])
    d = np.diff(est[:, 1:3], axis=0)
    c, s = np.cos(yaw[1:]), np.sin(yaw[1:])
    steps = np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], 1)
    end = steps.sum(0) - (p_true[-1, :2] - p_true[0, :2])
    return float(np.linalg.norm(end)), math.degrees(yaw[-1] - yaw[0])


def main():
    sim = os.path.join(BUILD, "bin", "vins_simulate")
    zupt = os.path.join(BUILD, "bin", "vins_zupt")
    if not (os.path.exists(sim) and os.path.exists(zupt)):
        print("skip: vins_simulate or vins_zupt not built")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        r = subprocess.run([sim, "--scenario", os.path.join(SRC, "configs/sim/route_350m.yaml"), "--out", tmp],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        m = os.path.join(tmp, "m.json")
        h5 = os.path.join(tmp, "route_350m.h5")
        tum = os.path.join(tmp, "r.tum")
        r = subprocess.run([zupt, "--input", h5, "--config", os.path.join(SRC, "configs/vins_sim_go1.yaml"),
                            "--out", tum, "--metrics", m], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        j = json.load(open(m))
        free_m, drift_deg = heading_free_end_error(h5, tum)
        free_pct = 100.0 * free_m / j["distance_m"]
        print("distance %.1f m, end error %.2f m = %.2f %% (issue target 1 %%); heading drift %.1f deg; "
              "heading-free end error %.2f m = %.2f %%"
              % (j["distance_m"], j["end_error_m"], j["end_error_pct"], drift_deg, free_m, free_pct))
        assert j["distance_m"] > 350, j["distance_m"]
        assert free_pct <= 0.5, free_pct
        assert j["end_error_pct"] <= 1.0, j["end_error_pct"]
        assert j["heading"] == "torso", j["heading"]
        assert j["gaps"]["bridged"] > 0, j["gaps"]  # the simulated foot clock drops bursts
        # The foot IMU unit's calibration recording, calibrated and applied: the filter's own
        # part stays as good (what it removes is heading, which this seed's bias drift masks).
        cal_bin = os.path.join(BUILD, "bin", "vins_calibrate_imu")
        cal_h5 = os.path.join(tmp, "route_350m_imu_calibration.h5")
        assert os.path.exists(cal_h5), "route_350m.yaml has imu_calibration: the recording must be written"
        cal = os.path.join(tmp, "foot_cal.yaml")
        r = subprocess.run([cal_bin, "--input", cal_h5, "--sensor", "foot", "--out", cal], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        # A walk is no calibration recording: too few rests, a clear error, exit 2, no output.
        bad = os.path.join(tmp, "bad_cal.yaml")
        r = subprocess.run([cal_bin, "--input", h5, "--sensor", "foot", "--out", bad], capture_output=True, text=True)
        assert r.returncode == 2 and "rests" in r.stderr and not os.path.exists(bad), (r.returncode, r.stderr)
        tum_c, m_c = os.path.join(tmp, "rc.tum"), os.path.join(tmp, "mc.json")
        r = subprocess.run([zupt, "--input", h5, "--config", os.path.join(SRC, "configs/vins_sim_go1.yaml"),
                            "--imu-calibration", cal, "--out", tum_c, "--metrics", m_c], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        jc = json.load(open(m_c))
        assert jc["imu_calibration"] == cal
        free_c, drift_c = heading_free_end_error(h5, tum_c)
        print("calibrated: end error %.2f %%, heading drift %.1f deg, heading-free %.2f %%"
              % (jc["end_error_pct"], drift_c, 100.0 * free_c / jc["distance_m"]))
        assert 100.0 * free_c / jc["distance_m"] <= 0.5
        assert jc["end_error_pct"] <= 1.0, jc["end_error_pct"]
        # The virtual foot is not a sensor that can be calibrated: a clear error, exit 2.
        r = subprocess.run([zupt, "--input", h5, "--config", os.path.join(SRC, "configs/vins_sim_go1.yaml"),
                            "--virtual-imu", "--models", tmp, "--imu-calibration", cal, "--out", tum_c],
                           capture_output=True, text=True)
        assert r.returncode == 2 and "imu-calibration" in r.stderr, (r.returncode, r.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
