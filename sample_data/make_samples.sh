#!/usr/bin/env bash
# Regenerates sample_data/runs/run1..run8: the eight Table-1 runs of PHYSICS.md as the tank
# would record them (synthetic, with truth.json).
# Usage: sample_data/make_samples.sh [--from-twin | --from-theory] [path/to/wavetank]
#
# --from-twin (the default; issue 6, how the shipped runs are made): each run is rendered from
# a twin simulation (`wavetank synth run`): the Table-1 run.yaml and wave of `synth waves
# --table1-run N` (in a temporary directory) go through the twin's tank scene at default
# fidelity; the transducer records are the twin's imposed wave, the video is rendered from the
# twin's floe states over the twin's plateau window (the last quarter of the run) and
# truth.json "thickness" is the twin's own (docs/formats.md). About 14 MB for the eight runs.
#
# --from-theory: the older generator. Transducers from `wavetank synth waves --table1-run N`;
# the side-window video from `wavetank synth video --run`, with the plateau thickness of the
# exact equilibrium root (`wavetank predict`, default K_c/K_r' = 10^2.64) for the run's true
# incident wave. About 24 MB.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
from_twin=1
if [[ "${1:-}" == "--from-twin" ]]; then
  shift
elif [[ "${1:-}" == "--from-theory" ]]; then
  from_twin=0
  shift
fi
exe=${1:-$root/build/release/wavetank}
if [[ $from_twin == 1 ]]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  for n in 1 2 3 4 5 6 7 8; do
    out="$root/sample_data/runs/run$n"
    (cd "$root" && "$exe" synth waves --table1-run "$n" --out "$tmp/run$n" \
        --calibration calib/transducers.yaml --seed "$n" -q)
    rm -rf "$out"
    "$exe" synth run "$tmp/run$n" --out "$out" --fidelity default --seed "$n" \
        --width-px 720 --height-px 320 --fps 10 --quality 60 -q
    python3 -c "
import json
t = json.load(open('$out/truth.json'))
print('run$n: A = %.4f m, f = %.2f Hz, twin h_eq = %.4f m' % (t['waves']['amplitude_m'],
      t['waves']['frequency_hz'], t['thickness']['equilibrium_thickness_m']))"
  done
  du -sh "$root/sample_data/runs"
  exit 0
fi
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
