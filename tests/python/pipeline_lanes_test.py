"""tools/scripts/pipeline.sh runs independent steps side by side (VINS_DEMO_JOBS): checked with stub
executables that only record what they were asked to do, so it takes seconds, not the demo's minutes.
- with one lane and with two, every scene is simulated once and every (scene, mode) run happens once,
  after its scene's simulation, and every step's line is printed whole;
- a step that stops the pipeline also stops the simulations running beside it (no simulator left);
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
# pause (so the lanes really overlap), the gait-session one returns at once; vins_slam fails when
# its sequence is not there yet.
SIMULATE = r"""#!/bin/bash
out=""; scen=""
while (($#)); do case "$1" in --out) out="$2"; shift;; --scenario) scen="$2";; esac; shift; done
echo "simulate $(basename "$scen" .yaml) $$" >> "$STUB_LOG"
case "$scen" in *gait_sessions*) exit 0;; esac
sleep "${STUB_SIM_S:-0.5}"
mkdir -p "$out" && : > "$out/sequence.h5"
"""
SLAM = r"""#!/bin/bash
seq=""; mode=""
while (($#)); do case "$1" in --sequence) seq="$2"; shift;; --mode) mode="$2"; shift;; esac; shift; done
[ -f "$seq" ] || { echo "no sequence $seq" >&2; exit 1; }
echo "slam $(basename "$(dirname "$seq")") $mode" >> "$STUB_LOG"
"""
OK = "#!/bin/bash\nexit 0\n"
# Fails once a scene's simulation has started beside it (at most 10 s later).
FAIL = r"""#!/bin/bash
for i in $(seq 100); do grep -q "^simulate corridor" "$STUB_LOG" 2>/dev/null && break; sleep 0.1; done
exit 3
"""


def make_bin(root, classifier=OK):
    b = os.path.join(root, "bin")
    os.makedirs(b)
    for name, text in {"vins_simulate": SIMULATE, "vins_slam": SLAM, "vins_dataset": OK,
                       "vins_train_classifier": classifier}.items():
        p = os.path.join(b, name)
        with open(p, "w") as f:
            f.write(text)
        os.chmod(p, 0o755)
    return b


def run(root, jobs, classifier=OK, sim_s="0.5"):
    b = make_bin(root, classifier)
    log = os.path.join(root, "stub.log")
    env = dict(os.environ, VINS_DEMO_JOBS=str(jobs), VINS_DEMO_SCENES=" ".join(SCENES), STUB_LOG=log,
               STUB_SIM_S=sim_s)
    p = subprocess.run(["bash", PIPELINE, b, os.path.join(root, "out"), "0"], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    calls = open(log).read().splitlines() if os.path.exists(log) else []
    return p, calls


def stopped_within(pid, seconds):
    """The process is gone, or a zombie (killed, not yet reaped by whoever adopted it)."""
    t_end = time.time() + seconds
    while time.time() < t_end:
        try:
            with open(f"/proc/{pid}/stat") as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            return True
        if state == "Z":
            return True
        time.sleep(0.1)
    return False


def check_every_step_once(jobs):
    with tempfile.TemporaryDirectory() as d:
        p, calls = run(d, jobs)
        assert p.returncode == 0, p.stdout
        sims = [c.split()[1] for c in calls if c.startswith("simulate")]
        assert sorted(sims) == sorted(["gait_sessions"] + SCENES), calls
        slams = sorted(c.split(None, 1)[1] for c in calls if c.startswith("slam"))
        assert slams == sorted(f"{s} {m}" for s in SCENES for m in MODES), calls
        # Whole lines: a step's name and its outcome on one line, never two steps' text mixed.
        for s in SCENES:
            assert re.search(rf"^simulate_{s} +ok \(\d+ s\)$", p.stdout, re.M), p.stdout
            for m in MODES:
                assert re.search(rf"^slam_{s}_{m.replace('+', '_')} +ok \(\d+ s\)$", p.stdout, re.M), p.stdout


def test_one_lane_and_two_run_every_step_once():
    check_every_step_once(1)
    check_every_step_once(2)


def test_a_failed_step_stops_the_simulations_beside_it():
    with tempfile.TemporaryDirectory() as d:
        t0 = time.time()
        p, calls = run(d, 2, classifier=FAIL, sim_s="30")
        # It returns at once: nothing beside it holds its output open until the 30 s simulations end.
        assert time.time() - t0 < 15, f"the pipeline took {time.time() - t0:.0f} s to stop"
        assert p.returncode == 3, p.stdout
        assert re.search(r"^train_classifier +FAILED \(exit 3", p.stdout, re.M), p.stdout
        pids = [int(c.split()[2]) for c in calls if c.startswith("simulate") and "gait_sessions" not in c]
        assert pids, f"no scene simulation had started: {calls}"
        for pid in pids:
            assert stopped_within(pid, 5.0), f"simulator {pid} still running 5 s after the pipeline stopped"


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
