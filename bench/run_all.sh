#!/usr/bin/env bash
# Every benchmark in one command (make bench): sets up if needed, installs the
# benchmark extra (requirements/bench.txt, PettingZoo) into .venv, runs each bench,
# keeps its output in bench/results/<stamp>/<bench>.txt and its JSON line in
# <bench>.json, then rewrites the tables of docs/performance.md from them
# (bench/report.py). 6 to 9 minutes here (7 min 22 s for 20261213-212511).
# Usage: bench/run_all.sh [--quick]   (--quick: fewer seeds, steps and ticks; a smoke run)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_all.sh: unknown option '$arg' (allowed: --quick)" >&2; exit 2 ;;
  esac
done
scripts/setup.sh
# shellcheck disable=SC1091
. ./env.sh
python -m pip install --quiet --disable-pip-version-check -r requirements/bench.txt \
  -c requirements/lock.txt 2> >(grep -v '^WARNING: Location' >&2)
out=${BENCH_OUT:-$root/bench/results/$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
if [ "$quick" = 1 ]; then
  seeds=2 steps=5000 pz=300 ticks=3 counts=4 groups=12:6 repeats=1 floor_ticks=50
else
  seeds=12 steps=50000 pz=2000 ticks=20 counts=4,10,30,60 groups=60:30,200:50@64x64x50
  repeats=5 floor_ticks=500
fi
run() {  # run NAME ARGS...: one bench, its output kept, its last line as JSON
  local name=$1
  shift
  echo "== $name: python $*" | tee "$out/$name.txt"
  python "$@" | tee -a "$out/$name.txt"
  tail -n 1 "$out/$name.txt" > "$out/$name.json"
}
run headless bench/bench_headless.py --seeds "$seeds" --ticks "$ticks" --parts
run headless_gc bench/bench_headless.py --gc --ticks "$ticks"
if [ "$quick" = 1 ]; then
  run headless_per_tick bench/bench_headless.py --per-tick --ticks "$ticks"
else
  run headless_per_tick bench/bench_headless.py --per-tick
fi
run pettingzoo bench/bench_pettingzoo.py --steps "$pz" --ours-steps "$steps"
run world bench/bench_world.py --steps "$steps"
run predator bench/bench_predator.py --seeds "$seeds"
run team_formation bench/bench_team_formation.py --repeats "$repeats"
run ros_ticks bench/bench_ros_ticks.py --seeds 3
run first_ticks bench/bench_first_ticks.py
run ros_sweep bench/bench_ros_ticks.py --sweep --counts "$counts" --groups "$groups"
run protocol_floor bench/bench_protocol_floor.py --ticks "$floor_ticks" --payload paper,raw
python bench/report.py "$out" --doc docs/performance.md
echo "run_all.sh: results in $out; tables written to docs/performance.md"
