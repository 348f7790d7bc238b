#!/usr/bin/env bash
# Leak check of the end-to-end commands (issue 8) under valgrind memcheck:
#   predict, fit, waves and thickness on sample run 1, twin on a tiny scene, one bad input.
# Usage: tests/reliability/leak_check.sh [path/to/wavetank]   (default build/release/wavetank)
# Fails (exit 1) if valgrind reports any memory error or a "definitely"/"indirectly lost"
# block in any command; "possibly lost" and "still reachable" blocks (thread pools of
# OpenMP/FFmpeg kept until exit) are counted and printed, not failed. Logs go to
# ${LEAK_LOG_DIR:-/tmp/wavetank-leak-check}/<name>.log. Runs serially with --threads 1.
set -u
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="${1:-$root/build/release/wavetank}"
logs="${LEAK_LOG_DIR:-/tmp/wavetank-leak-check}"
mkdir -p "$logs"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v valgrind >/dev/null || { echo "valgrind not installed"; exit 77; }

cat >"$work/tiny.scene.yaml" <<'YAML'
name: tiny
wave: {amplitude_m: 0.01, frequency_hz: 1.0}
domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: 0.5}
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}
supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}
run: {duration_s: 0.5}
YAML
printf 'amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n0.02,2.0,0.05,0.010\n0.03,2.0,0.05,0.020\n0.04,1.5,0.05,0.030\n' >"$work/table.csv"

run1="$root/sample_data/runs/run1"
declare -a names cmds expect
add() { names+=("$1"); expect+=("$2"); cmds+=("$3"); }
add predict 0 "predict --wave-height-m 0.05 --wavelength-m 1.5 --floe-diameter-m 0.05 --water-depth-m 0.56 --json $work/p.json"
add fit 0 "fit $work/table.csv --json $work/f.json"
add waves 0 "waves $run1 --json $work/w.json"
add thickness 0 "thickness $run1 --stride 10 --json $work/t.json"
add twin 0 "twin $work/tiny.scene.yaml --json $work/tw.json --checkpoint $work/c.ckpt --every 0.25"
add twin_resume 0 "twin $work/tiny.scene.yaml --resume $work/c.ckpt --json $work/tw2.json"
add bad_input 2 "fit $work/missing.csv"

failed=0
printf '%-12s %5s %6s %9s %9s %9s %9s %8s\n' command exit errors definite indirect possible reachable wall_s
for i in "${!names[@]}"; do
  log="$logs/${names[$i]}.log"
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
    --errors-for-leak-kinds=definite,indirect --error-exitcode=99 --log-file="$log" \
    "$exe" ${cmds[$i]} --threads 1 -q >"$logs/${names[$i]}.out" 2>&1
  rc=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  errors=$(grep -oP 'ERROR SUMMARY: \K[0-9,]+' "$log" | tr -d ,)
  lost() { grep -oP "$1 lost: \K[0-9,]+(?= bytes)" "$log" | tr -d , | head -1; }
  reach=$(grep -oP 'still reachable: \K[0-9,]+(?= bytes)' "$log" | tr -d , | head -1)
  printf '%-12s %5s %6s %9s %9s %9s %9s %8.1f\n' "${names[$i]}" "$rc" "${errors:-?}" \
    "$(lost definitely)" "$(lost indirectly)" "$(lost possibly)" "${reach:-0}" "$wall"
  if [[ "$rc" != "${expect[$i]}" || "${errors:-1}" != 0 ]]; then
    echo "  FAIL: expected exit ${expect[$i]} and no errors; see $log"
    failed=1
  fi
done
exit $failed
