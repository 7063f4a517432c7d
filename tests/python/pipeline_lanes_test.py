"""tools/scripts/pipeline.sh runs independent steps side by side (VINS_DEMO_JOBS): checked with stub
executables that only record what they were asked to do, so it takes seconds, not the demo's minutes.
- with one lane and with two, every scene is simulated once and every (scene, mode) run happens once,
  after its scene's simulation, and is evaluated once (lins+vins with its per-point map errors), and
  every step's line is printed whole;
- a scene whose simulation fails has its runs reported as not available; the other scenes run;
- so does a scene whose simulation's lane was killed: the runs do not wait for it, and the pipeline
  ends with exit code 1 saying a lane stopped;
- VINS_DEMO_WORLD=go1 simulates the realistic gait sessions and every scene with the Go1 profile;
  another value is refused with exit code 2;
- a VINS_DEMO_JOBS that is not a positive integer is refused with exit code 2, naming it."""
import os
import re
import subprocess
import tempfile
import time

SRC = os.environ.get("VINS_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PIPELINE = os.path.join(SRC, "tools", "scripts", "pipeline.sh")
SCENES = ["corridor", "court"]
MODES = ["lins", "lins+vins", "lins+foot"]

# The stubs log one line per call to $STUB_LOG. The scene simulator writes its sequence after a
# pause, the gait-session one returns at once; vins_slam fails when its sequence is not there yet.
SIMULATE = r"""#!/bin/bash
out=""; scen=""; prof=""
while (($#)); do case "$1" in --out) out="$2"; shift;; --scenario) scen="$2";; --profile) prof=" $(basename "$2")";; esac; shift; done
echo "simulate $(basename "$scen" .yaml)$prof" >> "$STUB_LOG"
case "$scen" in *gait_sessions*) exit 0;; esac
# The court takes longer: with two lanes, the other lane reaches the court's runs while it is simulated.
case "$scen" in *court*) sleep 1.5;; *) sleep 0.2;; esac
[ "$(basename "$scen" .yaml)" = "$STUB_FAIL_SCENE" ] && exit 4
# A lane killed mid-simulation (its shell is this stub's parent), as a kill or the OOM killer would.
[ "$(basename "$scen" .yaml)" = "$STUB_KILL_SCENE" ] && kill -9 "$PPID"
mkdir -p "$out" && : > "$out/sequence.h5"
"""
SLAM = r"""#!/bin/bash
seq=""; mode=""; out=""
while (($#)); do case "$1" in --sequence) seq="$2"; shift;; --mode) mode="$2"; shift;; --out) out="$2"; shift;; esac; shift; done
[ -f "$seq" ] || { echo "no sequence $seq" >&2; exit 1; }
echo "slam $(basename "$(dirname "$seq")") $mode" >> "$STUB_LOG"
mkdir -p "$out" && echo "0 0 0 0 0 0 0 1" > "$out/trajectory.tum"
"""
# vins_eval logs the run it evaluated (scene/mode from --estimate's path) and whether it was asked
# for the per-point map errors.
EVAL = r"""#!/bin/bash
est=""; errs=no
while (($#)); do case "$1" in --estimate) est="$2"; shift;; --map-errors) errs=yes; shift;; esac; shift; done
run="$(dirname "$est")"
echo "eval $(basename "$(dirname "$run")") $(basename "$run") $errs" >> "$STUB_LOG"
"""
OK = "#!/bin/bash\nexit 0\n"
def make_bin(root):
    b = os.path.join(root, "bin")
    os.makedirs(b)
    for name, text in {"vins_simulate": SIMULATE, "vins_slam": SLAM, "vins_eval": EVAL, "vins_dataset": OK,
                       "vins_train_classifier": OK}.items():
        p = os.path.join(b, name)
        with open(p, "w") as f:
            f.write(text)
        os.chmod(p, 0o755)
    return b


def run(root, jobs, fail_scene="", kill_scene="", world=None):
    b = make_bin(root)
    log = os.path.join(root, "stub.log")
    env = dict(os.environ, VINS_DEMO_JOBS=str(jobs), VINS_DEMO_SCENES=" ".join(SCENES), STUB_LOG=log,
               STUB_FAIL_SCENE=fail_scene, STUB_KILL_SCENE=kill_scene)
    env.pop("VINS_DEMO_WORLD", None)
    if world is not None:
        env["VINS_DEMO_WORLD"] = world
    p = subprocess.run(["bash", PIPELINE, b, os.path.join(root, "out"), "0"], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    calls = open(log).read().splitlines() if os.path.exists(log) else []
    return p, calls


def check_every_step_once(jobs):
    with tempfile.TemporaryDirectory() as d:
        p, calls = run(d, jobs)
        assert p.returncode == 0, p.stdout
        sims = [c.split()[1] for c in calls if c.startswith("simulate")]
        assert sorted(sims) == sorted(["gait_sessions"] + SCENES), calls
        slams = sorted(c.split(None, 1)[1] for c in calls if c.startswith("slam"))
        assert slams == sorted(f"{s} {m}" for s in SCENES for m in MODES), calls
        # Every run is evaluated once; only lins+vins (the map-RMSE bar's mode) keeps its map errors.
        evals = sorted(c.split(None, 1)[1] for c in calls if c.startswith("eval"))
        assert evals == sorted(f"{s} {m.replace('+', '_')} {'yes' if m == 'lins+vins' else 'no'}"
                               for s in SCENES for m in MODES), calls
        assert not os.path.exists(os.path.join(d, "out", "logs", ".claims")), "the lanes' claims were left behind"
        # Whole lines: a step's name and its outcome on one line, never two steps' text mixed.
        for s in SCENES:
            assert re.search(rf"^simulate_{s} +ok \(\d+ s\)$", p.stdout, re.M), p.stdout
            for m in MODES:
                assert re.search(rf"^slam_{s}_{m.replace('+', '_')} +ok \(\d+ s\)$", p.stdout, re.M), p.stdout


def test_one_lane_and_two_run_every_step_once():
    check_every_step_once(1)
    check_every_step_once(2)


def test_a_scene_that_was_not_simulated_is_not_run():
    with tempfile.TemporaryDirectory() as d:
        p, calls = run(d, 2, fail_scene="court")
        assert p.returncode == 0, p.stdout
        assert re.search(r"^simulate_court +FAILED \(exit 4", p.stdout, re.M), p.stdout
        slams = sorted(c.split(None, 1)[1] for c in calls if c.startswith("slam"))
        assert slams == sorted(f"corridor {m}" for m in MODES), calls
        for m in MODES:
            assert re.search(rf"^slam_court_{m.replace('+', '_')} +not available: simulate_court did not finish$",
                             p.stdout, re.M), p.stdout


def test_a_lane_killed_mid_simulation_is_not_waited_for():
    with tempfile.TemporaryDirectory() as d:
        t0 = time.monotonic()
        p, calls = run(d, 2, kill_scene="court")
        elapsed = time.monotonic() - t0
        # The other lane did everything else, reported the court's runs, and the pipeline said so.
        assert p.returncode == 1, p.stdout
        assert "a lane stopped early (exit 137)" in p.stdout, p.stdout
        slams = sorted(c.split(None, 1)[1] for c in calls if c.startswith("slam"))
        assert slams == sorted(f"corridor {m}" for m in MODES), calls
        for m in MODES:
            assert re.search(rf"^slam_court_{m.replace('+', '_')} +not available: simulate_court did not finish$",
                             p.stdout, re.M), p.stdout
        assert elapsed < 30, f"the pipeline waited {elapsed:.0f} s for a lane that was gone"


def test_the_go1_world_simulates_everything_with_the_profile():
    with tempfile.TemporaryDirectory() as d:
        p, calls = run(d, 2, world="go1")
        assert p.returncode == 0, p.stdout
        sims = sorted(c.split(None, 1)[1] for c in calls if c.startswith("simulate"))
        # the gait sessions of the realistic file; every scene with the Go1 profile
        assert sims == sorted(["gait_sessions_go1"] + [f"{s} go1.yaml" for s in SCENES]), calls
    with tempfile.TemporaryDirectory() as d:
        p, calls = run(d, 1, world="mars")
        assert p.returncode == 2 and "VINS_DEMO_WORLD must be clean or go1, got 'mars'" in p.stdout, p.stdout


def test_jobs_must_be_a_positive_integer():
    for bad in ("abc", "0"):
        with tempfile.TemporaryDirectory() as d:
            p, calls = run(d, bad)
            assert p.returncode == 2, (bad, p.stdout)
            assert f"VINS_DEMO_JOBS must be a positive integer, got '{bad}'" in p.stdout, p.stdout
            assert calls == [], calls


if __name__ == "__main__":
    for name, fn in list(globals().items()):
        if name.startswith("test_") and callable(fn):
            fn()
            print("ok", name)
