"""tools/report/vins_report.py on a tiny fake pipeline output: every figure of issue 7's report is
written as a PNG, the tables carry the measured numbers, a pass/fail cell flips when a measured
number crosses its bar, missing parts become 'missing' lines (never a crash, never a figure), and
the PCD reader reads ASCII and binary alike. Needs only /usr/bin/python3 (matplotlib, numpy, h5py)."""
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

SRC = os.environ.get("VINS_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
REPORT = os.path.join(SRC, "tools", "report", "vins_report.py")
sys.path.insert(0, os.path.join(SRC, "tools", "report"))
import report_io  # noqa: E402

GAITS = ["walk", "run", "uphill", "downhill"]


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def tum(path, t, xyz):
    lines = ["# t x y z qx qy qz qw"] + [f"{a:.3f} {p[0]:.4f} {p[1]:.4f} {p[2]:.4f} 0 0 0 1" for a, p in zip(t, xyz)]
    write(path, "\n".join(lines) + "\n")


def pcd_ascii(path, pts):
    head = (f"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {len(pts)}\n"
            f"HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\nDATA ascii\n")
    write(path, head + "".join(f"{p[0]:.4f} {p[1]:.4f} {p[2]:.4f}\n" for p in pts))


def pcd_binary(path, pts):
    head = (f"# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {len(pts)}\n"
            f"HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\nDATA binary\n")
    with open(path, "wb") as f:
        f.write(head.encode())
        f.write(np.asarray(pts, dtype="<f4").tobytes())


def fake_recording(path):
    """4 gaits x 2 s at 50 Hz; foot clock = torso clock + 0.1 s (true map in /truth attrs)."""
    import h5py
    t = np.arange(0, 8, 0.02)
    g = (t // 2).astype(np.int32)
    with h5py.File(path, "w") as h:
        h.attrs["format"] = "vins_recording"
        h["torso/t"] = t
        h["torso/acc"] = np.zeros((len(t), 3)) + [0, 0, 9.8]
        h["torso/gyro"] = np.zeros((len(t), 3))
        h["foot/t"] = t - 0.1  # t_torso = t_foot + 0.1
        h["foot/acc"] = np.stack([np.sin(2 * np.pi * t), np.cos(2 * np.pi * t), 9.8 + 0 * t], axis=1)
        h["foot/gyro"] = np.stack([0.1 * np.sin(3 * t), 0 * t, 0 * t], axis=1)
        h["gait_events/t"] = np.array([0.0, 2.0, 4.0, 6.0])
        h.create_dataset("gait_events/gait", data=np.array(GAITS, dtype=object), dtype=h5py.string_dtype())
        tr = h.create_group("truth")
        tr["tau"] = t
        tr["gait"] = g
        tr.attrs["torso_clock_offset_s"] = 0.0
        tr.attrs["torso_clock_drift_ppm"] = 0.0
        tr.attrs["foot_to_torso_offset_s"] = 0.1
        tr.attrs["foot_to_torso_drift_ppm"] = 0.0
    # Virtual foot = the real one on the torso clock (foot sample i lands on torso time t[i]), plus
    # 0.5 m/s^2 on acc x: a wrong clock map would add a phase error to the RMSE.
    lines = ["t,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z"]
    for a in t:
        lines.append(f"{a:.3f},{np.sin(2 * np.pi * a) + 0.5:.6f},{np.cos(2 * np.pi * a):.6f},9.8,"
                     f"{0.1 * np.sin(3 * a):.6f},0,0")
    return "\n".join(lines) + "\n", t, g


def fake_run(root, corridor_vins_rel=4.0):
    t = np.arange(0, 20.0, 0.5)
    truth = np.stack([t, 0 * t, 0 * t], axis=1)  # 1 m/s along x
    for scene in ("corridor", "court", "campus"):
        for k, mode in enumerate(("lins", "lins_vins", "lins_foot")):
            d = os.path.join(root, "runs", scene, mode)
            tum(os.path.join(d, "truth.tum"), t, truth)
            # The campus's runs stay within centimetres (its top view then gets the magnified panel).
            drift = 0.002 if scene == "campus" else 0.02
            tum(os.path.join(d, "trajectory.tum"), t, truth + np.outer(drift * (3 - k) * t, [0, 1, 0]))
            pts = [[x, y, z] for x in np.arange(0, 20, 2.0) for y in (-1.2, 1.2) for z in (0.0, 1.5)]
            (pcd_binary if mode == "lins_vins" else pcd_ascii)(os.path.join(d, "map.pcd"), pts)
            if mode == "lins_vins":  # vins_eval --map-errors: x,y,z,d_m per evaluated point
                write(os.path.join(d, "map_errors.csv"), "x,y,z,d_m\n" +
                      "".join(f"{p[0]},{p[1]},{p[2]},{0.01 * (1 + i % 7)}\n" for i, p in enumerate(pts)))
            write(os.path.join(d, "scans.csv"),
                  "t,ms,eig_F0,eig_F1,eig_F2,degenerate,status,vins_active\n" +
                  "".join(f"{a:.2f},5.0,{10 + a:.1f},200,300,{int(a < 10)},tracking,{int(a < 10)}\n" for a in t))
            write(os.path.join(d, "slam.json"), json.dumps(
                {"status": "tracking", "scans": len(t), "scans_in_sequence": len(t), "scan_ms_mean": 5.0,
                 "fusion": {"virtual_imu_ms_per_scan": 0.3, "vins_ms_per_scan": 0.01}}))
            ev = {"relative_error_pct": [30.0, corridor_vins_rel, 2.0][k] if scene == "corridor" else 10.0 - 3 * k,
                  "ate_rmse_m": [4.0, 1.5, 1.0][k], "mean_position_error_m": [1.0, 0.5, 0.4][k],
                  "map_rmse_m": [0.08, 0.04, 0.03][k]}
            write(os.path.join(d, "eval.json"), json.dumps(ev))
    write(os.path.join(root, "metrics", "classifier.json"), json.dumps(
        {"classes": GAITS, "confusion": [[9, 1, 0, 0], [0, 10, 0, 0], [0, 0, 10, 0], [0, 0, 1, 9]],
         "test_accuracy": 0.95, "n_test": 40}))
    os.makedirs(os.path.join(root, "sessions"))
    foot_csv, tt, g = fake_recording(os.path.join(root, "sessions", "fake.h5"))
    v = os.path.join(root, "virtual_imu", "sessions")
    write(os.path.join(v, "fake.foot.csv"), foot_csv)
    cls = g.copy()
    cls[(tt > 2.0) & (tt < 2.5)] = 0  # classifier late by half a second at the walk -> run switch
    gaits_csv = "t,gait,p_walk,p_run,p_uphill,p_downhill\n" + "".join(
        f"{a:.3f},{GAITS[c]},0.25,0.25,0.25,0.25\n" for a, c in zip(tt[::5], cls[::5]))
    write(os.path.join(v, "fake.gaits.csv"), gaits_csv)
    # The corridor run's own timeline (vins_slam --mode lins+vins writes gaits.csv), on the same fake recording.
    os.makedirs(os.path.join(root, "scenes", "corridor"))
    fake_recording(os.path.join(root, "scenes", "corridor", "corridor.h5"))
    write(os.path.join(root, "runs", "corridor", "lins_vins", "gaits.csv"), gaits_csv)
    # The campus's: VINS never switched on, so the on-demand classifier never ran (header only).
    write(os.path.join(root, "runs", "campus", "lins_vins", "gaits.csv"), "t,gait,p_walk,p_run,p_uphill,p_downhill\n")


def run_report(run, out, *extra):
    r = subprocess.run(["/usr/bin/python3", REPORT, "--run", run, "--out", out, "--dpi", "40", *extra],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return open(os.path.join(out, "index.html")).read(), json.load(open(os.path.join(out, "bars.json")))


def verdict(html_text, bar_id):
    m = re.search(rf'id="bar-{bar_id}">(\w+/?\w*)<', html_text)
    assert m, f"no cell for bar {bar_id}"
    return m.group(1)


def check_readers(tmp):
    pts = np.array([[1.5, -2.25, 0.125], [3.0, 4.0, 5.0], [-1.0, 0.0, 2.5]])
    pcd_ascii(os.path.join(tmp, "a.pcd"), pts)
    pcd_binary(os.path.join(tmp, "b.pcd"), pts)
    a, why_a = report_io.read_pcd(os.path.join(tmp, "a.pcd"))
    b, why_b = report_io.read_pcd(os.path.join(tmp, "b.pcd"))
    assert a is not None and b is not None, (why_a, why_b)
    assert np.allclose(a, pts) and np.allclose(b, pts), (a, b)
    with open(os.path.join(tmp, "b.pcd"), "rb") as f:
        raw = f.read()
    with open(os.path.join(tmp, "c.pcd"), "wb") as f:
        f.write(raw[:-4])  # truncated binary
    c, why_c = report_io.read_pcd(os.path.join(tmp, "c.pcd"))
    assert c is None and "truncated" in why_c, why_c
    # Error over distance: estimate 1 m to the side of a straight truth, poses between truth samples.
    truth = np.array([[0, 0, 0, 0, 0, 0, 0, 1], [10, 10, 0, 0, 0, 0, 0, 1]], dtype=float)
    est = np.array([[t, t, 1.0, 5.0, 0, 0, 0, 1] for t in (0.0, 2.5, 5.0, 12.0)])  # z ignored, t=12 outside
    d, e = report_io.error_over_distance(est, truth)
    assert np.allclose(d, [0, 2.5, 5.0]) and np.allclose(e, 1.0), (d, e)


def check_error_magnification():
    """The top view's second panel: errors drawn at ~4 % of the extent, in 1-2-5 steps, only when small."""
    import vins_report
    assert vins_report.error_magnification(120.0, 0.3) == 10    # 16 -> 10
    assert vins_report.error_magnification(120.0, 0.02) == 200  # 240 -> 200
    assert vins_report.error_magnification(120.0, 0.9) == 5     # 5.3 -> 5
    assert vins_report.error_magnification(100.0, 5.0) is None  # visible as it is
    assert vins_report.error_magnification(100.0, 0.0) is None and vins_report.error_magnification(0.0, 1.0) is None


def check_campus_bar_follows_vins(tmp, run):
    """The campus bar: equal to LINS alone passes where VINS stayed off ("no worse"), fails where it
    switched on ("below")."""
    d = os.path.join(run, "runs", "campus")
    ev = json.load(open(os.path.join(d, "lins", "eval.json")))
    keep = {m: (open(os.path.join(d, m, "eval.json")).read(), open(os.path.join(d, m, "slam.json")).read())
            for m in ("lins_vins",)}
    write(os.path.join(d, "lins_vins", "eval.json"), json.dumps(ev))  # equal to the bit
    sl = json.loads(keep["lins_vins"][1])
    for active, want, text in ((0.0, "PASS", "no worse than LINS alone"), (0.05, "FAIL", "VINS on for 5.0 %")):
        sl["fusion"]["vins_active_fraction"] = active
        write(os.path.join(d, "lins_vins", "slam.json"), json.dumps(sl))
        page, bars = run_report(run, os.path.join(tmp, f"report_{active}"))
        bar = {b["id"]: b for b in bars}["campus_mean_below_lins"]
        assert verdict(page, "campus_mean_below_lins") == want and text in bar["bar"], (active, bar)
    write(os.path.join(d, "lins_vins", "eval.json"), keep["lins_vins"][0])
    write(os.path.join(d, "lins_vins", "slam.json"), keep["lins_vins"][1])


def main():
    with tempfile.TemporaryDirectory(prefix="report-test-") as tmp:
        check_readers(tmp)
        check_error_magnification()
        run = os.path.join(tmp, "run")
        fake_run(run, corridor_vins_rel=4.0)
        out = os.path.join(tmp, "report")
        page, bars = run_report(run, out)
        figs = ["confusion.png", "gait_timeline_sessions.png", "gait_timeline_scenes.png"] + [f"virtual_imu_{g}.png" for g in GAITS]
        for scene in ("corridor", "court", "campus"):
            figs += [f"traj_{scene}.png", f"error_distance_{scene}.png", f"map_{scene}.png", f"map_error_{scene}.png",
                     f"degeneracy_{scene}.png"]
        for f in figs:
            p = os.path.join(out, f)
            assert os.path.exists(p) and os.path.getsize(p) > 2000, f"figure {f} not written"
            with open(p, "rb") as fh:
                assert fh.read(8) == b"\x89PNG\r\n\x1a\n", f
        # Paper table: the corridor row carries the paper's and our numbers.
        assert re.search(r"<td>corridor</td><td>relative error</td><td>46 %</td><td>15 %</td><td>30.0 %</td>"
                         r"<td>4.0 %</td><td>2.0 %</td>", page), "corridor row of the paper table"
        assert "9.33 cm" in page and "97.6 %" in page and "95.00 %" in page
        by_id = {b["id"]: b for b in bars}
        assert verdict(page, "corridor_rel_5pct") == "PASS" and by_id["corridor_rel_5pct"]["measured"] == 4.0
        assert verdict(page, "corridor_rel_third") == "PASS"  # 4.0 <= 30/3
        assert verdict(page, "court_ate_half") == "PASS"  # 1.5 <= 4/2
        assert verdict(page, "campus_mean_0p8") == "PASS" and verdict(page, "campus_mean_below_lins") == "PASS"
        check_campus_bar_follows_vins(tmp, run)
        assert verdict(page, "campus_map_5cm") == "PASS"  # 0.04 m
        assert verdict(page, "campus_rate_30hz") == "PASS"  # 1000 / 5.31 ms
        # The virtual foot: offset 0.5 m/s^2 on one acc axis -> per-axis RMSE 0.5/sqrt(3) over all axes.
        assert "acc RMSE 0.29 m/s²" in page, "virtual-vs-real RMSE in the caption"
        assert "classified = true" in open(os.path.join(out, "summary.txt")).read()
        assert "class=\"missing\"" in page  # e.g. no dataset metrics: said, not faked
        assert "campus: no classified windows (VINS never switched on" in page
        # Errors of centimetres over 20 m: the campus's top view adds truth + 5 x error (0.117 m max).
        assert re.search(r"campus: trajectories, top view[^<]*Right: truth \+ 5 ×", page), "magnified panel"
        assert not re.search(r"corridor: trajectories, top view[^<]*Right: truth", page)
        assert "gait timeline of campus" not in page  # a classifier that never ran is not a missing figure

        # Flip: corridor relative error with VINS 6 % -> the 5 % bar fails, the third-of-LINS bar still passes.
        fake_run(run2 := os.path.join(tmp, "run2"), corridor_vins_rel=6.0)
        os.remove(os.path.join(run2, "runs", "court", "lins", "eval.json"))  # -> n/a, not a verdict
        with open(os.path.join(run2, "runs", "campus", "lins_foot", "map.pcd"), "w") as f:
            f.write("not a pcd\n")
        with open(os.path.join(run2, "runs", "campus", "lins_vins", "map_errors.csv"), "w") as f:
            f.write("x,y,z,d_m\n1,2,three,0.1\n")
        os.remove(os.path.join(run2, "runs", "corridor", "lins_foot", "trajectory.tum"))
        for scene, mode in [(s, m) for s in ("corridor", "court", "campus") for m in ("lins", "lins_vins", "lins_foot")]:
            d = os.path.join(run2, "runs", scene, mode)
            os.remove(os.path.join(d, "scans.csv"))  # a degraded run: fewer figures, each said missing
            if scene != "corridor" and os.path.exists(os.path.join(d, "trajectory.tum")):
                os.remove(os.path.join(d, "trajectory.tum"))
            if scene != "campus":
                os.remove(os.path.join(d, "map.pcd"))
        out2 = os.path.join(tmp, "report2")
        page2, _ = run_report(run2, out2, "--sections", "scenes")  # the scenario part only: fast
        assert verdict(page2, "corridor_rel_5pct") == "FAIL"
        assert verdict(page2, "corridor_rel_third") == "PASS"
        assert verdict(page2, "court_ate_half") == "n/a"
        assert re.search(r"missing: campus LINS \+ real foot IMU: map", page2), "broken PCD not said"
        assert re.search(r"missing: campus LINS \+ VINS \(virtual foot\): map errors", page2), "broken map errors"
        assert not os.path.exists(os.path.join(out2, "map_error_campus.png"))
        assert re.search(r"missing: corridor LINS \+ real foot IMU: error over distance", page2)
        assert os.path.exists(os.path.join(out2, "map_campus.png"))  # the other modes still drawn
        assert "missing: corridor: degeneracy eigenvalues" in page2 and "missing: court: trajectories" in page2
        assert not os.path.exists(os.path.join(out2, "traj_court.png"))
        # Nothing at all: still a report, every part said missing.
        empty = os.path.join(tmp, "empty")
        os.makedirs(empty)
        page3, bars3 = run_report(empty, os.path.join(tmp, "report3"))
        assert all(b["verdict"] == "n/a" for b in bars3) or not bars3
        assert "<img" not in page3 and "missing: gait timelines" in page3
    print("report_test: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
