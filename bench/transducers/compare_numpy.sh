#!/bin/sh
# Side by side: `wavetank waves` end to end on an 8-channel, 100 Hz, one-hour record (about
# 35 MB of CSV, volts) against numpy's loadtxt + rfft alone on the same file. Prints the
# median of N runs of each and the ratio (issue 3 asks for >= 3x).
# Usage: bench/transducers/compare_numpy.sh [path/to/wavetank] [runs]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe=${1:-$root/build/release/wavetank}
runs=${2:-5}
[ -x "$exe" ] || { echo "no wavetank executable at $exe (give its path)" >&2; exit 2; }
# Debian's numpy lives in the system python (a pyenv python3 earlier on PATH would miss it).
py=${PYTHON:-$( [ -x /usr/bin/python3 ] && echo /usr/bin/python3 || echo python3 )}
if ! "$py" -c 'import numpy' 2>/dev/null; then
  echo "numpy missing: installing python3-numpy" >&2
  apt-get install -y python3-numpy >/dev/null
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
(cd "$root" && "$exe" synth waves --out "$dir/run" --duration-s 3600 --sample-rate-hz 100 --ramp-s 20 -q)
echo "record: $(wc -c <"$dir/run/transducers.csv") bytes, 8 channels, 100 Hz, 3600 s"
"$py" - "$exe" "$dir/run" "$runs" <<'PY'
import resource, statistics, subprocess, sys, time
import numpy as np
exe, run, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
# Wall and CPU (user + sys) time of each: on a loaded machine CPU time is the steadier one.
def numpy_once():
    t, c = time.perf_counter(), time.process_time()
    data = np.loadtxt(run + "/transducers.csv", delimiter=",", comments="#", skiprows=2)
    spectrum = np.fft.rfft(data[:, 1:], axis=0)
    assert spectrum.shape[1] == 8
    return time.perf_counter() - t, time.process_time() - c
def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime
def wavetank_once():
    t, c = time.perf_counter(), children_cpu()
    subprocess.run([exe, "waves", run, "-q", "--json", run + "/w.json"], check=True)
    return time.perf_counter() - t, children_cpu() - c
ours = [wavetank_once() for _ in range(runs)]
theirs = [numpy_once() for _ in range(runs)]
ow, oc = statistics.median(w for w, _ in ours), statistics.median(c for _, c in ours)
tw, tc = statistics.median(w for w, _ in theirs), statistics.median(c for _, c in theirs)
print(f"wavetank waves (end to end): median wall {ow:.3f} s, CPU {oc:.3f} s over {runs} runs")
print(f"numpy loadtxt + rfft:        median wall {tw:.3f} s, CPU {tc:.3f} s over {runs} runs")
print(f"ratio numpy / wavetank:      wall {tw / ow:.2f}x, CPU {tc / oc:.2f}x")
PY
