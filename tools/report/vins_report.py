#!/usr/bin/env python3
"""Writes the demo report (HTML + PNG figures + summary.txt + bars.json) from a pipeline output folder.

Usage: vins_report.py --run OUT --out OUT/report

Reads what the pipeline wrote (every part optional; a missing part is said, never invented):
  OUT/metrics/{dataset,classifier,regressor,vins_route_foot[,_calibrated],vins_route_virtual}.json
  OUT/runs/<scene>/<mode>/{trajectory.tum,truth.tum,scans.csv,slam.json,eval.json,map.pcd}
  OUT/virtual_imu/sessions/<name>.{gaits.csv,foot.csv,json}, OUT/runs/<scene>/lins_vins/gaits.csv
    (tools/report/run_virtual_imu.py: vins_infer on test gait sessions; vins_slam writes the scenario runs' gaits.csv)
  OUT/sessions/<name>.h5, OUT/scenes/<scene>/*.h5 (recordings: true foot IMU, true gait)
Figures: confusion matrix, gait timelines (sessions and scenarios), virtual against real foot IMU
per gait (seed 000 Fig. 6), per scenario the top-view trajectories, the horizontal error over
distance, the map in top view and the degeneracy eigenvalues with the VINS activity. Tables: the
three scenarios next to seed 000's numbers and issue 7's bars with PASS / FAIL from the measured
numbers (also in bars.json).
Exit codes: 0 ok, 2 bad input (missing run folder).
"""
import argparse
import html
import json
import math
import os
import sys
import tempfile
import traceback

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_io import (GAITS, Recording, error_over_distance, error_over_distance_aligned,  # noqa: E402
                       load_csv, load_json, load_tum, matched_positions, read_pcd, route_truth)

SCENES = ["corridor", "court", "campus"]
MODES = ["lins", "lins_vins", "lins_foot"]
MODE_LABEL = {"lins": "LINS", "lins_vins": "LINS + VINS (virtual foot)", "lins_foot": "LINS + real foot IMU"}
MODE_COLOR = {"lins": "C0", "lins_vins": "C1", "lins_foot": "C2"}
CLASSES = GAITS
GAIT_COLOR = {"walk": "#4c72b0", "run": "#c44e52", "uphill": "#55a868", "downhill": "#dd8452"}
# Seed 000 (the paper) numbers, for side-by-side tables.
PAPER = {
    "classifier_accuracy": 0.976,
    "corridor_relative_error_pct": {"lins": 46.0, "lins_vins": 15.0},
    # §4.3 as printed: "VINS-assisted LINS ... 1.20 m", "the LINS method ... 1.08 m".
    "campus_mean_error_m": {"lins": 1.08, "lins_vins": 1.20},
    "campus_map_rmse_m": {"lins": 0.116, "lins_vins": 0.0933},
    "table2_acc_m": (0.046, 0.072),
    "table2_acc_s": (0.088, 0.121),
}
FIGURE_PREFIXES = ("confusion", "gait_timeline_", "virtual_imu_", "traj_", "error_distance_", "map_", "degeneracy_")
FOOT_SECONDS = 3.0  # length of the virtual-vs-real excerpt per gait


def fmt(v, nd=3, unit=""):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, (int, float)):
        return f"{v:.{nd}f}{unit}"
    return html.escape(str(v))


def runs_of(t, v):
    """[(t_start, t_end, value)] of constant value; each sample holds until the next one."""
    out = []
    if len(t) == 0:
        return out
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or v[i] != v[start]:
            end = t[i] if i < len(t) else t[-1] + (t[-1] - t[-2] if len(t) > 1 else 0.1)
            out.append((t[start], end, v[start]))
            start = i
    return out


class Report:
    def __init__(self, out, dpi=110):
        self.out = out
        self.dpi = dpi
        self.parts = []
        self.summary = []
        self.missing = []
        self.figures = []

    def h2(self, t):
        self.parts.append(f"<h2>{html.escape(t)}</h2>")

    def h3(self, t):
        self.parts.append(f"<h3>{html.escape(t)}</h3>")

    def p(self, t):
        self.parts.append(f"<p>{html.escape(t)}</p>")

    def miss(self, what, why):
        """A figure or table that cannot be made: one line in the report, listed at the end."""
        self.missing.append(f"{what}: {why}")
        self.parts.append(f'<p class="missing">missing: {html.escape(what)} — {html.escape(why)}</p>')

    def table(self, header, rows, cls=""):
        s = f'<table class="{cls}"><tr>' + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"
        for r in rows:
            s += "<tr>" + "".join(c if c.startswith("<td") else f"<td>{c}</td>" for c in r) + "</tr>"
        self.parts.append(s + "</table>")

    def fig(self, fig, name, caption):
        path = os.path.join(self.out, name)
        tmp = os.path.join(self.out, "." + name + ".tmp.png")
        fig.savefig(tmp, dpi=self.dpi, bbox_inches="tight")
        plt.close(fig)
        os.replace(tmp, path)
        self.figures.append(name)
        self.parts.append(f'<figure><img src="{name}" width="820"><figcaption>{html.escape(caption)}</figcaption></figure>')

    def write_text(self, name, text):
        fd, tmp = tempfile.mkstemp(dir=self.out, prefix="." + name)
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, os.path.join(self.out, name))

    def write(self):
        if self.missing:
            self.h2("Missing from this report")
            self.parts.append("<ul>" + "".join(f"<li>{html.escape(m)}</li>" for m in self.missing) + "</ul>")
            self.summary.append(f"missing: {len(self.missing)} item(s), see index.html")
        body = "\n".join(self.parts)
        page = ("<!doctype html><html><head><meta charset='utf-8'><title>vins-lins report</title><style>"
                "body{font-family:sans-serif;max-width:960px;margin:2em auto;color:#222}"
                "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
                "th{background:#eee}figcaption{color:#555;font-size:90%}.missing{color:#a00}"
                "td.pass{background:#d9f2d9;font-weight:bold}td.fail{background:#f8d7d7;font-weight:bold}"
                "td.na{background:#eee;color:#666}</style></head><body>"
                "<h1>vins-lins: virtual foot IMU + LiDAR–inertial odometry</h1>" + body + "</body></html>")
        self.write_text("index.html", page)
        self.write_text("summary.txt", "\n".join(self.summary) + "\n")


# ---------------------------------------------------------------------------------------------
# Dataset, classifier, regressor, route


def section_dataset(rep, run):
    m = load_json(os.path.join(run, "metrics", "dataset.json"))
    rep.h2("Dataset and clock synchronization")
    if not m:
        rep.miss("dataset metrics", "no metrics/dataset.json in this run")
        return
    recs = m.get("recordings", [])
    errs_o = [abs(r["offset_s"] - r["true_offset_s"]) * 1e3 for r in recs if r.get("true_offset_s") is not None]
    errs_d = [abs(r["drift_ppm"] - r["true_drift_ppm"]) for r in recs if r.get("true_drift_ppm") is not None]
    rows = [[html.escape(k), html.escape(json.dumps(v))] for k, v in m.get("totals", {}).items()]
    if rows:
        rep.table(["split", "windows per gait"], rows)
    if errs_o:
        rep.p(f"{len(recs)} recordings; sync error max {max(errs_o):.2f} ms offset, {max(errs_d):.2f} ppm drift.")
        rep.summary.append(f"sync: max offset error {max(errs_o):.2f} ms, max drift error {max(errs_d):.2f} ppm over {len(recs)} recordings")


def section_classifier(rep, run):
    m = load_json(os.path.join(run, "metrics", "classifier.json"))
    rep.h2("Gait classifier (SENet)")
    if not m:
        rep.miss("classifier metrics and confusion matrix", "no metrics/classifier.json in this run")
        return
    acc = m.get("test_accuracy")
    rep.table(["", "ours", "seed 000"], [["test accuracy", fmt(acc * 100 if acc is not None else None, 2, " %"),
                                           fmt(PAPER["classifier_accuracy"] * 100, 1, " %")],
                                          ["test windows", fmt(m.get("n_test"), 0), "≈1400"],
                                          ["parameters", fmt(m.get("params"), 0), "–"],
                                          ["inference ms/window", fmt(m.get("inference_ms_per_window"), 3), "–"]])
    rep.summary.append(f"classifier: test accuracy {fmt(acc * 100 if acc is not None else None, 2)} % (paper 97.6 %)")
    conf = np.array(m.get("confusion", []), dtype=float)
    classes = m.get("classes", CLASSES)
    if conf.ndim == 2 and conf.size and conf.shape[0] == conf.shape[1] == len(classes):
        fig, ax = plt.subplots(figsize=(4.5, 4))
        ax.imshow(conf, cmap="Blues")
        for i in range(conf.shape[0]):
            for j in range(conf.shape[1]):
                ax.text(j, i, int(conf[i, j]), ha="center", va="center",
                        color="white" if conf[i, j] > conf.max() / 2 else "black")
        ax.set_xticks(range(len(classes)), classes)
        ax.set_yticks(range(len(classes)), classes)
        ax.set_xlabel("predicted")
        ax.set_ylabel("true")
        rep.fig(fig, "confusion.png", "Confusion matrix on held-out test recordings (rows true, columns predicted).")
    else:
        rep.miss("confusion matrix", "metrics/classifier.json has no square confusion matrix")


def _timeline_rows(run, kind):
    """[(name, gaits csv dict, Recording, sidecar)]: kind "sessions" from OUT/virtual_imu/sessions/
    (vins_infer on the test sessions), kind "scenes" from the gaits.csv that vins_slam --mode
    lins+vins wrote in OUT/runs/<scene>/lins_vins/ (the timeline the runtime itself used)."""
    out = []
    if kind == "scenes":
        for name in SCENES:
            g = os.path.join(run, "runs", name, "lins_vins", "gaits.csv")
            if not os.path.exists(g):
                continue
            d = os.path.join(run, "scenes", name)
            h5 = sorted(f for f in os.listdir(d) if f.endswith(".h5")) if os.path.isdir(d) else []
            rec_path = os.path.join(d, h5[0]) if h5 else os.path.join(d, "sequence.h5")
            out.append((name, load_csv(g), Recording(rec_path), {"gaits_csv": g}))
        return out
    folder = os.path.join(run, "virtual_imu", kind)
    if not os.path.isdir(folder):
        return out
    names = sorted(f[:-len(".gaits.csv")] for f in os.listdir(folder) if f.endswith(".gaits.csv"))
    for name in names:
        side = load_json(os.path.join(folder, name + ".json")) or {}
        rec_path = side.get("recording")
        if not rec_path or not os.path.exists(rec_path):  # the folder may have moved: the pipeline's layout
            rec_path = os.path.join(run, "sessions", name + ".h5")
        out.append((name, load_csv(os.path.join(folder, name + ".gaits.csv")), Recording(rec_path), side))
    return out


def _header_only(path):
    """True when the csv at path has its header line and nothing else."""
    if not path:
        return False
    try:
        with open(path) as f:
            lines = [ln for ln in f.read().splitlines() if ln.strip()]
    except OSError:
        return False
    return len(lines) == 1 and lines[0].startswith("t,")


def _gait_timeline_figure(rep, rows, fname, caption, scans_for=None):
    """One lane pair (true, classified) per recording, plus VINS activity where scans_for gives it."""
    drawn = []
    for name, g, rec, _side in rows:
        if g is None and _header_only(_side.get("gaits_csv")):
            # On demand, the classifier runs only while VINS is on: a scene where it never
            # switched on has a gaits.csv with its header and no windows. Not a missing figure.
            rep.p(f"{name}: no classified windows (VINS never switched on, so the classifier never ran).")
            continue
        if g is None or "t" not in g or "gait" not in g:
            rep.miss(f"gait timeline of {name}", "gaits.csv unreadable or without t,gait columns")
            continue
        if not rec.ok:
            rep.miss(f"gait timeline of {name}", f"true gait unreadable ({rec.why})")
            continue
        t = g["t"].astype(float)
        cls = np.array([CLASSES.index(x) if x in CLASSES else -1 for x in g["gait"]])
        true_at, src = rec.true_gait_at(t)
        known = true_at >= 0
        agree = float(np.mean(cls[known] == true_at[known])) if known.any() else float("nan")
        grid = np.arange(rec.torso_t[0], rec.torso_t[-1], 0.05)
        true_grid, _ = rec.true_gait_at(grid)
        drawn.append((name, t, cls, grid, true_grid, agree, src))
    if not drawn:
        return []
    lanes_per = 3 if scans_for else 2
    fig, axes = plt.subplots(len(drawn), 1, figsize=(9, 0.5 + 0.45 * lanes_per * len(drawn) + 0.4 * len(drawn)),
                             squeeze=False)
    for ax, (name, t, cls, grid, true_grid, agree, src) in zip(axes[:, 0], drawn):
        lanes = [("true", grid, true_grid), ("classified", t, cls)]
        for k, (_lane, tt, vv) in enumerate(lanes):
            y = lanes_per - 1 - k
            for a, b, v in runs_of(tt, vv):
                if v >= 0:
                    ax.broken_barh([(a, b - a)], (y - 0.4, 0.8), color=GAIT_COLOR[CLASSES[v]], lw=0)
        labels = [lane for lane, _, _ in lanes]
        if scans_for:
            s = load_csv(scans_for(name)) if scans_for(name) else None
            if s is not None and "vins_active" in s:
                for a, b, v in runs_of(s["t"], s["vins_active"]):
                    if v > 0.5:
                        ax.broken_barh([(a, b - a)], (-0.4, 0.8), color="0.35", lw=0)
                labels.append("VINS active")
            else:
                labels.append("VINS active (no scans.csv)")
        ax.set_yticks(range(lanes_per), labels[::-1])
        ax.set_ylim(-0.6, lanes_per - 0.4)
        ax.set_xlim(min(grid[0], t[0]), max(grid[-1], t[-1]))
        ax.set_title(f"{name}: classified = true for {agree * 100:.1f} % of windows (true gait from {src})",
                     fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("torso clock s")
    handles = [plt.Rectangle((0, 0), 1, 1, color=GAIT_COLOR[c]) for c in CLASSES]
    axes[0, 0].legend(handles, CLASSES, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    rep.fig(fig, fname, caption)
    return drawn


def section_gait_timeline(rep, run):
    rep.h2("Gait timeline: true gait against the classifier's online gait")
    sessions = _timeline_rows(run, "sessions")
    scenes = _timeline_rows(run, "scenes")
    if not sessions and not scenes:
        rep.miss("gait timelines", f"no {run}/virtual_imu/sessions/*.gaits.csv and no runs/*/lins_vins/gaits.csv "
                 "(the pipeline step virtual_imu_sessions / the lins+vins runs did not run)")
        return
    rows = []
    if scenes:
        drawn = _gait_timeline_figure(
            rep, scenes, "gait_timeline_scenes.png",
            "Scenario runs: true gait, the classifier's online gait (majority + hold filter), and when LINS + VINS "
            "had VINS on (scans.csv); the classified gait is the one vins_slam --mode lins+vins used (its gaits.csv). "
            "A window is classified at its end, so every gait switch costs about a window of disagreement.",
            scans_for=lambda name: os.path.join(run, "runs", name, "lins_vins", "scans.csv"))
        rows += [[html.escape(n), "scenario", fmt(a * 100, 1, " %"), src] for n, _, _, _, _, a, src in drawn]
    else:
        rep.miss("gait timeline of the scenario runs", "no runs/<scene>/lins_vins/gaits.csv")
    if sessions:
        drawn = _gait_timeline_figure(
            rep, sessions, "gait_timeline_sessions.png",
            "Held-out gait sessions (test split) used for the virtual foot IMU below: true gait against the "
            "classifier's online gait (vins_infer).")
        rows += [[html.escape(n), "gait session", fmt(a * 100, 1, " %"), src] for n, _, _, _, _, a, src in drawn]
    else:
        rep.miss("gait timeline of the gait sessions", "no virtual_imu/sessions/*.gaits.csv")
    if rows:
        rep.table(["recording", "kind", "windows classified right", "truth from"], rows)
        for r in rows:
            rep.summary.append(f"gait timeline {r[0]}: classified = true for {r[2].replace('&nbsp;', ' ')} of windows")


def section_regressor(rep, run):
    m = load_json(os.path.join(run, "metrics", "regressor.json"))
    rep.h2("Virtual foot IMU (ResNet–GRU per gait)")
    if not m:
        rep.miss("regressor metrics table", "no metrics/regressor.json in this run")
    else:
        rows = []
        for gait, methods in m.get("per_gait", {}).items():
            for meth in ("model", "pooled", "ridge", "mean"):
                e = methods.get(meth)
                if not isinstance(e, dict) or "acc" not in e or "gyro" not in e:
                    continue
                rows.append([gait, meth, fmt(e["acc"].get("rmse")), fmt(e["acc"].get("m")), fmt(e["acc"].get("s")),
                             fmt(e["gyro"].get("rmse"), 2), fmt(e["gyro"].get("m"), 3), fmt(e["gyro"].get("s"), 2)])
        rep.table(["gait", "method", "acc RMSE m/s²", "acc M", "acc S", "gyro RMSE °/s", "gyro M", "gyro S"], rows)
        rep.p("Seed 000 Table 2: accelerometer mean deviation M 0.046–0.072 m/s², noise S 0.088–0.121 m/s².")
    section_virtual_vs_real(rep, run)


def section_virtual_vs_real(rep, run):
    """Seed 000 Fig. 6: a few seconds of the virtual foot IMU (vins_infer --virtual-imu, from the torso
    alone) over the real foot IMU of the same recording, one panel group per gait."""
    rep.h3("Virtual against real foot IMU, per gait (seed 000 Fig. 6)")
    folder = os.path.join(run, "virtual_imu", "sessions")
    ds = load_json(os.path.join(run, "metrics", "dataset.json")) or {}
    est_map = {r["name"]: (r.get("offset_s"), r.get("drift_ppm")) for r in ds.get("recordings", [])
               if r.get("offset_s") is not None and r.get("drift_ppm") is not None}
    streams = []  # (name, virtual dict, real (t, acc, gyro, how), Recording, classified gait csv)
    for name, g, rec, _side in _timeline_rows(run, "sessions"):
        v = load_csv(os.path.join(folder, name + ".foot.csv"))
        need = ["t"] + [f"{s}_{a}" for s in ("acc", "gyro") for a in "xyz"]
        if v is None or any(k not in v for k in need):
            rep.miss(f"virtual foot IMU of {name}", "foot.csv missing or without t,acc_*,gyro_* columns")
            continue
        if not rec.ok:
            rep.miss(f"real foot IMU of {name}", rec.why)
            continue
        real = rec.foot_on_torso_clock(est_map.get(name))
        if real is None:
            rep.miss(f"real foot IMU of {name}", "no /foot stream or no foot-to-torso clock map")
            continue
        streams.append((name, v, real, rec, g))
    if not streams:
        rep.miss("virtual against real foot IMU figures", f"no usable {folder}/*.foot.csv with its recording")
        return
    rows = []
    for k, gait in enumerate(CLASSES):
        best = None  # (length s, name, t0, t1, stream)
        err_a, err_g, n = [], [], 0
        for s in streams:
            name, v, (tr, acc_r, gyro_r, how), rec, gcsv = s
            tv = v["t"]
            true_r, _ = rec.true_gait_at(tr)
            inside = (tr >= tv[0]) & (tr <= tv[-1]) & (true_r == k)
            if inside.any():
                va = np.stack([np.interp(tr[inside], tv, v[f"acc_{a}"]) for a in "xyz"], axis=1)
                vg = np.stack([np.interp(tr[inside], tv, v[f"gyro_{a}"]) for a in "xyz"], axis=1)
                err_a.append(va - acc_r[inside])
                err_g.append(vg - gyro_r[inside])
                n += int(inside.sum())
            for a, b, val in runs_of(tr, np.where((tr >= tv[0]) & (tr <= tv[-1]), true_r, -1)):
                if val == k and (best is None or b - a > best[0]):
                    best = (b - a, name, a, b, s)
        if best is None:
            rep.miss(f"virtual against real foot IMU, {gait}", "no chosen session has this gait")
            continue
        _, name, a, b, (_, v, (tr, acc_r, gyro_r, how), rec, gcsv) = best
        mid = 0.5 * (a + b)
        t0, t1 = max(a, mid - FOOT_SECONDS / 2), min(b, mid + FOOT_SECONDS / 2)
        sel_r = (tr >= t0) & (tr <= t1)
        sel_v = (v["t"] >= t0) & (v["t"] <= t1)
        cls_note = ""
        if gcsv is not None and "gait" in gcsv:
            in_win = (gcsv["t"] >= t0) & (gcsv["t"] <= t1)
            if in_win.any():
                cls_note = f"; the classifier said {gait} for {np.mean(gcsv['gait'][in_win] == gait) * 100:.0f} % of it"
        fig, axes = plt.subplots(2, 3, figsize=(10, 4.6), sharex=True)
        for j, ax_name in enumerate("xyz"):
            for i, (sens, real_arr, unit) in enumerate((("acc", acc_r, "m/s²"), ("gyro", gyro_r, "rad/s"))):
                ax = axes[i, j]
                ax.plot(tr[sel_r] - t0, real_arr[sel_r, j], color="k", lw=1.0, label="real foot")
                ax.plot(v["t"][sel_v] - t0, v[f"{sens}_{ax_name}"][sel_v], color=GAIT_COLOR[gait], lw=1.0,
                        ls="--", label="virtual foot")
                ax.set_title(f"{sens} {ax_name} [{unit}]", fontsize=9)
                ax.grid(alpha=0.3)
        for j in range(3):
            axes[1, j].set_xlabel(f"s after {t0:.1f} s")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(f"{gait}: {name}", fontsize=10)
        ea, eg = np.concatenate(err_a), np.concatenate(err_g)
        rmse_a = float(np.sqrt(np.mean(np.sum(ea ** 2, axis=1) / 3)))
        rmse_g = float(np.sqrt(np.mean(np.sum(eg ** 2, axis=1) / 3))) * 180 / math.pi
        rep.fig(fig, f"virtual_imu_{gait}.png",
                f"{gait}: {t1 - t0:.1f} s of {name} (true gait {gait}{cls_note}). Real foot IMU (black, its clock "
                f"mapped to the torso's by the {how}) against the virtual foot IMU vins_infer synthesized from the "
                f"torso IMU alone (dashed). Over all {n} {gait} samples of the chosen session(s): acc RMSE "
                f"{rmse_a:.2f} m/s², gyro RMSE {rmse_g:.1f} °/s.")
        rows.append([gait, html.escape(", ".join(s[0] for s in streams)), fmt(n, 0), fmt(rmse_a, 2), fmt(rmse_g, 1)])
        rep.summary.append(f"virtual foot {gait}: acc RMSE {rmse_a:.2f} m/s2, gyro RMSE {rmse_g:.1f} deg/s over {n} samples")
    if rows:
        rep.table(["gait", "session(s)", "samples", "acc RMSE m/s² (per axis)", "gyro RMSE °/s (per axis)"], rows)
        rep.p("End to end as deployed: the regressor of the classified gait, so misclassified windows count; "
              "computed on the full-rate stream, not on the test windows of metrics/regressor.json.")


def section_route(rep, run):
    rep.h2("VINS on the 350 m route")
    rows = []
    for name, label in (("vins_route_foot", "simulated foot IMU"),
                        ("vins_route_foot_calibrated", "simulated foot IMU, calibrated (vins_calibrate_imu)"),
                        ("vins_route_virtual", "virtual foot IMU")):
        m = load_json(os.path.join(run, "metrics", name + ".json"))
        if m:
            rows.append([label, html.escape(str(m.get("heading", "foot"))), fmt(m.get("distance_m"), 1),
                         fmt(m.get("end_error_m"), 2), fmt(m.get("end_error_pct"), 2, " %")])
            rep.summary.append(f"VINS route ({label}): end error {fmt(m.get('end_error_pct'), 2)} % of {fmt(m.get('distance_m'), 0)} m")
        else:
            rep.miss(f"VINS route with the {label}", f"no metrics/{name}.json")
    if rows:
        rep.table(["input", "heading", "distance m", "end error m", "end error % of distance"], rows)
    fig_route_error(rep, run)


ROUTE_RUNS = (("route_foot", "simulated foot IMU", "foot", "tab:orange"),
              ("route_foot_calibrated", "simulated foot IMU, calibrated", "foot", "tab:green"),
              ("route_virtual", "virtual foot IMU", "torso", "tab:blue"))


def fig_route_error(rep, run):
    """Horizontal error over distance on the route, after vins_zupt's alignment (origin, and the
    heading at 0.8 m): the virtual foot is on the torso clock, the simulated one on the foot's."""
    h5 = os.path.join(run, "route", "route_350m.h5")
    fig, ax = plt.subplots(figsize=(8, 4))
    drawn, dmax = 0, 0.0
    for name, label, clock, color in ROUTE_RUNS:
        est = load_tum(os.path.join(run, "runs", name + ".tum"))
        truth = route_truth(h5, clock)
        if est is None or truth is None:
            continue
        d, e = error_over_distance_aligned(est, truth)
        if d is None:
            continue
        ax.plot(d, e, color=color, lw=1.2, label=label)
        drawn += 1
        dmax = max(dmax, d[-1])
    if not drawn:
        plt.close(fig)
        rep.miss("route: error over distance", f"no route trajectory with its truth ({h5})")
        return
    x = np.array([0.0, dmax])
    for pct, ls, label in ((1.0, ":", "1 % (simulated foot bar)"), (4.0, "--", "4 % (virtual foot bar)")):
        ax.plot(x, x * pct / 100, color="0.5", lw=0.8, ls=ls, label=label)
    ax.set_xlabel("distance travelled m (truth)")
    ax.set_ylabel("horizontal position error m")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    rep.fig(fig, "error_distance_route.png",
            "VINS on the 350 m route: horizontal position error over the distance travelled, origin and "
            "heading aligned at 0.8 m from the start as vins_zupt's end error is.")


# ---------------------------------------------------------------------------------------------
# Scenarios


def load_scene_runs(run):
    """{scene: {mode: {"eval": dict|None, "slam": dict|None, "dir": path}}} for existing run folders."""
    out = {}
    for scene in SCENES:
        for mode in MODES:
            d = os.path.join(run, "runs", scene, mode)
            if os.path.isdir(d):
                out.setdefault(scene, {})[mode] = {"eval": load_json(os.path.join(d, "eval.json")),
                                                   "slam": load_json(os.path.join(d, "slam.json")), "dir": d}
    return out


def metric(runs, scene, mode, key):
    ev = runs.get(scene, {}).get(mode, {}).get("eval")
    v = ev.get(key) if ev else None
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def why_missing(runs, scene, mode):
    r = runs.get(scene, {}).get(mode)
    if r is None:
        return f"no run {scene}/{mode}"
    sl = r.get("slam") or {}
    if sl.get("status") == "failed":
        return f"{scene} {MODE_LABEL[mode]} failed: {sl.get('failure_reason', '')}"
    return f"no eval.json for {scene}/{mode}"


def runtime_hz(runs, scene):
    """Mean per-scan compute of lins+vins (LINS scan + virtual IMU + VINS, per scan) as a rate."""
    sl = runs.get(scene, {}).get("lins_vins", {}).get("slam")
    if not sl or "scan_ms_mean" not in sl:
        return None, None
    fu = sl.get("fusion") or {}
    ms = sl["scan_ms_mean"] + fu.get("virtual_imu_ms_per_scan", 0.0) + fu.get("vins_ms_per_scan", 0.0)
    return (1000.0 / ms if ms > 0 else None), ms


def evaluate_bars(runs):
    """Issue 7's bars from the measured numbers: [{id, bar, measured, limit, verdict, note}];
    verdict PASS / FAIL, or n/a with the reason when a number is missing."""
    bars = []

    def add(bid, text, value, limit, ok, unit, note=""):
        if value is None or limit is None:
            bars.append({"id": bid, "bar": text, "measured": value, "limit": limit, "verdict": "n/a", "unit": unit,
                         "note": note})
        else:
            bars.append({"id": bid, "bar": text, "measured": value, "limit": limit,
                         "verdict": "PASS" if ok(value, limit) else "FAIL", "unit": unit, "note": note})

    le = lambda v, lim: v <= lim  # noqa: E731
    lt = lambda v, lim: v < lim  # noqa: E731
    cv, cl = metric(runs, "corridor", "lins_vins", "relative_error_pct"), metric(runs, "corridor", "lins", "relative_error_pct")
    add("corridor_rel_5pct", "corridor: relative error with VINS ≤ 5 %", cv, 5.0, le, "%",
        "" if cv is not None else why_missing(runs, "corridor", "lins_vins"))
    add("corridor_rel_third", "corridor: relative error with VINS ≤ ⅓ of LINS alone", cv,
        cl / 3 if cl is not None else None, le, "%",
        "" if cv is not None and cl is not None else why_missing(runs, "corridor", "lins_vins" if cv is None else "lins"))
    av, al = metric(runs, "court", "lins_vins", "ate_rmse_m"), metric(runs, "court", "lins", "ate_rmse_m")
    add("court_ate_half", "court: ATE with VINS ≤ ½ of LINS alone", av, al / 2 if al is not None else None, le, "m",
        "" if av is not None and al is not None else why_missing(runs, "court", "lins_vins" if av is None else "lins"))
    mv, ml = metric(runs, "campus", "lins_vins", "mean_position_error_m"), metric(runs, "campus", "lins", "mean_position_error_m")
    add("campus_mean_0p8", "campus: mean position error with VINS ≤ 0.8 m", mv, 0.8, le, "m",
        "" if mv is not None else why_missing(runs, "campus", "lins_vins"))
    # Where VINS switched on, the run must beat LINS alone; where it stayed off (the fusion as the
    # paper describes it: LINS alone), it is LINS alone and must be no worse (issue 24).
    fusion = (runs.get("campus", {}).get("lins_vins", {}).get("slam") or {}).get("fusion") or {}
    active = fusion.get("vins_active_fraction")
    missing = "" if mv is not None and ml is not None else why_missing(runs, "campus", "lins_vins" if mv is None else "lins")
    if isinstance(active, (int, float)) and active == 0:
        add("campus_mean_below_lins", "campus: mean position error with VINS no worse than LINS alone (VINS stayed off)",
            mv, ml, le, "m", missing)
    else:
        on = f" (VINS on for {100 * active:.1f} % of the scans)" if isinstance(active, (int, float)) else ""
        add("campus_mean_below_lins", "campus: mean position error with VINS < LINS alone" + on, mv, ml, lt, "m", missing)
    rv = metric(runs, "campus", "lins_vins", "map_rmse_m")
    add("campus_map_5cm", "campus: map RMSE with VINS ≤ 5 cm", rv, 0.05, le, "m",
        "" if rv is not None else why_missing(runs, "campus", "lins_vins"))
    for scene in SCENES:
        hz, ms = runtime_hz(runs, scene)
        add(f"{scene}_rate_30hz", f"{scene}: LINS + VINS runtime ≥ 30 Hz (mean per scan, models on 1 thread)", hz, 30.0,
            lambda v, lim: v >= lim, "Hz", f"{ms:.2f} ms/scan" if ms is not None else f"no slam.json for {scene}/lins_vins")
    return bars


def _fmt_bar_value(b, v):
    if v is None:
        return "–"
    if b.get("unit") == "m" and "map" in b["id"]:
        return f"{v * 100:.2f} cm"
    return f"{v:.2f} {b.get('unit', '')}".strip()


def section_scene_tables(rep, run, runs):
    rep.h2("Scenarios: LINS alone, with VINS, with the real foot IMU")
    if not runs:
        rep.miss("scenario tables and figures", f"no {run}/runs/<scene>/<mode> folders")
        rep.write_text("bars.json", json.dumps(evaluate_bars(runs), indent=2, ensure_ascii=False) + "\n")
        return
    def cell(scene, mode, key, nd, scale=1.0, unit=""):
        v = metric(runs, scene, mode, key)
        if v is None and _failed(runs.get(scene, {}).get(mode)):
            return "failed"
        return fmt(v * scale if v is not None else None, nd, unit)

    rep.h3("Next to seed 000")
    cls = load_json(os.path.join(run, "metrics", "classifier.json")) or {}
    acc = cls.get("test_accuracy")
    rows = [
        ["corridor", "relative error", fmt(PAPER["corridor_relative_error_pct"]["lins"], 0, " %"),
         fmt(PAPER["corridor_relative_error_pct"]["lins_vins"], 0, " %")] +
        [cell("corridor", m, "relative_error_pct", 1, 1.0, " %") for m in MODES],
        ["court", "ATE", "–", "–"] + [cell("court", m, "ate_rmse_m", 2, 1.0, " m") for m in MODES],
        ["campus", "mean position error", fmt(PAPER["campus_mean_error_m"]["lins"], 2, " m"),
         fmt(PAPER["campus_mean_error_m"]["lins_vins"], 2, " m")] +
        [cell("campus", m, "mean_position_error_m", 2, 1.0, " m") for m in MODES],
        ["campus", "map RMSE", fmt(PAPER["campus_map_rmse_m"]["lins"] * 100, 1, " cm"),
         fmt(PAPER["campus_map_rmse_m"]["lins_vins"] * 100, 2, " cm")] +
        [cell("campus", m, "map_rmse_m", 1, 100.0, " cm") for m in MODES],
        # Drift-free variant (vins_eval map_rmse_local_m: 20 m cubes aligned one by one); the
        # paper does not define its map RMSE, so both are shown.
        ["campus", "map RMSE, 20 m cubes aligned", "–", "–"] +
        [cell("campus", m, "map_rmse_local_m", 1, 100.0, " cm") for m in MODES],
        ["all", "classifier test accuracy", '<td colspan="2">' + fmt(PAPER["classifier_accuracy"] * 100, 1, " %") + "</td>",
         '<td colspan="3">' + fmt(acc * 100 if isinstance(acc, (int, float)) else None, 2, " %") + "</td>"],
    ]
    rep.table(["scenario", "metric", "paper LINS", "paper LINS+VINS", "ours LINS", "ours LINS+VINS", "ours LINS+foot"],
              rows, "paper")
    rep.p("“–”: not measured in this run (see below) or not reported by the paper. "
          "Relative error, mean position error: unaligned (vins_eval); ATE after SE(3) alignment.")

    rep.h3("Issue 7's bars, from the measured numbers")
    bars = evaluate_bars(runs)
    brow = []
    for b in bars:
        css = {"PASS": "pass", "FAIL": "fail"}.get(b["verdict"], "na")
        brow.append([html.escape(b["bar"]), _fmt_bar_value(b, b["measured"]), _fmt_bar_value(b, b["limit"]),
                     f'<td class="{css}" id="bar-{b["id"]}">{b["verdict"]}</td>', html.escape(b.get("note", ""))])
        rep.summary.append(f"bar {b['verdict']:4s} {b['bar']}: measured {_fmt_bar_value(b, b['measured'])}, "
                           f"limit {_fmt_bar_value(b, b['limit'])}" + (f" ({b['note']})" if b.get("note") else ""))
    rep.table(["bar", "measured", "limit", "verdict", "note"], brow, "bars")
    rep.write_text("bars.json", json.dumps(bars, indent=2, ensure_ascii=False) + "\n")

    rep.h3("All metrics")
    rows = []
    for scene in SCENES:
        for mode in MODES:
            r = runs.get(scene, {}).get(mode)
            if r is None:
                continue
            ev, sl = r["eval"] or {}, r["slam"] or {}
            status = sl.get("status", "–")
            if status == "failed":
                status = f"failed: {sl.get('failure_reason', '')}"
            rows.append([scene, MODE_LABEL[mode], html.escape(status), fmt(ev.get("relative_error_pct"), 1, " %"),
                         fmt(ev.get("ate_rmse_m"), 2), fmt(ev.get("mean_position_error_m"), 2),
                         fmt(ev.get("map_rmse_m") * 100 if isinstance(ev.get("map_rmse_m"), (int, float)) else None, 1),
                         fmt(sl.get("scan_ms_mean"), 1)])
            rep.summary.append(f"{scene:9s} {MODE_LABEL[mode]:28s} rel.err {fmt(ev.get('relative_error_pct'), 1)} %  "
                               f"ATE {fmt(ev.get('ate_rmse_m'), 2)} m  mean err {fmt(ev.get('mean_position_error_m'), 2)} m  "
                               f"map {fmt(ev.get('map_rmse_m'), 3)} m  status {sl.get('status', '–')}")
    rep.table(["scene", "mode", "status", "relative error", "ATE m", "mean error m", "map RMSE cm", "ms/scan"], rows)


def _failed(r):
    sl = (r or {}).get("slam") or {}
    return sl.get("status") == "failed"


def with_margin(lo, hi):
    """A top view's bounds: [lo, hi] (xy) grown by 15 m or 15 % of its larger side, whichever is more."""
    margin = max(15.0, 0.15 * float(np.max(hi - lo)))
    return lo - margin, hi + margin


def error_magnification(extent_m, max_error_m, share=0.04, at_least=5):
    """The factor (1, 2 or 5 times a power of ten) that draws the largest position error at about
    `share` of the plot's extent; None when the errors are visible as they are (below `at_least`)."""
    if not (max_error_m > 0) or not (extent_m > 0):
        return None
    k = share * extent_m / max_error_m
    if k < at_least:
        return None
    p = 10 ** math.floor(math.log10(k))
    return max(m * p for m in (1, 2, 5) if m * p <= k)


def fig_trajectories(rep, run, runs, scene):
    ests = {}
    truth = None
    for mode in MODES:
        r = runs.get(scene, {}).get(mode)
        if r is None:
            continue
        est = load_tum(os.path.join(r["dir"], "trajectory.tum"))
        if truth is None:
            truth = load_tum(os.path.join(r["dir"], "truth.tum"))
        if est is not None:
            ests[mode] = (r, est)
    # Where every run stays within a few decimetres of a long path, the top view shows one line:
    # a second panel draws truth + k (estimate - truth), so the shape of each run's error shows.
    errors = {}  # mode -> (true xy, estimate - truth xy) at the poses inside the truth's span
    if truth is not None:
        for mode, (r, est) in ests.items():
            m = matched_positions(est, truth)
            if m is not None:
                errors[mode] = (m[0][:, :2], m[1][:, :2] - m[0][:, :2])
    k = None
    if errors:
        extent = float(np.ptp(truth[:, 1:3], axis=0).max())
        k = error_magnification(extent, max(float(np.abs(e).max()) for _, e in errors.values()))
    if k is None:
        fig, ax = plt.subplots(figsize=(7, 5))
        axes = [ax]
    else:
        fig, axes = plt.subplots(1, 2, figsize=(13, 5))
        ax = axes[0]
    online_drawn = False
    for mode, (r, est) in ests.items():
        ax.plot(est[:, 1], est[:, 2], lw=1.2, color=MODE_COLOR[mode], label=MODE_LABEL[mode])
        closures = (((r.get("slam") or {}).get("loop_closure")) or {}).get("closures", 0)
        online = load_tum(os.path.join(r["dir"], "trajectory_online.tum")) if closures else None
        if online is not None:  # what the run estimated before its loop closures moved it
            ax.plot(online[:, 1], online[:, 2], lw=0.7, ls=":", color=MODE_COLOR[mode])
            online_drawn = True
        if _failed(r):
            ax.plot(est[-1, 1], est[-1, 2], "x", color=MODE_COLOR[mode], ms=10, mew=2)
            ax.annotate("failed", (est[-1, 1], est[-1, 2]), fontsize=8, color=MODE_COLOR[mode])
    if truth is not None:
        ax.plot(truth[:, 1], truth[:, 2], "k--", lw=1, label="truth")
    if not ests:
        plt.close(fig)
        rep.miss(f"{scene}: trajectories", "no readable trajectory.tum")
        return
    if k is not None:
        mag = axes[1]
        mag.plot(truth[:, 1], truth[:, 2], "k--", lw=1, label="truth")
        for mode, (tt, e) in errors.items():
            mag.plot(tt[:, 0] + k * e[:, 0], tt[:, 1] + k * e[:, 1], lw=1.0, color=MODE_COLOR[mode],
                     label=MODE_LABEL[mode])
        mag.set_title(f"horizontal error × {k:g}", fontsize=9)
    for a in axes:
        a.set_aspect("equal", adjustable="datalim")
        a.set_xlabel("x m")
        a.set_ylabel("y m")
        a.legend(fontsize=8)
    note = " Dotted: the online estimate before loop closure moved it." if online_drawn else ""
    if k is not None:
        note += (f" Right: truth + {k:g} × (estimate − truth) at each pose, so that errors of a few "
                 f"decimetres show (the axes are the truth's metres).")
    rep.fig(fig, f"traj_{scene}.png", f"{scene}: trajectories, top view (× where a run failed).{note}")


def fig_error_over_distance(rep, run, runs, scene):
    fig, ax = plt.subplots(figsize=(8, 4))
    drawn, dmax = [], 0.0
    for mode in MODES:
        r = runs.get(scene, {}).get(mode)
        if r is None:
            continue
        est = load_tum(os.path.join(r["dir"], "trajectory.tum"))
        truth = load_tum(os.path.join(r["dir"], "truth.tum"))
        if est is None or truth is None:
            rep.miss(f"{scene} {MODE_LABEL[mode]}: error over distance", "trajectory.tum or truth.tum unreadable")
            continue
        d, e = error_over_distance(est, truth)
        if d is None:
            rep.miss(f"{scene} {MODE_LABEL[mode]}: error over distance", "fewer than 2 poses inside the truth's span")
            continue
        ax.semilogy(d, np.maximum(e, 1e-3), color=MODE_COLOR[mode], lw=1.2, label=MODE_LABEL[mode])
        if _failed(r):
            ax.plot(d[-1], max(e[-1], 1e-3), "x", color=MODE_COLOR[mode], ms=10, mew=2)
        drawn.append(mode)
        dmax = max(dmax, d[-1])
    if not drawn:
        plt.close(fig)
        rep.miss(f"{scene}: error over distance", "no run with both trajectory.tum and truth.tum")
        return
    x = np.linspace(max(1.0, dmax / 200), dmax, 100)
    guides = [(5.0, "5 % of distance (issue bar)")] if scene == "corridor" else [(1.0, "1 % of distance")]
    if scene == "corridor":
        guides += [(PAPER["corridor_relative_error_pct"]["lins"], "paper LINS 46 %"),
                   (PAPER["corridor_relative_error_pct"]["lins_vins"], "paper LINS+VINS 15 %")]
    for k, (pct, label) in enumerate(guides):
        ax.semilogy(x, x * pct / 100, color="0.5", lw=0.8, ls=[":", "--", "-."][k % 3], label=label)
    ax.set_ylim(bottom=1e-2)
    ax.set_xlabel("distance travelled m (truth)")
    ax.set_ylabel("horizontal position error m")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    rep.fig(fig, f"error_distance_{scene}.png",
            f"{scene}: horizontal position error (estimate against the truth interpolated at its time, unaligned) "
            "over the distance travelled; × where a run failed.")


def fig_map(rep, run, runs, scene, max_points=60000):
    maps, truth = [], None
    for mode in MODES:
        r = runs.get(scene, {}).get(mode)
        if r is None:
            continue
        if truth is None:
            truth = load_tum(os.path.join(r["dir"], "truth.tum"))
        xyz, why = read_pcd(os.path.join(r["dir"], "map.pcd"), max_points)
        if xyz is None or len(xyz) == 0:
            rep.miss(f"{scene} {MODE_LABEL[mode]}: map", why or "empty map.pcd")
            continue
        maps.append((mode, xyz))
    if not maps:
        rep.miss(f"{scene}: map in top view", "no readable map.pcd")
        return
    if truth is not None:
        lo, hi = truth[:, 1:3].min(axis=0), truth[:, 1:3].max(axis=0)
    else:  # no truth: the first map's central 98 %
        lo, hi = np.percentile(maps[0][1][:, :2], 1, axis=0), np.percentile(maps[0][1][:, :2], 99, axis=0)
    lo, hi = with_margin(lo, hi)
    allz = np.concatenate([m[1][:, 2] for m in maps])
    zlo, zhi = np.percentile(allz, 2), np.percentile(allz, 98)
    aspect = (hi[1] - lo[1]) / max(hi[0] - lo[0], 1e-6)
    stacked = aspect < 0.5
    if stacked:  # long and thin (the corridor): panels stacked, full width
        fig, axes = plt.subplots(len(maps), 1, figsize=(9, len(maps) * (8 * aspect + 0.9)), squeeze=False)
        axes = axes[:, 0]
    else:
        fig, axes = plt.subplots(1, len(maps), figsize=(4.2 * len(maps), min(9, 4.2 * aspect + 0.8)), squeeze=False)
        axes = axes[0]
    sc = None
    for ax, (mode, xyz) in zip(axes, maps):
        inside = (xyz[:, 0] >= lo[0]) & (xyz[:, 0] <= hi[0]) & (xyz[:, 1] >= lo[1]) & (xyz[:, 1] <= hi[1])
        o = np.argsort(xyz[:, 2])
        sc = ax.scatter(xyz[o, 0], xyz[o, 1], c=np.clip(xyz[o, 2], zlo, zhi), s=0.15, cmap="viridis",
                        vmin=zlo, vmax=zhi, rasterized=True, linewidths=0)
        if truth is not None:
            ax.plot(truth[:, 1], truth[:, 2], color="r", lw=0.9, label="true trajectory")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        out_pct = 100.0 * (1 - inside.mean())
        ax.set_title(f"{MODE_LABEL[mode]}" + (f"\n{out_pct:.0f} % of points outside this view" if out_pct >= 1 else ""),
                     fontsize=9)
        ax.set_xlabel("x m")
        if stacked or ax is axes[0]:
            ax.set_ylabel("y m")
    if truth is not None:
        axes[0].legend(fontsize=7, loc="upper left")
    fig.colorbar(sc, ax=list(axes), shrink=0.8, label="z m")
    rep.fig(fig, f"map_{scene}.png",
            f"{scene}: map.pcd of each mode in top view (at most {max_points} points each, every k-th; colour = "
            "height), with the true trajectory; the view is the truth's extent plus a margin, the same for every mode.")


def fig_map_error(rep, run, runs, scene, mode="lins_vins", clip_cm=20.0):
    """Where the map is wrong: the points vins_eval --map-errors evaluated, coloured by their
    distance to the true surfaces (the map-RMSE bar's mode)."""
    r = runs.get(scene, {}).get(mode)
    if r is None:
        return
    path = os.path.join(r["dir"], "map_errors.csv")
    try:
        a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as e:
        rep.miss(f"{scene} {MODE_LABEL[mode]}: map errors", f"{path}: {e.__class__.__name__}")
        return
    if a.shape[0] == 0 or a.shape[1] != 4:
        rep.miss(f"{scene} {MODE_LABEL[mode]}: map errors", f"{path}: no x,y,z,d_m rows")
        return
    truth = load_tum(os.path.join(r["dir"], "truth.tum"))
    d_cm = 100.0 * a[:, 3]
    o = np.argsort(d_cm)  # the worst points drawn last, on top
    fig, ax = plt.subplots(figsize=(7, 5.5))
    sc = ax.scatter(a[o, 0], a[o, 1], c=np.minimum(d_cm[o], clip_cm), s=0.2, cmap="magma_r", vmin=0, vmax=clip_cm,
                    rasterized=True, linewidths=0)
    if truth is not None:
        ax.plot(truth[:, 1], truth[:, 2], color="c", lw=0.8, label="true trajectory")
        lo, hi = with_margin(truth[:, 1:3].min(axis=0), truth[:, 1:3].max(axis=0))  # as fig_map's view
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.legend(fontsize=7, loc="upper left")
    ax.set_aspect("equal")
    ax.set_xlabel("x m")
    ax.set_ylabel("y m")
    rmse = float(np.sqrt(np.mean(d_cm ** 2)))
    ax.set_title(f"{MODE_LABEL[mode]}: map RMSE {rmse:.2f} cm over {len(d_cm)} points", fontsize=9)
    fig.colorbar(sc, ax=ax, shrink=0.8, label=f"distance to the true surface, cm (clipped at {clip_cm:g})")
    rep.fig(fig, f"map_error_{scene}.png",
            f"{scene}: where the {MODE_LABEL[mode]} map is wrong — the points `vins_eval --map-errors` evaluated "
            f"(every k-th of map.pcd), coloured by their distance to the true scene surfaces.")


def fig_degeneracy(rep, run, runs, scene):
    r = runs.get(scene, {}).get("lins_vins")
    s = load_csv(os.path.join(r["dir"], "scans.csv")) if r else None
    if s is None or "t" not in s:
        rep.miss(f"{scene}: degeneracy eigenvalues", "no readable lins_vins/scans.csv")
        return
    eig = [n for n in s if n.startswith("eig")]
    if not eig:
        rep.miss(f"{scene}: degeneracy eigenvalues", "scans.csv has no eig_* columns")
        return
    fig, ax = plt.subplots(figsize=(8, 3))
    t = s["t"] - s["t"][0]
    for n in eig:
        ax.semilogy(t, np.maximum(s[n], 1e-6), lw=0.8, label=n)
    if "vins_active" in s:
        ax2 = ax.twinx()
        ax2.fill_between(t, 0, s["vins_active"], color="orange", alpha=0.2, step="post")
        ax2.set_ylim(0, 1.05)
        ax2.set_ylabel("VINS active")
    ax.set_xlabel("s")
    ax.legend(fontsize=7, ncol=3)
    rep.fig(fig, f"degeneracy_{scene}.png", f"{scene}: degeneracy eigenvalues over time, VINS activity shaded.")


def section_scene_figures(rep, run, runs):
    for scene in SCENES:
        rep.h3(f"{scene}")
        if scene not in runs:
            rep.miss(f"{scene}: all figures", f"no {run}/runs/{scene}")
            continue
        for mode in MODES:
            if mode not in runs[scene]:
                rep.miss(f"{scene} {MODE_LABEL[mode]}", "no run folder")
            elif _failed(runs[scene][mode]):
                sl = runs[scene][mode]["slam"]
                rep.p(f"{MODE_LABEL[mode]} failed after {sl.get('scans', '?')} of {sl.get('scans_in_sequence', '?')} "
                      f"scans: {sl.get('failure_reason', '')}; its curves end there.")
        for f in (fig_trajectories, fig_error_over_distance, fig_map, fig_map_error, fig_degeneracy):
            guarded(rep, f"{scene}: {f.__name__[4:].replace('_', ' ')}", f, rep, run, runs, scene)


def section_scenes(rep, run):
    runs = load_scene_runs(run)
    section_scene_tables(rep, run, runs)
    if runs:
        section_scene_figures(rep, run, runs)


def guarded(rep, what, fn, *args):
    """Runs one section or figure; an unexpected error becomes a 'missing' line, never a crash."""
    try:
        fn(*args)
    except Exception as e:  # noqa: BLE001  (the report must finish whatever one part does)
        plt.close("all")
        traceback.print_exc(file=sys.stderr)
        rep.miss(what, f"could not be drawn ({type(e).__name__}: {e})")


SECTIONS = {"dataset": section_dataset, "classifier": section_classifier, "gait_timeline": section_gait_timeline,
            "regressor": section_regressor, "route": section_route, "scenes": section_scenes}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", required=True, help="pipeline output folder")
    ap.add_argument("--out", required=True, help="report folder (created)")
    ap.add_argument("--dpi", type=int, default=110, help="PNG resolution")
    ap.add_argument("--sections", default=",".join(SECTIONS),
                    help="comma list of the sections to write, in this order (default: all): " + ", ".join(SECTIONS))
    a = ap.parse_args()
    chosen = [x.strip() for x in a.sections.split(",") if x.strip()]
    unknown = [x for x in chosen if x not in SECTIONS]
    if unknown:
        print(f"vins_report: error: --sections {a.sections}: unknown section '{unknown[0]}' "
              f"(one of {', '.join(SECTIONS)})", file=sys.stderr)
        return 2
    if not os.path.isdir(a.run):
        print(f"vins_report: error: --run {a.run}: folder not found", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    for f in os.listdir(a.out):  # figures of an earlier report here must not outlive their data
        if f.endswith(".png") and f.startswith(FIGURE_PREFIXES):
            os.remove(os.path.join(a.out, f))
    rep = Report(a.out, a.dpi)
    for name in SECTIONS:
        if name in chosen:
            guarded(rep, name.replace("_", " "), SECTIONS[name], rep, a.run)
    rep.write()
    print(f"report: {os.path.join(a.out, 'index.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
