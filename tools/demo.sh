#!/usr/bin/env bash
# The main job, end to end on the built-in simulated data:
#   simulate gait sessions -> build the dataset -> train the classifier and the four regressors
#   -> export -> simulate the scenarios -> run every mode -> evaluate -> report.
# Usage: tools/demo.sh [--out DIR]
# Environment: VINS_DEMO_SEED (simulation seed, default 1), VINS_DEMO_SCENES (default
# "corridor court campus"), VINS_DEMO_REGRESSOR_CONFIG (default configs/demo/virtual_imu.yaml),
# VINS_DEMO_JOBS (steps side by side, default the number of cores; 1: one after another).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/scripts/common.sh"

OUT="$VINS_ROOT/out/demo"
while (($#)); do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

start=$(date +%s)
vins_install_missing
vins_build
BIN="$VINS_BUILD/bin"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
exec bash "$VINS_ROOT/tools/scripts/pipeline.sh" "$BIN" "$OUT" "$start"
