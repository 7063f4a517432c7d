#!/usr/bin/env python3
"""Pipeline step for the report: runs `vins_infer` (the exported gait classifier and per-gait
virtual-IMU regressors) on a few recordings and writes what vins_report.py plots.

  run_virtual_imu.py --bin BIN --run OUT
      Test-split gait sessions (OUT/metrics/dataset.json; the models never trained on them)
      chosen greedily until all four gaits are covered (most windows of a missing gait first),
      at most --max-sessions. For each: OUT/virtual_imu/sessions/<name>.gaits.csv (the
      classifier's online gait timeline), <name>.foot.csv (the virtual foot IMU, torso clock) and
      <name>.json (recording, split, windows per gait, the command).
  The scenario runs need no step: vins_slam --mode lins+vins writes its own gaits.csv.

Exit codes: 0 ok, 1 a vins_infer run failed, 2 bad input (no models, no recordings).
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_io import GAITS, Recording, load_json  # noqa: E402


def write_json_atomic(path, obj):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix="." + os.path.basename(path))
    with os.fdopen(fd, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def choose_sessions(run, max_sessions):
    """[(name, path, split, windows per gait)] covering all gaits, test split first."""
    m = load_json(os.path.join(run, "metrics", "dataset.json"))
    cands = []
    if m:
        for r in m.get("recordings", []):
            path = os.path.join(run, "sessions", r["name"] + ".h5")
            if os.path.exists(path):
                cands.append((r["name"], path, r.get("split", "?"), r.get("windows", {})))
    else:  # no dataset metrics: the gaits from each recording's own labels, split unknown
        for path in sorted(glob.glob(os.path.join(run, "sessions", "*.h5"))):
            rec = Recording(path)
            if not rec.ok:
                continue
            g, _ = rec.true_gait_at(rec.torso_t)
            cands.append((os.path.splitext(os.path.basename(path))[0], path, "unknown",
                          {name: int((g == k).sum() // 200) for k, name in enumerate(GAITS)}))
    test = [c for c in cands if c[2] == "test"] or cands  # held-out first; else whatever exists
    chosen, missing = [], set(GAITS)
    while missing and len(chosen) < max_sessions:
        best = max((c for c in test if c not in chosen),
                   key=lambda c: (sum(1 for g in missing if c[3].get(g, 0) > 0),
                                  min((c[3].get(g, 0) for g in missing if c[3].get(g, 0) > 0), default=0)),
                   default=None)
        if best is None or not any(best[3].get(g, 0) > 0 for g in missing):
            break
        chosen.append(best)
        missing -= {g for g in GAITS if best[3].get(g, 0) > 0}
    return chosen, sorted(missing)


def vins_infer(binary, models, rec_path, gaits_csv, foot_csv=None):
    cmd = [binary, "--models", models, "--recording", rec_path, "--out", gaits_csv]
    if foot_csv:
        cmd += ["--virtual-imu", foot_csv]
    print("+ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd)
    return r.returncode, cmd


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True, help="folder with vins_infer")
    ap.add_argument("--run", required=True, help="pipeline output folder (OUT)")
    ap.add_argument("--max-sessions", type=int, default=3)
    a = ap.parse_args()
    binary = os.path.join(a.bin, "vins_infer")
    models = os.path.join(a.run, "models")
    if not os.access(binary, os.X_OK):
        print(f"run_virtual_imu: error: {binary}: not built", file=sys.stderr)
        return 2
    if not os.path.exists(os.path.join(models, "gait_classifier.pt")):
        print(f"run_virtual_imu: error: {models}/gait_classifier.pt: not found", file=sys.stderr)
        return 2
    failed = 0
    if not os.path.exists(os.path.join(models, "models.yaml")):
        print(f"run_virtual_imu: error: {models}/models.yaml: not found", file=sys.stderr)
        return 2
    chosen, missing = choose_sessions(a.run, a.max_sessions)
    if not chosen:
        print(f"run_virtual_imu: error: no gait sessions under {a.run}/sessions", file=sys.stderr)
        return 2
    if missing:
        print(f"run_virtual_imu: warning: no chosen session has {', '.join(missing)}", file=sys.stderr)
    out = os.path.join(a.run, "virtual_imu", "sessions")
    os.makedirs(out, exist_ok=True)
    for name, path, split, windows in chosen:
        rc, cmd = vins_infer(binary, models, path, os.path.join(out, name + ".gaits.csv"),
                             os.path.join(out, name + ".foot.csv"))
        failed += rc != 0
        if rc == 0:
            write_json_atomic(os.path.join(out, name + ".json"),
                              {"recording": os.path.abspath(path), "split": split, "windows": windows,
                               "command": cmd})
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
