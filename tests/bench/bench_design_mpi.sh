#!/bin/sh
# Issue 11's MPI benchmark: the study's 256-sample design of the David-like arm (examples/design_david_arm.json) by
# `nnm design` on 1 process x 1 thread, then under `mpirun -n 2` on 2 processes x 1 thread. Goals: 2 processes at least
# 1.7x faster, 1 process at most 60 s. Prints Google Benchmark JSON on stdout (real_time and cpu_time in seconds: on a
# loaded machine the CPU time is the better estimate of the idle wall time) and the ratio on stderr; checks that both
# runs found the same candidates. Under load the wall ratio says little: it also prints each rank's CPU time (its
# 'rank R evaluated ...' line) and the achievable speed-up, the one-process CPU time over the largest rank's.
# usage: tests/bench/bench_design_mpi.sh [BUILD_DIR] [SPEC]   (default build/release, examples/design_david_arm.json)
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/release}
spec=${2:-$root/examples/design_david_arm.json}
nnm=$build/server/nnm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# One thread per process: the ratio measures the hand-out over processes, not the threads.
python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); s["threads"] = 1; json.dump(s, open(sys.argv[2], "w"))' \
  "$spec" "$work/spec.json"
model=$root/meshes/david_arm/david_arm.json

run() {  # run NAME COMMAND...: "wall_s cpu_s" of COMMAND (cpu: user + system of it and every process it waited for)
  name=$1; shift
  python3 - "$work/$name" "$@" --model "$model" --spec "$work/spec.json" --out "$work/$name.json" <<'PY'
import resource, subprocess, sys, time
before = resource.getrusage(resource.RUSAGE_CHILDREN)
start = time.monotonic()
with open(sys.argv[1] + ".err", "w") as err:
    status = subprocess.run(sys.argv[2:], stdout=subprocess.DEVNULL, stderr=err).returncode
wall = time.monotonic() - start
after = resource.getrusage(resource.RUSAGE_CHILDREN)
if status != 0:
    sys.exit(open(sys.argv[1] + ".err").read())
print(wall, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
PY
}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
one=$(run one "$nnm" design)
two=$(run two mpirun --oversubscribe --allow-run-as-root -n 2 "$nnm" design)
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
python3 - "$work/one.json" "$work/two.json" "$one" "$two" "$load_before" "$load_after" "$work/two.err" <<'PY'
import json, sys, os, datetime, re
one, two = (json.load(open(p)) for p in sys.argv[1:3])
shares = [(int(r), int(t), int(c), float(s)) for r, t, c, s in
          re.findall(r"rank (\d+) evaluated (\d+) tasks \((\d+) continuations\) in ([0-9.]+) s CPU", open(sys.argv[7]).read())]
(t1, c1), (t2, c2) = (map(float, s.split()) for s in sys.argv[3:5])
same = one["candidates"] == two["candidates"]
def row(name, t, cpu, result):
    return {"name": name, "run_name": name, "run_type": "iteration", "iterations": 1, "real_time": t, "cpu_time": cpu,
            "time_unit": "s", "continuations": result["timing"]["evaluations"], "processes": result["timing"]["processes"],
            "best_score": result["candidates"][0]["score"] if result["candidates"] else -1}
print(json.dumps({"context": {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(), "host_name": os.uname().nodename,
                              "num_cpus": os.cpu_count(), "load_avg_before": sys.argv[5], "load_avg_after": sys.argv[6]},
                  "benchmarks": [row("BM_DesignStudyQuestion/processes:1/threads:1", t1, c1, one),
                                 row("BM_DesignStudyQuestion/processes:2/threads:1", t2, c2, two)]
                                + [{"name": f"BM_DesignStudyQuestion/processes:2/rank:{r}", "run_name": "rank share",
                                    "run_type": "iteration", "iterations": 1, "cpu_time": cpu, "time_unit": "s",
                                    "tasks": tasks, "continuations": cont} for r, tasks, cont, cpu in shares]}, indent=1))
largest = max((cpu for *_, cpu in shares), default=float("nan"))
print("rank CPU: " + ", ".join(f"rank {r} {cpu:.2f} s ({cont} continuations)" for r, _, cont, cpu in shares) +
      f"; achievable speed-up {c1 / largest:.2f}x (one-process CPU / largest rank CPU)", file=sys.stderr)
print(f"1 process: {t1:.1f} s wall, {c1:.1f} s CPU (goal <= 60 s); 2 processes: {t2:.1f} s wall, {c2:.1f} s CPU; "
      f"speed-up {t1 / t2:.2f}x (goal >= 1.7x); same candidates: {same}; load {sys.argv[5]} -> {sys.argv[6]}", file=sys.stderr)
sys.exit(0 if same else 1)
PY
