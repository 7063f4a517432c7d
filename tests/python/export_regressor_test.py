#!/usr/bin/env python3
"""Virtual-IMU regressor export check (issue 4): vins_train_regressor trains a tiny ResNet-GRU
on a small synthetic dataset (vins_synthetic_recordings + vins_dataset), then Python's
torch.jit.load reads the export, finds its metadata, and reproduces on the test windows the
RMSE that the C++ side wrote to M.json; models.yaml's sha256 matches hashlib; bad input
(an unknown gait, a missing dataset) exits with code 2 and writes no manifest."""
import hashlib
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import torch

BUILD = os.environ.get("VINS_BUILD_DIR", "build")
BIN = os.path.join(BUILD, "bin")


def run(args, **kw):
    return subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def main():
    for exe in ("vins_train_regressor", "vins_synthetic_recordings", "vins_dataset"):
        if not os.path.exists(os.path.join(BIN, exe)):
            print(f"SKIP: {exe} not built in {BIN}")
            return 0
    tmp = tempfile.mkdtemp(prefix="vimu_export_")
    rec, ds, out = (os.path.join(tmp, p) for p in ("rec", "ds.h5", "out"))
    r = run([os.path.join(BIN, "vins_synthetic_recordings"), "--out", rec, "--count", "6",
             "--duration", "40", "--rate", "200", "--segment", "10", "--seed", "3"])
    assert r.returncode == 0, r.stdout
    with open(os.path.join(tmp, "ds.yaml"), "w") as f:
        f.write("window: 40\nstride: 20\nsplit:\n  seed: 7\n  val_fraction: 0.2\n  test_fraction: 0.2\n")
    r = run([os.path.join(BIN, "vins_dataset"), "--config", os.path.join(tmp, "ds.yaml"),
             "--recordings", rec, "--out", ds])
    assert r.returncode == 0, r.stdout
    cfg = os.path.join(tmp, "vimu.yaml")
    with open(cfg, "w") as f:
        f.write("model: {channels: 8, blocks: 1, kernel: 3, downsample: 2, gru_hidden: 8}\n"
                "train: {epochs: 2, batch_size: 16, threads: 1, max_train_windows: 64, max_train_seconds: 0}\n"
                "ridge: {max_windows: 100}\n")
    metrics = os.path.join(tmp, "M.json")
    train = [os.path.join(BIN, "vins_train_regressor"), "--config", cfg, "--dataset", ds,
             "--out", out, "--metrics", metrics]
    r = run(train + ["--gait", "walk"])
    assert r.returncode == 0, r.stdout

    m = json.load(open(metrics))
    walk = m["per_gait"]["walk"]
    for method in ("model", "ridge", "mean"):
        for sensor in ("acc", "gyro"):
            for key in ("rmse", "m", "s", "nrmse", "rmse_axes"):
                assert key in walk[method][sensor], (method, sensor, key)

    extra = {"vins_metadata.json": ""}
    model = torch.jit.load(os.path.join(out, "virtual_imu_walk.pt"), _extra_files=extra)
    meta = json.loads(extra["vins_metadata.json"])
    assert meta["kind"] == "virtual_imu" and meta["gait"] == "walk", meta
    assert model.window == 40 and model.gait == "walk" and abs(model.rate_hz - 200) < 1e-9
    assert model.channels == "acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z"

    with h5py.File(ds, "r") as f:
        g = f["regressor/walk"]
        test = g["split"][:] == 2
        X = torch.from_numpy(g["X"][:][test])
        Y = g["Y"][:][test].astype(np.float64)
    with torch.no_grad():
        P = model(X).numpy().astype(np.float64)
    err = P - Y
    acc_rmse = np.sqrt(np.mean(err[..., :3] ** 2))
    gyro_rmse = np.sqrt(np.mean((np.degrees(err[..., 3:])) ** 2))
    acc_m = np.mean(err[..., :3])
    for name, py, cpp in (("acc rmse", acc_rmse, walk["model"]["acc"]["rmse"]),
                          ("gyro rmse", gyro_rmse, walk["model"]["gyro"]["rmse"]),
                          ("acc m", acc_m, walk["model"]["acc"]["m"])):
        assert abs(py - cpp) <= 1e-4 * max(1.0, abs(cpp)), f"{name}: python {py} vs C++ {cpp}"
    print(f"python reproduces C++ metrics: acc rmse {acc_rmse:.6f}, gyro rmse {gyro_rmse:.6f} deg/s")

    import yaml  # python3-yaml (Debian) is a dependency of the check only
    man = yaml.safe_load(open(os.path.join(out, "models.yaml")))
    assert man["window"] == 40 and man["channels"][0] == "acc_x", man
    entry = man["models"]["walk"]
    digest = hashlib.sha256(open(os.path.join(out, entry["file"]), "rb").read()).hexdigest()
    assert digest == entry["sha256"], (digest, entry)

    # train.init_from_pooled: the per-gait model starts from the pooled model's weights. With a
    # vanishing fine-tuning rate it stays the pooled model (only batch-norm statistics follow
    # the gait's windows), so both score nearly the same on the test windows, much closer than
    # the model trained from scratch above.
    ft_cfg, ft_out, ft_metrics = (os.path.join(tmp, p) for p in ("ft.yaml", "ft", "ft.json"))
    with open(ft_cfg, "w") as f:
        f.write("model: {channels: 8, blocks: 1, kernel: 3, downsample: 2, gru_hidden: 8}\n"
                "train: {epochs: 2, batch_size: 16, threads: 1, max_train_windows: 64, max_train_seconds: 0,\n"
                "        init_from_pooled: true, finetune_lr_scale: 1.0e-9}\n"
                "ridge: {max_windows: 100}\n")
    r = run([os.path.join(BIN, "vins_train_regressor"), "--config", ft_cfg, "--dataset", ds,
             "--out", ft_out, "--metrics", ft_metrics, "--gait", "walk"])
    assert r.returncode == 0, r.stdout
    ft = json.load(open(ft_metrics))
    assert ft["training"]["walk"]["init"] == "pooled" and "pooled" in ft["training"], ft["training"]
    fw = ft["per_gait"]["walk"]
    for sensor in ("acc", "gyro"):
        a, b = fw["model"][sensor]["rmse"], fw["pooled"][sensor]["rmse"]
        scratch = walk["model"][sensor]["rmse"]
        print(f"{sensor}: fine-tuned {a:.5f} pooled {b:.5f} scratch {scratch:.5f}")
        assert abs(a - b) <= 0.02 * b and abs(a - b) < 0.25 * abs(scratch - b), (sensor, a, b, scratch)
    assert os.path.exists(os.path.join(ft_out, "virtual_imu_pooled.pt"))
    print(f"init_from_pooled: walk starts as the pooled model (acc {fw['model']['acc']['rmse']:.5f})")

    bad_out = os.path.join(tmp, "bad")
    r = run(train[:-4] + ["--out", bad_out, "--gait", "trot"])
    assert r.returncode == 2 and "trot" in r.stdout, r.stdout
    r = run([os.path.join(BIN, "vins_train_regressor"), "--dataset", os.path.join(tmp, "nope.h5"),
             "--config", cfg, "--out", bad_out, "--gait", "walk"])
    assert r.returncode == 2, r.stdout
    assert not os.path.exists(os.path.join(bad_out, "models.yaml"))
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
