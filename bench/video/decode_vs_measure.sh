#!/bin/sh
# Decode-only vs full thickness measurement on the same MJPG AVI, one core (issue 4: ratio >= 0.5).
# Usage: bench/video/decode_vs_measure.sh [BUILD_DIR] [VIDEO CAMERA]
set -e
build=${1:-build/release}
[ $# -gt 0 ] && shift
cmake --build "$build" --target bench_video_decode_vs_measure -j2 >/dev/null
# One core for both, as the figures are per core.
exec taskset -c 0 "$build/bench_video_decode_vs_measure" "$@" --runs 5
