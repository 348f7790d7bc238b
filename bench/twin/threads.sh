#!/usr/bin/env bash
# Thread scaling 1 -> 2 threads of the twin on a field case (issue 7: target >= 1.8x).
#
#   bench/twin/threads.sh [--wavetank build/h/wavetank] [--duration-s 2] [--reps 3] [--keep DIR]
#                         [--passive] [--per-core]
#
# The case: sample_data/scenes/field_mu0_H3.0_L80.scene.yaml with its feeder kept and an
# initial cover added (C0 = 0.8 in three layers from x = 100 m to the barrier: about 4000
# discs, well above the 1000-item threshold below which a pass runs on one thread), run for
# --duration-s simulated seconds. Runs --threads 1 and --threads 2 interleaved, --reps times
# each, and prints per-run wall and CPU (user + system) times, their medians and the ratios.
# The two runs must agree bit for bit (the JSON without wall_s and threads): checked here.
# On a shared machine wall-clock ratios are polluted by other work: the load average is
# printed before and after; the CPU ratio (2-thread CPU / 1-thread CPU: 1.0 is perfect, every
# spin-wait or serial part shows up above it) is the steadier number. --passive runs both with
# OMP_WAIT_POLICY=passive (threads sleep at once at a barrier instead of spinning first: on a
# loaded machine spinning while the other thread waits for a core burns CPU time).
# --per-core also runs the one-thread case pinned to each core (taskset -c 0, -c 1) in every
# repetition: on this VM the two cores' speeds differ and drift (one-thread runs of the same case
# took 9.0 s on one core and 12.1 s on the other in the same minute), so a one-thread time
# measured on whichever core the scheduler picked is not a fixed baseline. With T0 and T1 the
# pinned times, a perfectly parallel two-thread run would take 1 / (1/T0 + 1/T1); the ratio of
# that to the measured two-thread time is the parallel efficiency, and (T0 + T1) / 2 / T2 the
# speed-up against the mean core.
set -euo pipefail

wavetank=build/h/wavetank
duration=2
reps=3
keep=""
per_core=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --wavetank) wavetank="$2"; shift 2 ;;
    --duration-s) duration="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    --passive) export OMP_WAIT_POLICY=passive; shift ;;
    --per-core) per_core=1; shift ;;
    -h|--help) sed -n '2,26p' "$0"; exit 0 ;;
    *) echo "threads.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -x "$wavetank" ]] || { echo "threads.sh: no executable '$wavetank'" >&2; exit 2; }
here=$(cd "$(dirname "$0")/../.." && pwd)
work=${keep:-$(mktemp -d)}
mkdir -p "$work"
[[ -n "$keep" ]] || trap 'rm -rf "$work"' EXIT

scene="$work/field_threads.scene.yaml"
sed -e 's/^  feeder: \(.*\)$/  feeder: \1\n  initial: {concentration: 0.8, x_from_m: 100, x_to_m: 600, layers: 3}/' \
    -e 's/^name: .*/name: field_threads/' \
    "$here/sample_data/scenes/field_mu0_H3.0_L80.scene.yaml" > "$scene"
grep -q 'initial: {concentration: 0.8' "$scene" || { echo "threads.sh: scene edit failed" >&2; exit 1; }

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-(unset)}"
printf '%-8s %-4s %8s %8s\n' threads rep wall_s cpu_s
configs="1 2"
[[ $per_core == 1 ]] && configs="1 c0 c1 2"
for rep in $(seq 1 "$reps"); do
  for t in $configs; do
    pin=()
    threads=$t
    case "$t" in c0) pin=(taskset -c 0); threads=1 ;; c1) pin=(taskset -c 1); threads=1 ;; esac
    /usr/bin/time -f '%e %U %S' -o "$work/time_${t}_$rep.txt" \
      "${pin[@]}" "$wavetank" twin "$scene" --duration-s "$duration" --threads "$threads" -q \
      --json "$work/out_${t}_$rep.json"
    read -r wall user sys < "$work/time_${t}_$rep.txt"
    printf '%-8s %-4s %8.2f %8.2f\n' "$t" "$rep" "$wall" "$(awk -v u="$user" -v s="$sys" 'BEGIN {print u + s}')"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$work" "$reps" "$per_core" <<'EOF'
import json, statistics, sys
work, reps, per_core = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
def load(t, r):
    wall, user, sys_ = map(float, open(f"{work}/time_{t}_{r}.txt").read().split()[-3:])
    j = json.load(open(f"{work}/out_{t}_{r}.json"))
    return wall, user + sys_, j
configs = (1, "c0", "c1", 2) if per_core else (1, 2)
runs = {t: [load(t, r) for r in range(1, reps + 1)] for t in configs}
def strip(j):
    j = dict(j); j.pop("wall_s", None)
    j["settings"] = {k: v for k, v in j.get("settings", {}).items() if k != "threads"}
    return j
same = all(strip(j) == strip(runs[1][0][2]) for t in configs for _, _, j in runs[t])
w1 = statistics.median(r[0] for r in runs[1]); c1 = statistics.median(r[1] for r in runs[1])
w2 = statistics.median(r[0] for r in runs[2]); c2 = statistics.median(r[1] for r in runs[2])
j = runs[1][0][2]
print(f"floes {j['floes']}, steps {j['steps']}")
print(f"median wall: 1 thread {w1:.2f} s, 2 threads {w2:.2f} s: speed-up {w1 / w2:.2f}x")
print(f"median CPU:  1 thread {c1:.2f} s, 2 threads {c2:.2f} s: CPU ratio {c2 / c1:.2f} "
      f"(ideal 1.00; speed-up on an idle machine at most {2 * c1 / c2:.2f}x)")
if per_core:
    effs, speedups = [], []
    for r in range(reps):
        t0, t1, t2 = runs["c0"][r][0], runs["c1"][r][0], runs[2][r][0]
        ideal = 1.0 / (1.0 / t0 + 1.0 / t1)
        effs.append(ideal / t2); speedups.append(0.5 * (t0 + t1) / t2)
        print(f"rep {r + 1}: pinned 1 thread core 0 {t0:.2f} s, core 1 {t1:.2f} s; 2 threads "
              f"{t2:.2f} s against a perfectly parallel {ideal:.2f} s")
    print(f"median parallel efficiency {statistics.median(effs):.2f} (1.00 perfect); median "
          f"speed-up against the mean core {statistics.median(speedups):.2f}x")
print("results identical across thread counts and repetitions:", "yes" if same else "NO")
sys.exit(0 if same else 1)
EOF
