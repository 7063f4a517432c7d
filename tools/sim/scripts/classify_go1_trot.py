#!/usr/bin/env python3
"""A gait classifier export against the real Go1 trot (issue 24); prints JSON.

  python3 tools/sim/scripts/classify_go1_trot.py --models DIR [--bin build/bin] [--real ../shared/data/real] [--out M.json]

go1_trot is a flat floor and one steady trot (labelled `walk` in seed 000's classes): imports
its torso IMU with configs/import/go1_trot.yaml, resampled to the model's rate (vins_import_csv
--rate-hz; 400 -> 200 Hz), runs vins_infer with a window every 0.25 s (1 s windows), and counts
the windows per gait twice: each window's most probable gait, and the timeline vins_infer writes
(majority vote and hysteresis, what a deployed robot uses). Bar: >= 90 % of the windows in one
flat gait (walk or run), <= 5 % in a slope gait (uphill, downhill). Exit 0 when it ran (the bar
is in the JSON), 2 for bad input, 3 when the real data is absent (skipped, said on stderr).
"""
import argparse
import collections
import csv
import json
import os
import subprocess
import sys
import tempfile

GAITS = ("walk", "run", "uphill", "downhill")
FLAT, SLOPE = ("walk", "run"), ("uphill", "downhill")


def shares(labels):
    n = len(labels)
    c = collections.Counter(labels)
    counts = {g: c.get(g, 0) for g in GAITS}
    best = max(FLAT, key=lambda g: counts[g])
    flat_share = counts[best] / n
    slope_share = sum(counts[g] for g in SLOPE) / n
    return {"windows": n, "counts": counts, "flat_gait": best, "flat_share": flat_share,
            "slope_share": slope_share, "pass": flat_share >= 0.9 and slope_share <= 0.05}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "../../.."))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--models", required=True, help="folder with gait_classifier.pt")
    ap.add_argument("--bin", default=os.path.join(root, "build", "bin"))
    ap.add_argument("--real", default=os.path.normpath(os.path.join(root, "../shared/data/real")))
    ap.add_argument("--rate-hz", type=float, default=200.0, help="the model's input rate")
    ap.add_argument("--out", help="also write the JSON here")
    a = ap.parse_args()
    csv_path = os.path.join(a.real, "go1_trot", "go1_trot_torso.csv")
    if not os.path.isfile(csv_path):
        print(f"skipped: {csv_path} is absent", file=sys.stderr)
        return 3
    model = os.path.join(a.models, "gait_classifier.pt")
    if not os.path.isfile(model):
        print(f"error: {model}: no gait classifier export there", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        rec, gaits = os.path.join(tmp, "go1_trot.h5"), os.path.join(tmp, "gaits.csv")
        steps = [
            [os.path.join(a.bin, "vins_import_csv"), "--config", os.path.join(root, "configs/import/go1_trot.yaml"),
             "--torso", csv_path, "--out", rec, "--rate-hz", str(a.rate_hz), "--gait", "walk",
             "--source", "go1_trot (Cerberus2.0 via mrsp/serow)"],
            [os.path.join(a.bin, "vins_infer"), "--models", a.models, "--recording", rec, "--out", gaits,
             "--stride", str(int(round(0.25 * a.rate_hz)))],
        ]
        for cmd in steps:
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                print(f"error: {' '.join(cmd)} exited {r.returncode}: {r.stderr[-800:]}", file=sys.stderr)
                return 2 if r.returncode == 2 else 1
        rows = list(csv.DictReader(open(gaits)))
    per_window = [max(GAITS, key=lambda g: float(row["p_" + g])) for row in rows]
    timeline = [row["gait"] for row in rows]
    res = {"recording": os.path.relpath(csv_path, a.real), "models": os.path.abspath(a.models),
           "window_s": 1.0, "hop_s": 0.25,
           "per_window": shares(per_window), "timeline": shares(timeline),
           "misread_windows_t_s": [float(row["t"]) for row, g in zip(rows, per_window) if g in SLOPE]}
    text = json.dumps(res, indent=2)
    print(text)
    if a.out:
        with open(a.out + ".tmp", "w") as f:
            f.write(text + "\n")
        os.replace(a.out + ".tmp", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
