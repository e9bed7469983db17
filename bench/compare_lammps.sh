#!/usr/bin/env bash
# The shared benchmark, side by side with its peer in one sitting on one machine:
# LAMMPS (Debian package lammps) on 1 and 2 MPI ranks, scarp on 1 and 2 threads.
# Prints particle-steps per second of each and the ratios the engine issue asks for.
#   bench/compare_lammps.sh [steps]      (default 20000, the shared case)
# SCARP_BENCH_REPEATS=N (default 3) runs every configuration N times, interleaved, and keeps the
# best rate of each: on a shared host the best of a few runs is the one least disturbed by the
# neighbours, and the four configurations are treated alike.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-20000}
shared=${SCARP_SHARED:-../shared/bench}
[ -f "$shared/bed30k.csv" ] || { echo "compare_lammps: $shared/bed30k.csv not found (set SCARP_SHARED)" >&2; exit 2; }
if ! command -v lmp >/dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq lammps openmpi-bin >&2
fi
scripts/setup.sh release >&2
work=$(mktemp -d)
cp "$shared"/* "$work/"
n=$(($(wc -l < "$shared/bed30k.csv") - 1))
lmp_rate() {  # ranks
  local out
  if [ "$1" -eq 1 ]; then
    out=$(cd "$work" && lmp -in bench2d.in -log none -var steps "$steps")
  else
    out=$(cd "$work" && mpirun --allow-run-as-root -np "$1" lmp -in bench2d.in -log none -var steps "$steps")
  fi
  local t
  t=$(echo "$out" | sed -n 's/^Loop time of \([0-9.e+-]*\) on .*/\1/p' | tail -1)
  python3 -c "print($n * $steps / $t)"
}
# Each run's JSON goes to a file, parsed after the run: a pipeline starts every process at
# once, and the parser's start-up (a third of a second of CPU behind a pyenv shim) took a core
# from the run while its thread governor made its first decision (a false switch to one
# thread and back: 2/1 threads 1.64 where the same binary gives 1.75 alone).
scarp_rate() {  # threads
  build/release/scarp bench --bed "$shared/bed30k.csv" --steps "$steps" --threads "$1" --json > "$work/run.json"
  python3 -c "import json,sys; d=json.load(sys.stdin); print(d['particle_steps_per_s'], d['mean_contacts'], d['peak_rss_bytes_per_particle'])" < "$work/run.json"
}
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p')"
repeats=${SCARP_BENCH_REPEATS:-3}
best() { python3 -c "import sys; print(max(map(float, sys.argv[1:])))" "$@"; }
l1=0; l2=0; s1=0; s2=0; m1=0; m2=0; pairs=""
for r in $(seq "$repeats"); do
  a=$(lmp_rate 1); echo "run $r: lammps 1 rank:   $a particle-steps/s"; l1=$(best "$l1" "$a")
  a=$(lmp_rate 2); echo "run $r: lammps 2 ranks:  $a particle-steps/s"; l2=$(best "$l2" "$a")
  read -r a c1 m <<<"$(scarp_rate 1)"; echo "run $r: scarp 1 thread:  $a particle-steps/s (contacts/disk $c1, peak RSS $m B/particle)"
  s1=$(best "$s1" "$a"); m1=$(best "$m1" "$m"); b1=$a
  read -r a c2 m <<<"$(scarp_rate 2)"; echo "run $r: scarp 2 threads: $a particle-steps/s (contacts/disk $c2, peak RSS $m B/particle)"
  s2=$(best "$s2" "$a"); m2=$(best "$m2" "$m")
  pairs="$pairs $(python3 -c "print($a / $b1)")"
done
# the stages' overheads: the fault stage on the same bed (scarp bench --case fault), against
# the bed case of the same sitting
fault_rate() {  # threads
  build/release/scarp bench --bed "$shared/bed30k.csv" --case fault --threads "$1" --json > "$work/run.json"
  python3 -c "import json,sys; print(json.load(sys.stdin)['particle_steps_per_s'])" < "$work/run.json"
}
f1=0; f2=0
for r in $(seq "$repeats"); do
  a=$(fault_rate 1); echo "run $r: scarp fault case 1 thread:  $a particle-steps/s"; f1=$(best "$f1" "$a")
  a=$(fault_rate 2); echo "run $r: scarp fault case 2 threads: $a particle-steps/s"; f2=$(best "$f2" "$a")
done
echo "best of $repeats: lammps 1 rank $l1, 2 ranks $l2; scarp 1 thread $s1, 2 threads $s2 particle-steps/s"
python3 -c "import sys; f1, f2, s1, s2 = map(float, sys.argv[1:]); print(f'fault case / bed case: {f1 / s1:.2f} at 1 thread, {f2 / s2:.2f} at 2 threads  (target >= 0.85)')" "$f1" "$f2" "$s1" "$s2"
# the 2-thread/1-thread ratio of each run (its two timings a few seconds apart) and the median:
# on a host whose cores change speed with the neighbours' load this pairs like with like
python3 -c "import statistics, sys; r = list(map(float, sys.argv[1:])); print('scarp 2 threads / 1 thread, run by run: ' + ' '.join('%.2f' % x for x in r) + '  (median %.2f)' % statistics.median(r))" $pairs
python3 - "$l1" "$l2" "$s1" "$s2" "$m1" "$m2" <<'PY'
import sys
l1, l2, s1, s2, m1, m2 = map(float, sys.argv[1:])
print(f"scarp 1 thread / lammps 1 rank:   {s1 / l1:.2f}  (target >= 3)")
print(f"scarp 2 threads / scarp 1 thread: {s2 / s1:.2f}  (target >= 1.7)")
print(f"scarp 2 threads / lammps 2 ranks: {s2 / l2:.2f}")
print(f"peak memory per particle:         {max(m1, m2):.0f} B  (target <= 1024)")
PY
rm -rf "$work"
