#!/bin/sh
# Issue 10's modes speed against an earlier build: `nnm modes` of candidate 1 (all generators, defaults) and of the
# 7-DOF fixture (iiwa 14, preset "bent", 2 J, 40 points) by two nnm binaries, alternated in one go, RUNS times each;
# prints wall and CPU seconds per run and each run's points and stop reasons.
# Usage: sh tests/bench/compare_modes_builds.sh OLD_NNM NEW_NNM [RUNS]
set -eu
old=$1 new=$2 runs=${3:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
summary() {  # points and stop reasons of a result file
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); g=d['generators']; print(sum(len(x['points']) for x in g), 'points:', ' '.join(x['stop_reason'] for x in g))" "$1"
}
run() {  # label binary case
  label=$1 binary=$2 name=$3
  case $name in
    candidate1) set -- --model "$root/meshes/david_arm/david_arm.json" --preset "candidate 1" ;;
    iiwa) set -- --model "$root/tests/fixtures/iiwa14_elastic.json" --preset bent --max-energy 2 --max-points 40 ;;
  esac
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$binary" modes "$@" --out "$out/result.json" >/dev/null 2>&1
  read -r wall user sys < "$out/time"
  printf '%-4s %-10s wall %5.2f s  cpu %5.2f s  %s\n' "$label" "$name" "$wall" "$(awk "BEGIN { print $user + $sys }")" \
    "$(summary "$out/result.json")"
}
for i in $(seq "$runs"); do
  for case_name in candidate1 iiwa; do
    run old "$old" "$case_name"
    run new "$new" "$case_name"
  done
  echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
done
