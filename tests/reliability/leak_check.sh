#!/usr/bin/env bash
# Leak check of the end-to-end commands (issue 8): predict, fit, waves and thickness on
# sample run 1, twin on a tiny scene (with checkpoints, then resumed), one bad input.
# Usage: tests/reliability/leak_check.sh [path/to/wavetank]   (default build/release/wavetank)
#
# LEAK_TOOL=lsan (default): LeakSanitizer's runtime (gcc's liblsan) preloaded into the normal
#   Release binary; no rebuild. A positive control (a program leaking 1234 bytes) must be
#   caught first, so a runtime that silently does nothing fails the script.
# LEAK_TOOL=valgrind: memcheck --leak-check=full. NOTE: on this Debian 12 machine valgrind
#   3.19 stops with SIGILL in libhwy's start-up code (RDTSCP, via OpenCV's image codecs)
#   before main(), so it cannot run wavetank here (docs/reliability.md).
# Fails (exit 1) on any definite/indirect leak or unexpected exit code. Logs go to
# ${LEAK_LOG_DIR:-/tmp/wavetank-leak-check}/. Serial, --threads 1.
set -u
root="$(cd "$(dirname "$0")/../.." && pwd)"
exe="${1:-$root/build/release/wavetank}"
tool="${LEAK_TOOL:-lsan}"
logs="${LEAK_LOG_DIR:-/tmp/wavetank-leak-check}"
mkdir -p "$logs"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
lsan_lib="$(gcc -print-file-name=liblsan.so 2>/dev/null)"
[[ -f "$lsan_lib" ]] || lsan_lib=/usr/lib/x86_64-linux-gnu/liblsan.so.0
kLeakExit=23

run_tool() {  # log file, then the command
  local log="$1"
  shift
  if [[ "$tool" == valgrind ]]; then
    valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
      --errors-for-leak-kinds=definite,indirect --error-exitcode=$kLeakExit \
      --log-file="$log" "$@"
  else
    LD_PRELOAD="$lsan_lib" LSAN_OPTIONS="exitcode=$kLeakExit:log_path=$log" "$@"
  fi
}

if [[ "$tool" == lsan ]]; then
  [[ -f "$lsan_lib" ]] || { echo "liblsan not found"; exit 77; }
  printf '#include <stdlib.h>\nvoid* volatile p;\nint main(void){p=malloc(1234);p=0;return 0;}\n' \
    >"$work/leaky.c"
  cc -O0 -o "$work/leaky" "$work/leaky.c" || { echo "no C compiler for the control"; exit 77; }
  run_tool "$logs/control" "$work/leaky"
  rc=$?
  if [[ $rc != "$kLeakExit" ]]; then
    echo "positive control: leak NOT detected (exit $rc): the checker does not work"
    exit 1
  fi
  echo "positive control: 1234-byte leak detected (exit $rc)"
fi

cat >"$work/tiny.scene.yaml" <<'YAML'
name: tiny
wave: {amplitude_m: 0.01, frequency_hz: 1.0}
domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: 0.5}
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}
supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}
run: {duration_s: 2.0}
YAML
printf 'amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n0.02,2.0,0.05,0.010\n0.03,2.0,0.05,0.020\n0.04,1.5,0.05,0.030\n' >"$work/table.csv"

run1="$root/sample_data/runs/run1"
names=() cmds=() expect=()
add() { names+=("$1"); expect+=("$2"); cmds+=("$3"); }
add predict 0 "predict --wave-height-m 0.05 --wavelength-m 1.5 --floe-diameter-m 0.05 --water-depth-m 0.56 --json $work/p.json"
add fit 0 "fit $work/table.csv --json $work/f.json"
add waves 0 "waves $run1 --json $work/w.json"
add thickness 0 "thickness $run1 --json $work/t.json"
add twin 0 "twin $work/tiny.scene.yaml --json $work/tw.json --checkpoint $work/c.ckpt --every 0.5"
add twin_resume 0 "twin $work/tiny.scene.yaml --resume $work/c.ckpt --duration-s 3 --json $work/tw2.json"
add bad_input 2 "fit $work/missing.csv"
add bad_video 2 "thickness $root/tests/fuzz/corpus/frames/mjpg_truncated.avi --camera $root/calib/side_camera.yaml"

failed=0
printf '%-12s %5s %9s %8s\n' command exit leak_rep wall_s
for i in "${!names[@]}"; do
  log="$logs/${names[$i]}"
  rm -f "$log" "$log".*
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  run_tool "$log" "$exe" ${cmds[$i]} --threads 1 -q >"$logs/${names[$i]}.out" 2>&1
  rc=$?
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  reports=$(cat "$log" "$log".* 2>/dev/null | grep -c -E "Direct leak|Indirect leak|definitely lost: [1-9]|indirectly lost: [1-9]")
  printf '%-12s %5s %9s %8.1f\n' "${names[$i]}" "$rc" "$reports" "$wall"
  if [[ "$rc" != "${expect[$i]}" || "$reports" != 0 ]]; then
    echo "  FAIL: expected exit ${expect[$i]} and no leak; see $log* and $logs/${names[$i]}.out"
    failed=1
  fi
done
exit $failed
