"""Readers for what the pipeline writes, for vins_report.py. Every reader returns None (or an
empty result) on a missing or unreadable input and says why through `why` where it matters, so
the report can print a line instead of crashing; nothing here invents data.

Formats: TUM (evo's `t x y z qx qy qz qw`), CSV with a header row, PCD v0.7 (ASCII or binary,
fields x y z float32/float64, as vins::eval::WritePcd writes it), recording HDF5 (README
"Recording file (HDF5)").
"""
import csv
import json
import math
import os

import numpy as np

GAITS = ["walk", "run", "uphill", "downhill"]  # class index order (vins::Gait, dataset `classes`)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def load_tum(path):
    """(N, 8) array t x y z qx qy qz qw, or None."""
    try:
        a = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError):
        return None
    return a if a.size and a.shape[1] >= 8 else None


def load_csv(path):
    """dict column -> np.ndarray (float where every value parses, else str), or None."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError:
        return None
    if len(rows) < 2:
        return None
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if len(r) == len(header)]
    if not body:
        return None
    out = {}
    for k, name in enumerate(header):
        col = [r[k] for r in body]
        try:
            out[name] = np.array([float(v) if v != "" else np.nan for v in col])
        except ValueError:
            out[name] = np.array(col, dtype=object)
    return out


_PCD_TYPES = {("F", 4): "<f4", ("F", 8): "<f8", ("I", 1): "<i1", ("I", 2): "<i2", ("I", 4): "<i4",
              ("U", 1): "<u1", ("U", 2): "<u2", ("U", 4): "<u4", ("I", 8): "<i8", ("U", 8): "<u8"}


def read_pcd(path, max_points=None):
    """Returns (xyz float64 (N,3), why). xyz None with a reason when the file is missing, not a PCD,
    binary_compressed (not supported here) or truncated. max_points: keep every k-th point so at
    most that many remain (deterministic subsampling)."""
    try:
        f = open(path, "rb")
    except OSError as e:
        return None, f"{path}: {e.strerror}"
    with f:
        header = {}
        while True:
            line = f.readline()
            if not line:
                return None, f"{path}: header ends before DATA"
            s = line.decode("ascii", "replace").strip()
            if not s or s.startswith("#"):
                continue
            key, _, val = s.partition(" ")
            header[key.upper()] = val.split()
            if key.upper() == "DATA":
                break
        try:
            fields = header["FIELDS"]
            sizes = [int(v) for v in header["SIZE"]]
            types = header["TYPE"]
            counts = [int(v) for v in header.get("COUNT", ["1"] * len(fields))]
            n = int(header["POINTS"][0]) if "POINTS" in header else \
                int(header["WIDTH"][0]) * int(header.get("HEIGHT", ["1"])[0])
            data = header["DATA"][0].lower()
        except (KeyError, ValueError, IndexError):
            return None, f"{path}: incomplete PCD header"
        if not all(a in fields for a in ("x", "y", "z")):
            return None, f"{path}: no x y z fields"
        if data == "ascii":
            try:
                a = np.loadtxt(f, ndmin=2)
            except ValueError as e:
                return None, f"{path}: bad ASCII data ({e})"
            cols = []
            k = 0
            for name, c in zip(fields, counts):
                cols.append((name, k))
                k += c
            idx = dict(cols)
            if a.shape[0] < n or a.shape[1] < k:
                return None, f"{path}: {a.shape[0]} of {n} points"
            xyz = a[:n, [idx["x"], idx["y"], idx["z"]]].astype(np.float64)
        elif data == "binary":
            try:
                dt = np.dtype([(name, _PCD_TYPES[(t.upper(), s)], (c,)) if c > 1 else (name, _PCD_TYPES[(t.upper(), s)])
                               for name, s, t, c in zip(fields, sizes, types, counts)])
            except KeyError:
                return None, f"{path}: unsupported field type"
            raw = f.read(n * dt.itemsize)
            if len(raw) < n * dt.itemsize:
                return None, f"{path}: truncated ({len(raw) // dt.itemsize} of {n} points)"
            rec = np.frombuffer(raw, dtype=dt, count=n)
            xyz = np.stack([rec["x"], rec["y"], rec["z"]], axis=1).astype(np.float64)
        else:
            return None, f"{path}: DATA {data} not supported by the report (ascii, binary only)"
    xyz = xyz[np.all(np.isfinite(xyz), axis=1)]
    if max_points and len(xyz) > max_points:
        xyz = xyz[:: int(np.ceil(len(xyz) / max_points))]
    return xyz, ""


def interp_positions(truth, t):
    """Truth positions (TUM array) linearly interpolated at times t; NaN outside its span."""
    out = np.full((len(t), 3), np.nan)
    inside = (t >= truth[0, 0]) & (t <= truth[-1, 0])
    for k in range(3):
        out[inside, k] = np.interp(t[inside], truth[:, 0], truth[:, 1 + k])
    return out


def matched_positions(est, truth):
    """(truth, estimate) positions at the estimate's times inside the truth's span, the truth
    interpolated (as vins_eval does); None for fewer than 2."""
    g = interp_positions(truth, est[:, 0])
    ok = np.all(np.isfinite(g), axis=1)
    return (g[ok], est[ok, 1:4]) if ok.sum() >= 2 else None


def _travelled(p):
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])


def error_over_distance(est, truth):
    """(travelled m, horizontal error m) at the estimate's poses inside the truth's span:
    travelled = cumulative 3D path length of the matched truth, error = |p_est,xy - p_true,xy|
    unaligned (a run starts at the true pose)."""
    m = matched_positions(est, truth)
    if m is None:
        return None, None
    g, e = m
    return _travelled(g), np.linalg.norm(e[:, :2] - g[:, :2], axis=1)


def route_truth(h5_path, sensor):
    """The recording's true foot (sensor "foot") or torso ("torso") position as TUM-like rows
    [t, x, y, z] on that sensor's clock, t = offset + (1 + drift 1e-6) tau (README "Simulator");
    None without h5py, file or truth."""
    try:
        import h5py  # Debian python3-h5py
    except ImportError:
        return None
    if not os.path.exists(h5_path):
        return None
    try:
        with h5py.File(h5_path, "r") as h:
            tr = h["truth"]
            tau = np.asarray(tr["tau"][:], dtype=float)
            p = np.asarray(tr["p_w_foot" if sensor == "foot" else "p_w_torso"][:], dtype=float)
            off = float(tr.attrs[f"{sensor}_clock_offset_s"])
            drift = float(tr.attrs[f"{sensor}_clock_drift_ppm"])
    except (OSError, KeyError, ValueError):
        return None
    return np.column_stack([off + (1.0 + drift * 1e-6) * tau, p])


def error_over_distance_aligned(est, truth, align_m=0.8):
    """As error_over_distance, after the route protocol of vins_zupt (issue 5): the estimate's
    origin moved onto the truth's and its heading turned onto the truth's at the first sample
    align_m from the start (a foot VINS has no absolute heading); travelled is horizontal, as
    vins_zupt's distance_m."""
    m = matched_positions(est, truth)
    if m is None:
        return None, None
    g, e = m[0][:, :2], m[1][:, :2]
    dg, de = g - g[0], e - e[0]
    far = np.nonzero(np.linalg.norm(dg, axis=1) >= align_m)[0]
    if len(far) == 0:
        return None, None
    k = far[0]
    a = math.atan2(dg[k, 1], dg[k, 0]) - math.atan2(de[k, 1], de[k, 0])
    c, s_ = math.cos(a), math.sin(a)
    de = np.column_stack([c * de[:, 0] - s_ * de[:, 1], s_ * de[:, 0] + c * de[:, 1]])
    return _travelled(g), np.linalg.norm(de - dg, axis=1)


class Recording:
    """The parts of a recording HDF5 the report needs (torso/foot time axes on their clocks,
    foot samples, gait truth), read lazily with h5py. `why` says what is missing."""

    def __init__(self, path):
        self.path = path
        self.why = ""
        self.ok = False
        try:
            import h5py  # Debian python3-h5py
        except ImportError:
            self.why = "h5py not installed (python3-h5py)"
            return
        if not os.path.exists(path):
            self.why = f"{path}: not found"
            return
        try:
            with h5py.File(path, "r") as h:
                self.torso_t = np.asarray(h["torso/t"][:], dtype=float)
                self.foot_t = np.asarray(h["foot/t"][:], dtype=float) if "foot/t" in h else None
                self.foot_acc = np.asarray(h["foot/acc"][:], dtype=float) if "foot/acc" in h else None
                self.foot_gyro = np.asarray(h["foot/gyro"][:], dtype=float) if "foot/gyro" in h else None
                self.truth = {}
                if "truth" in h:
                    tr = h["truth"]
                    self.truth = {k: float(v) for k, v in tr.attrs.items()
                                  if isinstance(v, (float, int, np.floating, np.integer))}
                    if "tau" in tr and "gait" in tr:
                        self.truth_tau = np.asarray(tr["tau"][:], dtype=float)
                        self.truth_gait = np.asarray(tr["gait"][:], dtype=int)
                ev_t = np.asarray(h["gait_events/t"][:], dtype=float) if "gait_events/t" in h else np.zeros(0)
                ev_g = [g.decode() if isinstance(g, bytes) else str(g) for g in h["gait_events/gait"][:]] \
                    if "gait_events/gait" in h else []
                self.events = (ev_t, ev_g)
            self.ok = True
        except (OSError, KeyError, ValueError) as e:
            self.why = f"{path}: {e}"

    def foot_on_torso_clock(self, estimate=None):
        """(t_torso, acc, gyro, how): the foot samples with their times mapped to the torso clock,
        t_torso = (1 + drift·1e-6)·t_foot + offset (README), by the recording's true map, else by
        `estimate` = (offset_s, drift_ppm) (vins_dataset's synchronization); None when neither."""
        if self.foot_t is None or self.foot_acc is None or self.foot_gyro is None:
            return None
        if "foot_to_torso_offset_s" in self.truth and "foot_to_torso_drift_ppm" in self.truth:
            off, drift, how = self.truth["foot_to_torso_offset_s"], self.truth["foot_to_torso_drift_ppm"], "true clock map"
        elif estimate is not None:
            off, drift, how = estimate[0], estimate[1], "estimated clock map (vins_dataset)"
        else:
            return None
        return (1.0 + drift * 1e-6) * self.foot_t + off, self.foot_acc, self.foot_gyro, how

    def true_gait_at(self, t_torso):
        """(gait index per time (-1 unknown), source): truth/gait on τ mapped to the torso clock
        (t = (1 + drift·1e-6)·τ + offset), else the controller's gait events (step function)."""
        t_torso = np.asarray(t_torso, dtype=float)
        if getattr(self, "truth_gait", None) is not None and "torso_clock_offset_s" in self.truth:
            t_truth = (1.0 + self.truth.get("torso_clock_drift_ppm", 0.0) * 1e-6) * self.truth_tau + \
                self.truth["torso_clock_offset_s"]
            i = np.clip(np.searchsorted(t_truth, t_torso, side="right") - 1, 0, len(t_truth) - 1)
            g = self.truth_gait[i].copy()
            g[(t_torso < t_truth[0]) | (t_torso > t_truth[-1])] = -1
            return g, "truth/gait"
        ev_t, ev_g = self.events
        if len(ev_t) == 0:
            return np.full(len(t_torso), -1), "none"
        idx = np.array([GAITS.index(g) if g in GAITS else -1 for g in ev_g])
        i = np.searchsorted(ev_t, t_torso, side="right") - 1
        g = np.where(i >= 0, idx[np.clip(i, 0, len(idx) - 1)], -1)
        return g, "gait_events"
