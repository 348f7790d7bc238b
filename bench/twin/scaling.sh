#!/usr/bin/env bash
# Time per step of the twin against the floe count, 1e3 .. 1e6 floes (issue 7), on one core.
#
#   bench/twin/scaling.sh [--bench build/h/bench_twin] [--out DIR] [--max-floes N]
#
# Runs BM_FieldCover (bench/twin/bench_scale.cpp: a field-like 3-layer disc cover in a periodic
# 3.75 m strip with 80 m, 3 m waves; 30 timed steps after 20 warm-up steps) once per floe count,
# each in its own process so that its resident set is its own, with OMP_NUM_THREADS=1. Small
# covers are repeated three times (medians). Writes DIR/scaling.csv and, with gnuplot,
# DIR/scaling.png (log-log CPU time per step against floes, with a slope-1 line through the
# smallest cover). The neighbour-list rebuild is amortised over the steps between rebuilds of a
# moving cover (counted at 1000 floes over 1000 steps, where the cover moves with the waves):
# amortised = step + rebuild / interval.
set -euo pipefail

bench=build/h/bench_twin
out=bench-scaling
max_floes=1000000
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bench) bench="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --max-floes) max_floes="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "scaling.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -x "$bench" ]] || { echo "scaling.sh: no benchmark executable '$bench' (ninja bench_twin)" >&2; exit 2; }
mkdir -p "$out"
echo "# load average at start: $(cut -d' ' -f1-3 /proc/loadavg)" >&2

for n in 1000 3000 10000 30000 100000 300000 1000000; do
  (( n <= max_floes )) || continue
  reps=1
  (( n <= 100000 )) && reps=3
  echo "# $n floes ($reps repetitions)" >&2
  OMP_NUM_THREADS=1 /usr/bin/time -f '%M' -o "$out/rss_$n.txt" \
    "$bench" --benchmark_filter="^BM_FieldCover/$n/" --benchmark_repetitions=$reps \
    --benchmark_format=json --benchmark_out="$out/bench_$n.json" >/dev/null
done

python3 - "$out" <<'EOF'
import glob, json, os, sys
out = sys.argv[1]
rows = []
for path in glob.glob(os.path.join(out, "bench_*.json")):
    runs = json.load(open(path))["benchmarks"]
    pick = [b for b in runs if b.get("aggregate_name") == "median"] or \
           [b for b in runs if b.get("run_type") == "iteration"]
    b = pick[0]
    n = int(path.rsplit("_", 1)[1].split(".")[0])
    rss_kb = float(open(os.path.join(out, f"rss_{n}.txt")).read().split()[-1])
    rows.append((n, b, rss_kb))
rows.sort(key=lambda r: r[0])
interval = next((b["steps_per_rebuild_moving"] for _, b, _ in rows
                 if "steps_per_rebuild_moving" in b), None)
if interval is None:
    sys.exit("scaling.sh: the 1000-floe run (rebuild interval) is missing")
with open(os.path.join(out, "scaling.csv"), "w") as f:
    f.write("floes,pairs_per_floe,wall_ms_per_step,cpu_ms_per_step,rebuilds_in_window,"
            "rebuild_cpu_ms,steps_per_rebuild,amortised_cpu_ms_per_step,"
            "us_per_floe_step,rss_bytes_per_floe,max_rss_mb\n")
    for n, b, rss_kb in rows:
        floes = b["floes"]
        # Benchmark times are in ms per iteration (one step); CPU is the process's.
        amortised = b["cpu_time"] + b["rebuild_cpu_ms"] / interval
        f.write(f"{floes:.0f},{b['pairs_per_floe']:.3f},{b['real_time']:.4g},"
                f"{b['cpu_time']:.4g},{b['rebuilds']:.0f},{b['rebuild_cpu_ms']:.4g},"
                f"{interval:.1f},{amortised:.4g},{1e3 * amortised / floes:.4g},"
                f"{b['rss_bytes_per_floe']:.0f},{rss_kb / 1024:.1f}\n")
print(open(os.path.join(out, "scaling.csv")).read(), end="")
EOF

if command -v gnuplot >/dev/null; then
  first=$(awk -F, 'NR == 2 {print $1, $8}' "$out/scaling.csv")
  read -r n0 t0 <<<"$first"
  gnuplot <<EOF
set terminal pngcairo size 720,480 font ",11"
set output "$out/scaling.png"
set datafile separator ","
set logscale xy
set xrange [500:2e6]
set format x "10^{%L}"
set xlabel "floes"
set ylabel "CPU time per step (ms), one core"
set key top left
set grid
set title "Twin: time per step of a 3-layer disc cover (field parameters)"
plot "$out/scaling.csv" using 1:8 with linespoints pt 7 lw 2 title "step + amortised rebuild", \
     "$out/scaling.csv" using 1:4 with linespoints pt 6 title "step (timed window)", \
     "$out/scaling.csv" using 1:6 with linespoints pt 4 title "one neighbour-list rebuild", \
     $t0 * x / $n0 with lines dt 2 lc rgb "black" title "slope 1"
EOF
  echo "# wrote $out/scaling.csv and $out/scaling.png" >&2
else
  echo "# wrote $out/scaling.csv (no gnuplot: no plot)" >&2
fi
