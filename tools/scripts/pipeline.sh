#!/usr/bin/env bash
# The demo pipeline (called by tools/demo.sh after install + build). Arguments: BIN OUT START_EPOCH.
# Each step writes under OUT; its log goes to OUT/logs/<step>.log. A step whose executable is not
# built is reported as "not available" in the summary (never faked).
set -euo pipefail
BIN="$1"; OUT="$2"; START="$3"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SEED="${VINS_DEMO_SEED:-1}"
# OpenBLAS's kernel pinned, so that every machine trains the same models (blas_kernel.sh).
OPENBLAS_CORETYPE="$(bash "$ROOT/tools/scripts/blas_kernel.sh")"
if [ -n "$OPENBLAS_CORETYPE" ]; then export OPENBLAS_CORETYPE; else unset OPENBLAS_CORETYPE; fi
echo "== OpenBLAS kernel: ${OPENBLAS_CORETYPE:-chosen by the CPU}"
mkdir -p "$OUT"/{logs,metrics,models,scenes,runs}
SUMMARY="$OUT/summary.txt"
lanes_failed=0
: > "$SUMMARY"

have() { [ -x "$BIN/$1" ]; }
step() {  # step NAME CMD...  (its line is printed whole when it ends: steps may run side by side)
  local name="$1"; shift
  local t0=$(date +%s)
  if "$@" > "$OUT/logs/$name.log" 2>&1; then
    local dt=$(( $(date +%s) - t0 ))
    printf '%-28s ok (%d s)\n' "$name" "$dt"
    echo "$name ok ${dt}s" >> "$SUMMARY"
  else
    local rc=$?
    printf '%-28s FAILED (exit %d, see %s)\n%s\n' "$name" "$rc" "$OUT/logs/$name.log" \
      "$(tail -5 "$OUT/logs/$name.log" | sed 's/^/    /')"
    echo "$name FAILED rc=$rc" >> "$SUMMARY"
    return $rc
  fi
}
skip() { printf '%-28s %s\n' "$1" "not available: $2"; echo "$1 not-available" >> "$SUMMARY"; }
# vins_simulate and vins_slam run on one thread each (vins_slam: the models on one thread), so the
# scenes' simulations and runs go side by side in lanes, one per core; each run has a core to
# itself, so the runtime it reports is one core's. VINS_DEMO_JOBS overrides (1: one after another).
JOBS="${VINS_DEMO_JOBS:-$(nproc 2>/dev/null || echo 1)}"
[ "$JOBS" -ge 1 ] 2>/dev/null || { echo "pipeline: VINS_DEMO_JOBS must be a positive integer, got '$JOBS'" >&2; exit 2; }

# VINS_DEMO_WORLD: clean (default, the shipped scenes) or go1 (the realistic Go1 motion of
# configs/sim/profiles/go1.yaml for the gait sessions, the route and every scene; docs/realism.md).
WORLD="${VINS_DEMO_WORLD:-clean}"
case "$WORLD" in
  clean) GAIT_SCENARIO="$ROOT/configs/sim/gait_sessions.yaml"; PROFILE_ARGS=(); SYNC_ARGS=() ;;
  go1) GAIT_SCENARIO="$ROOT/configs/sim/gait_sessions_go1.yaml"
       PROFILE_ARGS=(--profile "$ROOT/configs/sim/profiles/go1.yaml")
       SYNC_ARGS=(--sync-model "$ROOT/configs/sync/go1_profile.yaml") ;;
  *) echo "pipeline: VINS_DEMO_WORLD must be clean or go1, got '$WORLD'" >&2; exit 2 ;;
esac
echo "== world: $WORLD"
CLS_CFG="$ROOT/configs/gait_classifier.yaml"
REG_CFG="${VINS_DEMO_REGRESSOR_CONFIG:-$ROOT/configs/demo/virtual_imu.yaml}"
SCENES="${VINS_DEMO_SCENES:-corridor court campus}"

echo "== data: simulate gait sessions, build the dataset"
step simulate_sessions "$BIN/vins_simulate" --scenario "$GAIT_SCENARIO" --out "$OUT/sessions" --seed "$SEED"
step build_dataset "$BIN/vins_dataset" --config "$ROOT/configs/dataset.yaml" --recordings "$OUT/sessions" \
  --out "$OUT/dataset.h5" --metrics "$OUT/metrics/dataset.json" "${SYNC_ARGS[@]}"

echo "== train and export"
if have vins_train_classifier; then
  step train_classifier "$BIN/vins_train_classifier" --config "$CLS_CFG" --dataset "$OUT/dataset.h5" \
    --out "$OUT/models" --threads 1 --metrics "$OUT/metrics/classifier.json"
else skip train_classifier "vins_train_classifier not built"; fi
if have vins_train_regressor; then
  step train_regressors "$BIN/vins_train_regressor" --config "$REG_CFG" --dataset "$OUT/dataset.h5" \
    --gait all --out "$OUT/models" --metrics "$OUT/metrics/regressor.json"
else skip train_regressors "vins_train_regressor not built"; fi

echo "== VINS on the 350 m route"
if have vins_zupt && [ -f "$ROOT/configs/sim/route_350m.yaml" ]; then
  step simulate_route "$BIN/vins_simulate" --scenario "$ROOT/configs/sim/route_350m.yaml" --out "$OUT/route" --seed "$SEED" \
    "${PROFILE_ARGS[@]}"
  ROUTE_H5="$OUT/route/route_350m.h5"
  step vins_route_foot "$BIN/vins_zupt" --input "$ROUTE_H5" --config "$ROOT/configs/vins_sim_go1.yaml" \
    --out "$OUT/runs/route_foot.tum" --metrics "$OUT/metrics/vins_route_foot.json"
  # The foot IMU unit's calibration recording (route_350m.yaml `imu_calibration`), then the
  # route again with its scale / cross-axis matrices applied.
  if have vins_calibrate_imu && [ -f "$OUT/route/route_350m_imu_calibration.h5" ]; then
    step calibrate_foot_imu "$BIN/vins_calibrate_imu" --input "$OUT/route/route_350m_imu_calibration.h5" \
      --sensor foot --out "$OUT/route/foot_imu_calibration.yaml" \
      && step vins_route_foot_calibrated "$BIN/vins_zupt" --input "$ROUTE_H5" --config "$ROOT/configs/vins_sim_go1.yaml" \
        --imu-calibration "$OUT/route/foot_imu_calibration.yaml" --out "$OUT/runs/route_foot_calibrated.tum" \
        --metrics "$OUT/metrics/vins_route_foot_calibrated.json" || true
  fi
  if [ -f "$OUT/models/models.yaml" ]; then
    step vins_route_virtual "$BIN/vins_zupt" --input "$ROUTE_H5" --config "$ROOT/configs/vins_virtual_go1.yaml" --virtual-imu \
      --models "$OUT/models" --out "$OUT/runs/route_virtual.tum" --metrics "$OUT/metrics/vins_route_virtual.json" \
      || true
  fi
else skip vins_route "vins_zupt or route scenario not built"; fi

echo "== scenarios: LINS alone and with VINS"
if have vins_slam; then
  # One queue: the scenes' simulations first, then every (scene, mode) run and its evaluation. Each
  # of the JOBS lanes takes the next job no lane has taken (mkdir is atomic); a run first waits
  # for its scene's simulation, which a lane took before any run was taken, so nothing deadlocks.
  # (Not beside the training: OpenBLAS's threads wait on a busy core, and training took twice as
  # long beside a simulation.)
  jobs_=()
  declare -A sim_job=()  # scene -> the index of its simulation in the queue
  for scene in $SCENES; do sim_job[$scene]=${#jobs_[@]}; jobs_+=("simulate $scene -"); done
  for scene in $SCENES; do for mode in lins lins+vins lins+foot; do jobs_+=("slam $scene $mode"); done; done
  claims="$OUT/logs/.claims"
  rm -rf "$claims"; mkdir -p "$claims"
  simulate_scene() {  # writes .done when it ends, and .simulated too when it worked
    local cfg="$ROOT/configs/sim/$1.yaml" dir="$OUT/scenes/$1"
    mkdir -p "$dir"; rm -f "$dir/.done" "$dir/.simulated"
    if [ ! -f "$cfg" ]; then skip "simulate_$1" "no $cfg"
    elif step "simulate_$1" "$BIN/vins_simulate" --scenario "$cfg" --out "$dir" --seed "$SEED" "${PROFILE_ARGS[@]}"; then : > "$dir/.simulated"
    fi
    : > "$dir/.done"
  }
  scenario_run() {  # scenario_run SCENE MODE
    local cfg="$ROOT/configs/sim/$1.yaml" dir="$OUT/scenes/$1" name="${1}_${2//+/_}" seq run
    # The lane that took the simulation left its PID in the claim; if that lane is gone and the
    # simulation never ended (the lane was killed, or its shell stopped on an error), do not wait.
    local lane_pid="$claims/${sim_job[$1]}/lane"
    while [ ! -f "$dir/.done" ]; do
      if [ -f "$lane_pid" ] && ! kill -0 "$(cat "$lane_pid")" 2>/dev/null; then
        [ -f "$dir/.done" ] || break
      fi
      sleep 1
    done
    [ -f "$dir/.simulated" ] || { skip "slam_$name" "simulate_$1 did not finish"; return 0; }
    seq="$(ls "$dir"/*.h5 | head -1)"
    run="$OUT/runs/$1/${2//+/_}"
    step "slam_$name" "$BIN/vins_slam" --sequence "$seq" --config "$ROOT/configs/slam.yaml" \
      --mode "$2" --models "$OUT/models" --out "$run" --metrics "$run/slam.json" || true
    # A run that failed (e.g. LINS diverging in the court) still wrote its trajectory up to the
    # failure; it is evaluated over that part, and slam.json says it failed.
    # The map-RMSE bar's mode also keeps its per-point errors, for the report's map-error view.
    local map_errors=()
    [ "$2" = lins+vins ] && map_errors=(--map-errors "$run/map_errors.csv")
    if have vins_eval && [ -s "$run/trajectory.tum" ]; then
      step "eval_$name" "$BIN/vins_eval" --estimate "$run/trajectory.tum" --truth "$run/truth.tum" \
        --scene "$cfg" --map "$run/map.pcd" --metrics "$run/eval.json" "${map_errors[@]}" || true
    fi
  }
  scenario_lane() {
    local j kind scene mode
    for ((j = 0; j < ${#jobs_[@]}; ++j)); do
      mkdir "$claims/$j" 2>/dev/null || continue
      echo "$BASHPID" > "$claims/$j/lane.tmp" && mv "$claims/$j/lane.tmp" "$claims/$j/lane"  # whole or not at all
      read -r kind scene mode <<< "${jobs_[$j]}"
      if [ "$kind" = simulate ]; then simulate_scene "$scene"; else scenario_run "$scene" "$mode"; fi
    done
  }
  pids=()
  for ((lane = 0; lane < JOBS; ++lane)); do scenario_lane & pids+=($!); done
  for pid in "${pids[@]}"; do
    wait "$pid" || { echo "pipeline: a lane stopped early (exit $?): its job and any it had not taken yet did not run"; lanes_failed=1; }
  done
  rm -rf "$claims"
else skip scenarios "vins_slam not built"; fi

echo "== virtual foot IMU and gait timelines for the report"
# vins_infer on held-out gait sessions covering all four gaits (virtual vs real foot, Fig. 6); the
# scenario runs' gait timeline is the gaits.csv vins_slam --mode lins+vins wrote itself.
if have vins_infer && [ -f "$OUT/models/models.yaml" ]; then
  step virtual_imu_sessions /usr/bin/python3 "$ROOT/tools/report/run_virtual_imu.py" --bin "$BIN" --run "$OUT" || true
else skip virtual_imu_sessions "vins_infer or $OUT/models/models.yaml missing"; fi

echo "== report"
step report /usr/bin/python3 "$ROOT/tools/report/vins_report.py" --run "$OUT" --out "$OUT/report"
echo
cat "$OUT/report/summary.txt" 2>/dev/null || true
echo
echo "demo: wall time $(( $(date +%s) - START )) s; report: $OUT/report/index.html"
[ "$lanes_failed" = 0 ] || { echo "demo: a lane of the scenario runs stopped early (above)" >&2; exit 1; }
