#!/usr/bin/env bash
# Peer benchmark (issue 7, docs/performance.md): the same granular system in LAMMPS (Debian's
# `lammps` package, installed here if missing) and in the wavetank twin, one core each.
#   20000 spheres d = 1, m = 1 (LJ units), 40 x 20 x 25 lattice of spacing 1.1 with a fixed
#   jitter, box 44 x 22 x 40 periodic in x and y, gravity 1 down, frictional floor at z = 0;
#   settled in LAMMPS (untimed), then 10000 timed steps of pair gran/hooke/history
#   (kn 2e4, kt 2/7 kn, gamma_n 161.4, gamma_t gamma_n/2, mu 0.5, dt 5e-4, skin 0.1) in both
#   codes from the same settled state (LAMMPS write_data -> our CSV state).
# Prints particle-steps/s of each code, the ratio, and the final kinetic energy and mean
# coordination number of both.
#
# usage: bench/twin/peer_lammps.sh [--wavetank PATH] [--work DIR] [--settle-steps N]
#                                  [--steps N] [--keep-settled]
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
wavetank="$root/build/release/wavetank"
work=/tmp/wavetank_peer_lammps
settle_steps=40000
steps=10000
keep_settled=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --wavetank) wavetank=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --settle-steps) settle_steps=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --keep-settled) keep_settled=1; shift ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    *) echo "peer_lammps.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[[ -x "$wavetank" ]] || { echo "peer_lammps.sh: no wavetank binary at $wavetank (--wavetank)" >&2; exit 2; }

if ! command -v lmp >/dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "peer_lammps.sh: LAMMPS (lmp) missing; run as root to apt-get install lammps" >&2; exit 2
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends lammps >/dev/null
fi
export OMP_NUM_THREADS=1
mkdir -p "$work"
cd "$work"

# The one physical parameter set, shared by both codes.
kn=20000
kt=$(awk "BEGIN{printf \"%.10g\", 2.0/7.0*$kn}")
gamma_n=161.4
gamma_t=$(awk "BEGIN{printf \"%.10g\", $gamma_n/2}")
mu=0.5
dt=0.0005
skin=0.1
rho=$(awk 'BEGIN{printf "%.15g", 6.0/atan2(0,-1)}')  # m = 1 for d = 1

# LAMMPS input: the header before read_data, the physics after it.
header() {
  cat <<IN
units lj
atom_style sphere
atom_modify map array
boundary p p f
comm_modify vel yes
newton off
IN
}
physics() {
  cat <<IN
pair_style gran/hooke/history $kn $kt $gamma_n $gamma_t $mu 1
pair_coeff * *
neighbor $skin bin
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
fix gravity all gravity 1.0 vector 0 0 -1
fix floor all wall/gran hooke/history $kn $kt $gamma_n $gamma_t $mu 1 zplane 0.0 NULL
timestep $dt
IN
}

if [[ $keep_settled -eq 0 || ! -s settled.data ]]; then
  # Initial lattice with a fixed jitter (+-0.025 per axis: no initial overlaps at spacing 1.1).
  awk -v rho="$rho" 'BEGIN{
    n = 40 * 20 * 25; seed = 12345
    printf "peer benchmark initial lattice\n\n%d atoms\n1 atom types\n\n", n
    printf "0 44 xlo xhi\n0 22 ylo yhi\n0 40 zlo zhi\n\nAtoms # sphere\n\n"
    id = 0
    for (k = 0; k < 25; ++k) for (j = 0; j < 20; ++j) for (i = 0; i < 40; ++i) {
      for (a = 0; a < 3; ++a) { seed = (seed * 1103515245 + 12345) % 2147483648; r[a] = seed / 2147483648 - 0.5 }
      printf "%d 1 1.0 %.15g %.10f %.10f %.10f\n", ++id, rho, (i + 0.5) * 1.1 + 0.05 * r[0],
             (j + 0.5) * 1.1 + 0.05 * r[1], 0.6 + k * 1.1 + 0.05 * r[2]
    }}' > init.data
  { header; echo "read_data init.data"; physics; cat <<IN
thermo 5000
run $settle_steps
write_data settled.data
IN
  } > settle.in
  echo "== LAMMPS settle: $settle_steps steps (untimed)" >&2
  lmp -in settle.in -log settle.log -screen none
fi

{ header; echo "read_data settled.data"; physics; cat <<IN
compute contacts all contact/atom
compute coordination all reduce ave c_contacts
compute rotational all erotate/sphere
thermo_style custom step ke c_rotational c_coordination
thermo_modify norm no format float %.10g
thermo $steps
run $steps
IN
} > run.in
echo "== LAMMPS timed run: $steps steps" >&2
lmp -in run.in -log run.log -screen none
lmp_loop=$(awk '/^Loop time of/{print $4}' run.log)
lmp_atoms=$(awk '/^Loop time of/{print $12}' run.log)
lmp_cpu_pct=$(awk '/% CPU use/{sub("%", "", $1); print $1}' run.log)
read -r lmp_ke lmp_rke lmp_cn < <(awk -v s="$steps" '$1 == s && NF == 4 {print $2, $3, $4}' run.log | tail -1)

# LAMMPS data -> our state CSV (x, y, z, v, omega; the Atoms and Velocities sections by id).
awk 'BEGIN{OFS=","}
  /^Atoms/{sec = "a"; next} /^Velocities/{sec = "v"; next} /^[A-Z][a-z]/{sec = ""; next}
  NF == 0 {next}
  sec == "a" && NF >= 7 {x[$1] = $5; y[$1] = $6; z[$1] = $7; ids[++n] = $1}
  sec == "v" && NF >= 7 {vx[$1] = $2; vy[$1] = $3; vz[$1] = $4; wx[$1] = $5; wy[$1] = $6; wz[$1] = $7}
  END{print "x_m,y_m,z_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,wx_rad_per_s,wy_rad_per_s,wz_rad_per_s"
      for (k = 1; k <= n; ++k) { i = ids[k]; print x[i], y[i], z[i], vx[i] + 0, vy[i] + 0, vz[i] + 0, wx[i] + 0, wy[i] + 0, wz[i] + 0 }}' \
  settled.data > settled.csv

duration=$(awk "BEGIN{printf \"%.10g\", $steps * $dt}")
cat > peer.scene.yaml <<IN
# Written by bench/twin/peer_lammps.sh: the LAMMPS peer system (docs/performance.md).
name: peer_lammps
domain: {x_min_m: 0, barrier_x_m: 44, width_m: 22, sides: periodic, periodic_x: true,
         water_depth_m: deep, floor: {z_m: 0, friction: $mu}}
wave: {amplitude_m: 0, frequency_hz: 1}
floes: {shape: sphere, size_m: 1, density_kg_m3: $rho, friction: $mu}
contact: {law: hooke_history, kn_n_per_m: $kn, kt_n_per_m: $kt, gamma_n_per_s: $gamma_n,
          gamma_t_per_s: $gamma_t, skin_m: $skin}
supply: {state_csv: settled.csv}
hydrodynamics: {buoyancy: false, froude_krylov: false, form_drag: 0, skin_drag: 0, linear_damping: 0}
run: {duration_s: $duration, dt_s: $dt, gravity_m_per_s2: 1}
IN
echo "== wavetank twin: $steps steps" >&2
"$wavetank" twin peer.scene.yaml --threads 1 --quiet --json ours.json
read -r our_wall our_cpu our_steps our_n our_ke our_rke our_cn < <(python3 - <<'PY'
import json
r = json.load(open("ours.json"))
g = r["granular"]
print(g["loop_s"], g["loop_cpu_s"], r["steps"], r["floes"], g["kinetic_energy_j"], g["rotational_energy_j"], g["mean_coordination"])
PY
)
# Wall-clock rates, and CPU-time rates (LAMMPS: loop time x its "% CPU use"; ours: process CPU
# time of the loop): on a shared machine the wall clock includes time spent waiting for a core.
awk -v lt="$lmp_loop" -v lpct="$lmp_cpu_pct" -v la="$lmp_atoms" -v s="$steps" -v ow="$our_wall" \
    -v oc_s="$our_cpu" -v os="$our_steps" -v on="$our_n" -v lk="$lmp_ke" -v lr="$lmp_rke" \
    -v lc="$lmp_cn" -v ok="$our_ke" -v orr="$our_rke" -v oc="$our_cn" -v load="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN{
  lp = la * s / lt; op = on * os / ow
  lcpu = lt * lpct / 100; lpc = la * s / lcpu; opc = on * os / oc_s
  printf "%-9s %9s %9s %16s %16s %16s %14s %12s\n", "code", "loop_s", "cpu_s", "pstep/s(wall)",
         "pstep/s(cpu)", "kinetic_energy", "rotational_ke", "coordination"
  printf "%-9s %9.3f %9.3f %16.4g %16.4g %16.8g %14.8g %12.5f\n", "LAMMPS", lt, lcpu, lp, lpc, lk, lr, lc
  printf "%-9s %9.3f %9.3f %16.4g %16.4g %16.8g %14.8g %12.5f\n", "wavetank", ow, oc_s, op, opc, ok, orr, oc
  printf "ratio wavetank/LAMMPS: %.3f (wall), %.3f (cpu)   KE rel. diff %.2f %%   rotational %.2f %%   coordination %.2f %%   (load average %s)\n",
         op / lp, opc / lpc, 100 * (ok - lk) / lk, 100 * (orr - lr) / lr, 100 * (oc - lc) / lc, load
}'
