#!/usr/bin/env python3
"""Writes the shipped twin scenes (docs/scenes.md): the 8 Table-1 tank runs and the 27
field-scale DEM cases of PHYSICS.md section 5 with Table 4's common values.
Also writes field_reduced/: the same 27 cases at the reduced field preset (closed cover, strip
and run sized from the theory: docs/twin.md "Field cases, reduced preset") and its
field_cases.yaml. Run from this directory: python3 make_scenes.py [--feeder near|far]
(field scenes: `far` = the paper's feeder at x = 1 m with the whole drift simulated, the
default; `near` = supply.feeder.follow: pile with drift: far_flux: the cover enters 30 m upwave of the rafted zone at the far feeder's own flux, measured by a short
far-feeder pre-run, docs/twin.md "Field cases at speed", its error against the far feeder in
docs/performance.md section 2a: within 5 % on two small H 5 m cases, not yet checked against a
far run at field scale, where the far cover's front lags its flux)."""

TANK = [  # run, water depth, frequency, paddle stroke (PHYSICS.md Table 1)
    (3, 0.515, 0.78, "maximum"), (4, 0.515, 0.82, "maximum"), (1, 0.560, 0.86, "maximum"),
    (5, 0.515, 0.86, "maximum"), (2, 0.515, 0.90, "middle"), (8, 0.515, 0.90, "middle"),
    (6, 0.515, 1.02, "middle"), (7, 0.515, 1.13, "low"),
]
# The tank presets' runs to the plateau (run.max_duration_s = this x the sized duration;
# kPlateauExtension in src/twin/scene.cpp, docs/twin.md "Runs to the plateau").
PLATEAU_EXTENSION = 2.0
# Nominal amplitudes per paddle stroke: placeholders until the measured waves replace them
# (`wavetank twin RUN_DIR --amplitude-m`, or the campaign); chosen for a steepness ak ~ 0.05-0.08.
STROKE_AMPLITUDE_M = {"maximum": 0.025, "middle": 0.018, "low": 0.012}

FIELD_FRICTIONLESS = [  # H, wavelength, duration
    (3.0, 60, 8000), (1.0, 80, 8000), (2.5, 80, 8000), (3.0, 80, 8000), (3.5, 80, 8000),
    (4.0, 80, 8000), (4.5, 80, 8000), (5.0, 80, 4800), (1.0, 100, 12000), (2.5, 100, 12000),
    (3.0, 100, 8000), (3.5, 100, 8000), (4.0, 100, 8000), (4.5, 100, 8000), (5.0, 100, 8000),
    (4.0, 120, 8000),
]
FIELD_FRICTIONAL = [
    (2.5, 80), (3.5, 80), (2.5, 100), (3.0, 100), (3.5, 100), (4.0, 100), (4.5, 100),
    (3.0, 120), (3.5, 120), (4.0, 120), (4.5, 120),
]

import math
import os
import sys

# Table 4's water for every field scene (paper grade and reduced): one copy, so both keep it.
TABLE4_HYDRODYNAMICS = """hydrodynamics:
  water_density_kg_m3: 1000
  form_drag: 0.6
  linear_damping: 0.4
  drag_on: bottom_layer   # only the bottom layer felt drag in the original model
  quadrature: 2"""

# The near feeder's gap (docs/scenes.md supply.feeder.gap_m): 30 m upwave of the rafted zone.
NEAR_FEEDER_GAP_M = 30
# The near feeder's step: 3.62 ms (dt_safety 0.3 under the centroid face law) passed the
# ensemble dt check (h_eq within 5 % of dt / 4 beyond the seed noise) on the frictionless cases
# (12 seeds on the tiny case and on field_mu0_H4.5_L80 at 2300 s, docs/performance.md 2a
# "Ensemble dt check, session 8") and on the frictional ones (58 + 33 seeds of
# field_mu035_H4.5_L100 at 1840 s: d -0.91 +- 1.20 %, 90 % interval -2.91 to +1.09 %;
# "Frictional dt check, session 11"). Under the join (the default face law since session 15,
# whose stiffer rocking shortens the limit by 1 / sqrt(2)) dt_safety 0.4 is 3.41 ms. Re-run under
# the join in session 16 (12 seeds a row of field_mu0_H4.5_L80, "Ensemble dt check under the
# join"): h_eq +4.1 +- 0.9 % over dt / 4 at 0.4 (90 % interval to +5.6 %), +3.5 +- 1.4 % at 0.3
# (to +5.8 %): undecided at both, 0.3 not shown better, so 0.4 stayed; the frictional one passes
# at 0.4 (field_mu035_H4.5_L100 at 1840 s, 52 + 26 seeds: -1.35 +- 1.26 %, 90 % interval -3.46 to
# +0.77 %). Session 17's second look at the frictionless case at 0.4 (a rule fixed before its
# first run: 59 near + 36 quarter seeds in all, a 95 % interval for the second look): d = +3.89
# +- 0.46 %, 95 % interval +2.98 to +4.80 %: passed. So 0.4 is justified at 5 % for both, the
# frictionless cases' h_eq read ~4 % thick by the step.
NEAR_DT_SAFETY = 0.4
# The paper-grade field scenes' hydrodynamic loads every N steps (hydrodynamics.every_steps,
# docs/twin.md "Field cases at speed"): 4. Session 18 gave the frictional scenes 4; session 19
# found that pass to be two biases of ~5 % cancelling (docs/performance.md 10a) and changed the
# hold, which then passed but was no faster (every scene back to every step). Session 20's hold
# (section 10b): the pressure loads of every floe, touching or not, held 4 steps; the drag every
# step at the floe's velocity and the water's then (the quadrature's local expansion). Checked
# by a rule fixed before the first run, 40 + 40 seeds a case at the near step: frictional
# +0.04 +- 1.27 % (90 % interval -2.07 to +2.16 %), frictionless +0.48 +- 0.52 % (-0.40 to
# +1.35 %; with its step's +3.9 % over a quarter step still within 5 %), and 1.20x and 1.22x
# less CPU (medians of 10 paired seeds, same session). At the far feeder's default step
# (dt_safety 0.2, 1.71 ms: the shipped scenes) session 21 re-checked the frictionless case:
# +0.23 +- 0.53 % (-0.65 to +1.11 %), 1.20x (docs/performance.md 10c).
HYDRO_EVERY_STEPS = 4
# Cases the near feeder refuses: at their far flux (0.017-0.022 m/s, measured by the far_flux
# pre-run, docs/performance.md 2a) the far feeder's cover reaches the near line only after
# 25800-33500 s, beyond the run; they keep the far feeder (the paper's setup, no pile expected).
FAR_ONLY_MAX_HEIGHT_M = 1.0


# Default-fidelity closed-cover sizing (src/twin/scene.cpp, docs/twin.md "Tank scenes and
# fidelity"): the theory's h (exact root, K_c/K_r' = 10^2.64, C = 1) and eq 19's growth at the
# surface Stokes drift size the strip and the run so a zone of 3 floe sizes beyond the orbital
# gap forms in 3/4 of it; 30 to 60 periods.
KC_OVER_KR = 436.5158322401661
FLOE_SIZE, FLOE_THICKNESS = 0.05, 0.006
ZONE_TARGET_SIZES, PLATEAU_PERIODS, SPARE_COVER_SIZES = 3.0, 10.0, 4.0
MIN_PERIODS, MAX_PERIODS, RAMP_PERIODS = 30.0, 60.0, 2.0
# The closed-cover presets' seeded pose perturbation (src/twin/scene.cpp
# kTankPoseJitterOfThickness; docs/twin.md "Seed ensembles of the tank presets"): a heave
# offset, and a tilt lifting an edge, of up to 2 % of the thickness. The closed cover has no
# room for the in-plane jitter, so without it every supply.seed gives the same run.
POSE_JITTER_OF_THICKNESS = 0.02


def exact_root(beta):
    """u > 0 with u^2 = (beta / 2) (1 - exp(-2u)) (PHYSICS.md section 2), by bisection."""
    lo, hi = 1e-12, max(1.0, beta)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid * mid - 0.5 * beta * (1 - math.exp(-2 * mid)) > 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def tank(run, depth, freq, stroke):
    g = 9.81
    omega = 2 * math.pi * freq
    k = omega * omega / g
    for _ in range(100):  # Newton on omega^2 = g k tanh(k h)
        f = g * k * math.tanh(k * depth) - omega * omega
        df = g * math.tanh(k * depth) + g * k * depth / math.cosh(k * depth) ** 2
        k -= f / df
    wavelength = 2 * math.pi / k
    barrier = 15.0
    amp = STROKE_AMPLITUDE_M[stroke]
    d = FLOE_THICKNESS
    beta = KC_OVER_KR * (amp * k) ** 2 * (k * FLOE_SIZE) ** 2
    h_pred = max(exact_root(beta) / k, 1.5 * d)
    coth = 1.0 / math.tanh(k * depth)
    gap = 2.0 * amp * coth
    zone = ZONE_TARGET_SIZES * FLOE_SIZE + gap
    length = max(8 * FLOE_SIZE, 0.6 * wavelength,
                 zone * (1 + h_pred / d) + SPARE_COVER_SIZES * FLOE_SIZE)
    e = math.exp(-2 * k * depth)
    stokes = omega * k * amp * amp * (1 + e * e) / (1 - e) ** 2
    period = 1.0 / freq
    t_zone = zone * (h_pred - d) / (stokes * d)
    duration = min(max(4.0 / 3.0 * (RAMP_PERIODS * period + t_zone), 4 * PLATEAU_PERIODS * period,
                       MIN_PERIODS * period), MAX_PERIODS * period)
    length = round(length, 3)
    x_min = round(barrier - length, 3)
    heave = POSE_JITTER_OF_THICKNESS * d
    tilt_deg = math.degrees(math.asin(heave / (0.5 * FLOE_SIZE)))
    return f"""# Tank run {run} (PHYSICS.md Table 1): water depth {depth} m, {freq} Hz, paddle stroke {stroke}.
# Default-fidelity tank strip (docs/twin.md): the last {length} m before the barrier, periodic
# width of four blocks, {duration * freq:.1f} wave periods, closed cover (C = 1) plus a closed-cover
# feeder (the compaction phase skipped); strip and duration sized from the theory's
# h = {h_pred * 1000:.1f} mm. The amplitude is a nominal value for the stroke; the campaign
# replaces it with the measured incident amplitude (and re-sizes the strip).
name: run{run}
fidelity: default
domain:
  x_min_m: {x_min}
  barrier_x_m: {barrier}
  width_m: 0.2
  sides: periodic
  water_depth_m: {depth}
wave:
  amplitude_m: {amp}
  frequency_hz: {freq}
  ramp_periods: {RAMP_PERIODS:g}
floes:
  shape: square
  size_m: 0.05
  thickness_m: 0.006
  density_kg_m3: 900     # not given for the plastic: 900 assumed (PHYSICS.md s. 4)
  friction: 0.0
  restitution: 0.25
  collision_time_s: 0.015
supply:
  initial: {{concentration: 1.0, x_from_m: {round(x_min + 0.05, 3)}, x_to_m: {barrier}}}
  feeder: {{concentration: 1.0, x_m: {round(x_min + 0.05, 3)}}}
  heave_jitter_m: {heave:.6g}   # the presets' seeded pose: the seed's only room at C = 1
  tilt_jitter_deg: {tilt_deg:.4g}
hydrodynamics:
  quadrature: 1
run:
  duration_s: {round(duration, 3)}
  max_duration_s: {round(PLATEAU_EXTENSION * round(duration, 3), 3)}   # on to the plateau, as the preset
  dt_s: auto
  dt_safety: 0.4
probes:
  points: 300
  interval_s: {round(0.25 / freq, 4)}
"""


def field(index, height, wavelength, duration, friction, feeder):
    tag = "mu035" if friction > 0 else "mu0"
    dt_safety = ""
    every_steps = (f"\n  every_steps: {HYDRO_EVERY_STEPS}   # checked against every step "
                   "(make_scenes.py)" if HYDRO_EVERY_STEPS > 1 else "")
    if feeder == "near" and height <= FAR_ONLY_MAX_HEIGHT_M:
        feeder = "far_only"
    if feeder == "near":
        supply = (f"feeder: {{concentration: 0.8, x_m: 1.0, follow: pile, "
                  f"gap_m: {NEAR_FEEDER_GAP_M}, drift: far_flux}}")
        dt_safety = (f"\n  dt_safety: {NEAR_DT_SAFETY}   # the ensemble dt check: passed "
                     "under the join (make_scenes.py)")
        note = f"""# Near feeder (make_scenes.py --feeder near): the cover enters {NEAR_FEEDER_GAP_M} m upwave of
# the rafted zone at C0 = 0.8 and at the far feeder's own flux (drift: far_flux: a far-feeder
# pre-run of ~35 periods on this strip measures it), and the clock starts when the paper's
# feeder at x = 1 m would have brought it there at that speed (docs/twin.md "Field cases at
# speed"; its error against the far feeder: docs/performance.md section 2a);
# the default, `python3 make_scenes.py`, writes the paper's setup (feeder: {{concentration: 0.8,
# x_m: 1.0}}, the whole drift simulated)."""
    elif feeder == "far_only":
        supply = "feeder: {concentration: 0.8, x_m: 1.0}"
        note = """# Far feeder: the paper's setup, also with make_scenes.py --feeder near: at this case's far
# flux the far feeder's cover reaches the near feeder's line only after the run has ended, so
# the near feeder would refuse it (docs/performance.md section 2a)."""
    else:
        supply = "feeder: {concentration: 0.8, x_m: 1.0}"
        note = """# Far feeder: the paper's setup (make_scenes.py's default). `--feeder near` writes the near
# feeder instead (supply.feeder.follow: pile at the far feeder's flux, docs/performance.md
# section 2a: within 5 % on two small cases, not yet checked at field scale)."""
    return f"""# Field-scale DEM case {index} (PHYSICS.md s. 5, Table 4 common values): H = {height} m,
# wavelength {wavelength} m (deep water), floe friction {friction}, {duration} s simulated.
# Paper grade (fidelity full): about 6000 floes; hours of wall time. See docs/twin.md.
{note}
name: field_{tag}_H{height}_L{wavelength}
fidelity: full
domain:
  x_min_m: 0.0
  barrier_x_m: 600.0
  width_m: 3.75
  sides: periodic
  water_depth_m: deep
wave:
  height_m: {height}
  wavelength_m: {wavelength}
  ramp_periods: 3
floes:
  shape: disc
  size_m: 1.0
  thickness_m: 0.167
  density_kg_m3: 900
  friction: {friction}
  restitution: 0.25
  stiffness_n_per_m: 167000
supply:
  {supply}
{TABLE4_HYDRODYNAMICS}{every_steps}
run:
  duration_s: {duration}
  dt_s: auto{dt_safety}
probes:
  points: 5000
  interval_s: 10
  smoothing_m: 2.0
"""


# Reduced field preset (docs/twin.md "Field cases, reduced preset"): Table 4's physics, the
# tank's default-fidelity closed-cover sizing (above) with the field's disc and deep water.
FIELD_D, FIELD_SIZE, FIELD_WIDTH, FIELD_BARRIER = 0.167, 1.0, 3.75, 600.0
FIELD_RAMP_PERIODS, FIELD_DT_SAFETY, FIELD_PROBE_SPACING = 3.0, 0.4, 0.12


def field_reduced_sizing(height, wavelength):
    """(k, period, h_pred, zone, length, V, t_zone, duration) of the reduced field preset:
    deep water, so the orbital gap 2 A coth(kh) is 2 A = H and V = omega k A^2."""
    g = 9.81
    k = 2 * math.pi / wavelength
    omega = math.sqrt(g * k)
    period = 2 * math.pi / omega
    amp = 0.5 * height
    d = FIELD_D
    beta = KC_OVER_KR * (amp * k) ** 2 * (k * FIELD_SIZE) ** 2
    h_pred = max(exact_root(beta) / k, 1.5 * d)
    zone = ZONE_TARGET_SIZES * FIELD_SIZE + 2.0 * amp
    length = max(8 * FIELD_SIZE, zone * (1 + h_pred / d) + SPARE_COVER_SIZES * FIELD_SIZE)
    stokes = omega * k * amp * amp
    t_zone = zone * (h_pred - d) / (stokes * d)
    duration = min(max(4.0 / 3.0 * (FIELD_RAMP_PERIODS * period + t_zone),
                       4 * PLATEAU_PERIODS * period, MIN_PERIODS * period),
                   MAX_PERIODS * period)
    return k, period, h_pred, zone, length, stokes, t_zone, duration


def field_reduced(index, height, wavelength, friction):
    tag = "mu035" if friction > 0 else "mu0"
    k, period, h_pred, zone, length, stokes, t_zone, duration = field_reduced_sizing(
        height, wavelength)
    length = round(length, 2)
    x_min = round(FIELD_BARRIER - length, 2)
    feed = round(x_min + FIELD_SIZE, 2)
    points = int(math.ceil(length / FIELD_PROBE_SPACING))
    return f"""# Field-scale DEM case {index}, REDUCED PRESET (docs/twin.md "Field cases, reduced preset"; not
# paper grade): H = {height} m, wavelength {wavelength} m (deep water), floe friction {friction}.
# Table 4's physics as in ../{f"field_{tag}_H{height}_L{wavelength}"}.scene.yaml (disc 1 m x 0.167 m, k_n 167 kN/m,
# e 0.25, form drag 0.6, linear damping 0.4, drag on the bottom layer, periodic 3.75 m), but
# the tank's default-fidelity reduction: a closed cover (C = 1) from the start and a
# closed-cover feeder (the single-layer drift-in and compaction are skipped), the strip
# and the run sized from the theory, and dt = 0.4 of the stability limit (the paper-grade
# scenes: 0.2). Sizing (make_scenes.py field_reduced_sizing; exact root at
# K_c/K_r' = 10^2.64, C = 1, beta = {KC_OVER_KR * (0.5 * height * k) ** 2 * (k * FIELD_SIZE) ** 2:.4f}):
#   h_pred = max(u / k, 1.5 d) = {h_pred:.3f} m ({h_pred / FIELD_D:.1f} d)
#   zone   = 3 D + 2 A (deep water: 2 A coth kh = H) = {zone:.2f} m
#   strip  = max(8 D, zone (1 + h_pred / d) + 4 D) = {length:.2f} m
#   t_zone = zone (h_pred - d) / (V d), V = omega k A^2 (surface Stokes drift {stokes:.3f} m/s) = {t_zone:.0f} s
#   run    = clamp(max(4/3 (ramp + t_zone), 40 T), 30 T, 60 T) = {duration:.1f} s ({duration / period:.1f} periods of {period:.2f} s)
# Probes: the paper-grade scenes' 0.12 m spacing over the strip, a sample every quarter period.
# `fidelity: default`: the twin's default-fidelity numerics and supply (docs/twin.md), which a
# scene file only reports.
name: field_{tag}_H{height}_L{wavelength}
fidelity: default
domain:
  x_min_m: {x_min}
  barrier_x_m: {FIELD_BARRIER}
  width_m: {FIELD_WIDTH}
  sides: periodic
  water_depth_m: deep
wave:
  height_m: {height}
  wavelength_m: {wavelength}
  ramp_periods: {FIELD_RAMP_PERIODS:g}
floes:
  shape: disc
  size_m: {FIELD_SIZE}
  thickness_m: {FIELD_D}
  density_kg_m3: 900
  friction: {friction}
  restitution: 0.25
  stiffness_n_per_m: 167000
supply:
  initial: {{concentration: 1.0, x_from_m: {feed}, x_to_m: {FIELD_BARRIER}}}
  feeder: {{concentration: 1.0, x_m: {feed}}}
{TABLE4_HYDRODYNAMICS}
run:
  duration_s: {round(duration, 1)}
  dt_s: auto
  dt_safety: {FIELD_DT_SAFETY}
probes:
  points: {points}
  interval_s: {round(0.25 * period, 3)}
  smoothing_m: 2.0
"""


def main():
    feeder = "far"
    if len(sys.argv) == 3 and sys.argv[1] == "--feeder" and sys.argv[2] in ("near", "far"):
        feeder = sys.argv[2]
    elif len(sys.argv) != 1:
        sys.exit("usage: make_scenes.py [--feeder near|far]")
    for run, depth, freq, stroke in TANK:
        with open(f"tank_run{run}.scene.yaml", "w") as out:
            out.write(tank(run, depth, freq, stroke))
    i = 0
    for h, wl, dur in FIELD_FRICTIONLESS:
        i += 1
        with open(f"field_mu0_H{h}_L{wl}.scene.yaml", "w") as out:
            out.write(field(i, h, wl, dur, 0.0, feeder))
    for h, wl in FIELD_FRICTIONAL:
        i += 1
        with open(f"field_mu035_H{h}_L{wl}.scene.yaml", "w") as out:
            out.write(field(i, h, wl, 8000, 0.35, feeder))
    write_field_reduced()


def write_field_reduced():
    """field_reduced/: the 27 cases at the reduced preset, same names and groups."""
    os.makedirs("field_reduced", exist_ok=True)
    cases = [(h, wl, 0.0) for h, wl, _ in FIELD_FRICTIONLESS]
    cases += [(h, wl, 0.35) for h, wl in FIELD_FRICTIONAL]
    rows = {"frictionless": [], "frictional": []}
    for i, (h, wl, mu) in enumerate(cases, start=1):
        tag = "mu035" if mu > 0 else "mu0"
        name = f"field_{tag}_H{h}_L{wl}.scene.yaml"
        with open(os.path.join("field_reduced", name), "w") as out:
            out.write(field_reduced(i, h, wl, mu))
        rows["frictional" if mu > 0 else "frictionless"].append(name)
    with open(os.path.join("field_reduced", "field_cases.yaml"), "w") as out:
        out.write("# The 27 field-scale DEM cases (PHYSICS.md section 5; Dai et al. 2004 Table 4) at the\n"
                  "# REDUCED preset (docs/twin.md \"Field cases, reduced preset\"; written by\n"
                  "# ../make_scenes.py; the groups interleaved), for `wavetank sweep field_cases.yaml --out DIR`;\n"
                  "# sample_data/field_reduced/results.csv is its shipped table.\n"
                  "cases:\n")
        # The groups interleaved, so a sweep stopped early has cases of both.
        free, fric = sorted(rows["frictionless"]), sorted(rows["frictional"])
        order = []
        for i in range(max(len(free), len(fric))):
            order += [(n, "frictionless") for n in free[i:i + 1]]
            order += [(n, "frictional") for n in fric[i:i + 1]]
        for name, group in order:
            out.write(f"  - {{scene: {name}, group: {group}}}\n")


if __name__ == "__main__":
    main()
