#!/usr/bin/env bash
# The study's stages against the engine's benchmark, in one sitting on one machine (issue 14's
# acceptance): `scarp bench` on 1 and 2 threads before and after; the whole study from nothing
# (examples/full-study.toml) on 2 threads with --profile, timed; then, from that run's beds, on
# 1 and on 2 threads, consolidation, the 80 g run and the 1 g run's first 10 mm of throw, each
# between a bench just before and one just after it, the bracket repeated
# SCARP_STAGES_REPEATS times (default 2); then `scarp bench` on 1 and 2 threads beside a busy
# shell loop that loads one core (SCARP_STAGES_LOADED_ROUNDS rounds of 1, 2, 2, 1 threads).
# Prints each stage's particle-steps/s and its share of the benches around it, and, by stage
# and thread count, its share of the mean of those two benches in each repeat with their
# median (the figure held to the 0.85 target: softer than the lower of the two shares, which
# is printed beside it), and the loaded pairs with their interval and the governor's own
# overhead.
#   bench/stages.sh [folder]        (default: a new temporary folder; ~50 min on 2 free cores)
# SCARP_STAGES_EXAMPLE=examples/default.toml tries the script on the small example (minutes).
# Run it alone: another process on the machine makes every ratio below meaningless.
set -euo pipefail
out=${1:-$(mktemp -d)}
mkdir -p "$out"
out=$(cd "$out" && pwd)  # the caller's relative folder, before the cd below
cd "$(dirname "$0")/.."
example=${SCARP_STAGES_EXAMPLE:-examples/full-study.toml}
repeats=${SCARP_STAGES_REPEATS:-2}
[[ $repeats =~ ^[1-9][0-9]*$ ]] || { echo "SCARP_STAGES_REPEATS: '$repeats' is not a whole number of at least 1" >&2; exit 2; }
loaded_rounds=${SCARP_STAGES_LOADED_ROUNDS:-3}
[[ $loaded_rounds =~ ^[1-9][0-9]*$ ]] || { echo "SCARP_STAGES_LOADED_ROUNDS: '$loaded_rounds' is not a whole number of at least 1" >&2; exit 2; }
rm -f "$out"/loaded-*.json  # an earlier sitting's pairs must not be counted
scripts/setup.sh release >&2
bin="$out/scarp"  # a copy: a rebuild while this runs must not change the binary under it
cp build/release/scarp "$bin"
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'); commit $(git rev-parse --short HEAD); folder $out"

bench() {  # threads file
  "$bin" bench --threads "$1" --json > "$2"
}
rate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_s'])" "$1"; }

for t in 1 2; do bench "$t" "$out/bench-pre-$t.json"; done
r1=$(rate "$out/bench-pre-1.json"); r2=$(rate "$out/bench-pre-2.json")  # (set -e sees a failure here)
echo "bench before: 1 thread $r1, 2 threads $r2 particle-steps/s"

# the whole study from nothing, 2 threads
rm -rf "$out/study"
start=$(date +%s.%N)
"$bin" run "$example" --out "$out/study" --threads 2 --profile --quiet > "$out/study.log" 2>&1
study=$(python3 -c "import sys; s = float(sys.argv[2]) - float(sys.argv[1]); print(f'{int(s // 60)} min {s % 60:.0f} s')" "$start" "$(date +%s.%N)")
echo "full study from nothing, 2 threads: $study"

# Each stage again from the study's beds, on 1 and on 2 threads, bracketed by benches on the
# same thread count (bench, consolidate, bench, 80 g, bench, 1 g first 10 mm, bench), the whole
# bracket SCARP_STAGES_REPEATS times (default 2): the host's speed drifts by a quarter within
# half an hour, so a stage is compared with the benches just before and just after it, and the
# repeats show how far one comparison can be trusted.  New folders: the stages run again, not
# resumed.
python3 - "$example" "$out/first10mm.toml" <<'PY'
import re, sys
# the example's [fault] section with the throw 10 mm and one snapshot there (single-line keys)
lines, out, section, done = open(sys.argv[1]).read().splitlines(), [], "", False
for l in lines:
    m = re.match(r'\s*\[([^\]]+)\]', l)
    if m:
        section = m.group(1).strip()
    if section == "fault" and re.match(r'\s*snapshot_throws_m\s*=', l):
        if "]" not in l:
            sys.exit(f"{sys.argv[1]}: fault.snapshot_throws_m spans lines; write it on one line")
        continue
    if section == "fault" and re.match(r'\s*throw_m\s*=', l):
        l, done = "throw_m = 0.010\nsnapshot_throws_m = [0.010]", True
    out.append(l)
if not done:
    sys.exit(f"{sys.argv[1]}: no fault.throw_m line to shorten")
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
rm -rf "$out"/bracket-*  # (an earlier sitting's repeats in this folder must not be counted)
for t in 1 2; do
  for k in $(seq 1 "$repeats"); do
    d="$out/bracket-$t-$k"
    mkdir -p "$d"
    bench "$t" "$d/bench-0.json"
    "$bin" consolidate "$example" --out "$d/run" --specimen "$out/study/generate/specimen.scarp" \
      --threads "$t" --profile --quiet > "$d/log" 2>&1
    bench "$t" "$d/bench-1.json"
    "$bin" fault "$example" --out "$d/run" --g 80 --specimen "$out/study/consolidate/specimen_80g.scarp" \
      --threads "$t" --profile --quiet >> "$d/log" 2>&1
    bench "$t" "$d/bench-2.json"
    "$bin" fault "$out/first10mm.toml" --out "$d/run-10mm" --g 1 --specimen "$out/study/consolidate/specimen_1g.scarp" \
      --threads "$t" --profile --quiet >> "$d/log" 2>&1
    bench "$t" "$d/bench-3.json"
    echo "bracket: $t thread(s), repeat $k done" >&2
  done
done

for t in 1 2; do bench "$t" "$out/bench-post-$t.json"; done
r1=$(rate "$out/bench-post-1.json"); r2=$(rate "$out/bench-post-2.json")
echo "bench after: 1 thread $r1, 2 threads $r2 particle-steps/s"

# one core loaded by a shell loop (killed by its process id), in SCARP_STAGES_LOADED_ROUNDS
# rounds of 1, 2, 2, 1 threads (default 3: six pairs): the loaded host's speed swings by a
# quarter between consecutive runs, so one pair says little.  A 2-thread run may fall back to
# one thread (the governor: threads_in_use, thread_switches); its governor_overhead is its own
# time against its own speed on the count it ended on, which the host's swings between runs
# do not enter.
( while :; do :; done ) &
load=$!
trap 'kill -KILL $load 2>/dev/null || true' EXIT
for k in $(seq "$loaded_rounds"); do
  bench 1 "$out/loaded-1-$k-a.json"
  bench 2 "$out/loaded-2-$k-a.json"
  bench 2 "$out/loaded-2-$k-b.json"
  bench 1 "$out/loaded-1-$k-b.json"
done
kill -KILL $load
trap - EXIT

python3 - "$out" <<'PY'
import json, os, re, statistics, sys
out = sys.argv[1]
def rate(f):
    return json.load(open(os.path.join(out, f)))['particle_steps_per_s']
bench = {t: (rate(f'bench-pre-{t}.json'), rate(f'bench-post-{t}.json')) for t in (1, 2)}
def stage(folder):
    prof = open(os.path.join(folder, 'profile.txt')).read()
    wall = float(re.search(r'profile of \S+: ([0-9.]+) s wall', prof).group(1))
    steps = int(re.search(r'^\s*steps\s+(\d+)', prof, re.M).group(1))
    disks = json.load(open(os.path.join(folder, 'summary.json')))['disks']
    return wall, steps, disks
def share(name, folder, t, b):
    wall, steps, disks = stage(folder)
    r = disks * steps / wall
    lo, hi = (r / x for x in b)
    print(f"{name:28s} {t:7d} {steps:9d} {wall:8.1f} {r:10.3e}  {lo:.2f}, {hi:.2f}")
    return r, lo, hi
print("the study from nothing, against the benches before it and after the whole sitting:")
print(f"{'stage':28s} {'threads':>7s} {'steps':>9s} {'wall s':>8s} {'p-steps/s':>10s}  share of the bench (before, after)")
for name, folder in [('consolidate 1 -> 80 g', 'study/consolidate'), ('fault at 1 g', 'study/fault-1g'),
                     ('fault at 40 g', 'study/fault-40g'), ('fault at 80 g', 'study/fault-80g')]:
    if os.path.exists(os.path.join(out, folder, 'profile.txt')):
        share(name, os.path.join(out, folder), 2, bench[2])
    else:
        print(f"{name:28s} {2:7d}  not run by this example")
print()
print("each stage between the benches just before and just after it (the acceptance's figures):")
print(f"{'stage':28s} {'threads':>7s} {'steps':>9s} {'wall s':>8s} {'p-steps/s':>10s}  share of the bench (before, after)")
stages = [('consolidate 1 -> 80 g', 'run/consolidate'), ('fault at 80 g', 'run/fault-80g'),
          ('fault at 1 g, first 10 mm', 'run-10mm/fault-1g')]
k = 1
shares = {}
while os.path.exists(os.path.join(out, f'bracket-1-{k}')) or os.path.exists(os.path.join(out, f'bracket-2-{k}')):
    for t in (1, 2):
        d = os.path.join(out, f'bracket-{t}-{k}')
        if not os.path.exists(os.path.join(d, 'bench-3.json')):
            continue
        print(f"repeat {k}, {t} thread(s): benches " + ', '.join(f"{rate(os.path.join(d, f'bench-{i}.json')):.3e}" for i in range(4)))
        for i, (name, folder) in enumerate(stages):
            if not os.path.exists(os.path.join(d, folder, 'profile.txt')):
                print(f"{name:28s} {t:7d}  not run by this example")
                continue
            b = (rate(os.path.join(d, f'bench-{i}.json')), rate(os.path.join(d, f'bench-{i + 1}.json')))
            _, lo, hi = share(name, os.path.join(d, folder), t, b)
            shares.setdefault((name, t), []).append(2.0 / (1.0 / lo + 1.0 / hi))  # against the benches' mean
    k += 1
print()
if not shares:
    sys.exit("no bracketed stage finished: no share to report")
print("share of the mean of the benches around it, by repeat (median); target >= 0.85:")
worst = 9.0
for (name, t), v in sorted(shares.items(), key=lambda x: (x[0][1], x[0][0])):
    med = statistics.median(v)
    worst = min(worst, med)
    print(f"  {name:28s} {t} thread(s): " + ', '.join(f'{x:.2f}' for x in v) + f"  (median {med:.2f})")
wall, steps, _ = stage(os.path.join(out, 'study/generate'))
print(f"{'generate (the deposit)':28s} {2:7d} {steps:9d} {wall:8.1f}")
print(f"lowest median share: {worst:.2f}  (target >= 0.85)")
pairs, over = [], []
k = 1
while os.path.exists(os.path.join(out, f'loaded-1-{k}-b.json')):
    for h in 'ab':
        a, b = rate(f'loaded-1-{k}-{h}.json'), rate(f'loaded-2-{k}-{h}.json')
        d = json.load(open(os.path.join(out, f'loaded-2-{k}-{h}.json')))
        pairs.append(b / a)
        over.append(d.get('governor_overhead'))
        print(f"one core loaded, round {k}{h}: 1 thread {a:.3e}, 2 threads {b:.3e} ({b / a:.2f}); the 2-thread run: "
              f"threads in use at the end {d.get('threads_in_use')}, switches {d.get('thread_switches')}, "
              f"probes {d.get('thread_probes')} ({d.get('thread_probe_steps')} steps), governor overhead "
              + (f"{100 * d['governor_overhead']:+.2f} %" if d.get('governor_overhead') is not None else "n/a"))
    k += 1
if pairs:
    import math
    lg = [math.log(x) for x in pairs]
    m = statistics.mean(lg)
    line = f"loaded: 2 threads / 1 thread, geometric mean of {len(pairs)} pairs {math.exp(m):.3f}"
    if len(lg) > 1:
        sys.dont_write_bytecode = True  # no __pycache__ in the source tree
        sys.path.insert(0, os.path.join(os.getcwd(), 'examples', 'fidelity'))
        from paired import t975  # Student's t, the one table of the repository
        h = t975(len(lg) - 1) * statistics.stdev(lg) / math.sqrt(len(lg))
        line += f" (95 % interval {math.exp(m - h):.3f} to {math.exp(m + h):.3f})"
    print(line + "  (target >= 1)")
    o = [x for x in over if x is not None]
    if o:
        print(f"loaded 2-thread runs' governor overhead: mean {100 * statistics.mean(o):+.2f} %, "
              f"range {100 * min(o):+.2f} to {100 * max(o):+.2f} %")
PY
