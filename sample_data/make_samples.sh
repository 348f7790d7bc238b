#!/usr/bin/env bash
# Regenerates sample_data/runs/run1..run8: the eight Table-1 runs of PHYSICS.md as the tank
# would record them (synthetic, with truth.json). Transducers from `wavetank synth waves
# --table1-run N`; the side-window video from `wavetank synth video --run`, with the plateau
# thickness of the exact equilibrium root (`wavetank predict`, default K_c/K_r' = 10^2.64)
# for the run's true incident wave. Usage: sample_data/make_samples.sh [path/to/wavetank]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
exe=${1:-$root/build/release/wavetank}
# Video size: 720 x 320 px, 10 fps, 24 s (20 wave periods), MJPG quality 60: about 2 MB each.
video_options=(--width-px 720 --height-px 320 --fps 10 --duration-s 24 --quality 60)
for n in 1 2 3 4 5 6 7 8; do
  out="$root/sample_data/runs/run$n"
  rm -rf "$out"
  mkdir -p "$out"
  (cd "$root" && "$exe" synth waves --table1-run "$n" --out "sample_data/runs/run$n" \
      --calibration calib/transducers.yaml --seed "$n" -q)
  read -r amplitude frequency depth < <(python3 -c "
import json, sys
w = json.load(open('$out/truth.json'))['waves']
print(w['amplitude_m'], w['frequency_hz'], w['water_depth_m'])")
  "$exe" predict --amplitude-m "$amplitude" --frequency-hz "$frequency" --water-depth-m "$depth" \
      --floe-diameter-m 0.05 --floe-thickness-m 0.006 --json "$out/predict.tmp.json" -q
  h_eq=$(python3 -c "import json; print(json.load(open('$out/predict.tmp.json'))['equilibrium_thickness_m'])")
  rm -f "$out/predict.tmp.json"
  "$exe" synth video --run "$out" --h-eq-m "$h_eq" --seed "$n" "${video_options[@]}" -q
  echo "run$n: A = $amplitude m, f = $frequency Hz, h_eq = $h_eq m"
done
du -sh "$root/sample_data/runs"
