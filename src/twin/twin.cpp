#include "twin/twin.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/output.hpp"
#include "twin/checkpoint.hpp"
#include "twin/face_contact.hpp"
#include "twin/feeder.hpp"
#include "twin/granular.hpp"
#include "twin/probes.hpp"
#include "twin/simulation.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::twin {
namespace {

// Thickness lines across the width (strip average, probes.hpp).
constexpr int kProfileLines = 4;
// Without a rafted zone the pile's porosity is measured over the zone probe's seed (floe sizes
// upwave of the orbital gap).
constexpr double kPileSeedSizes = 3.0;

// The near feeder's clock: on a resume of a far_flux scene from the pre-run's result in the
// checkpoint (the clock start it gave must be the scene's: else the scene moved its feeder,
// gap or barrier since), else measured now (the pre-run, the lone-floe probe) or the scene's V.
// `from` says which: "checkpoint" | "pre_run" | "scene" (JSON feeder.drift_from).
NearFeederClock feeder_clock(const Scene& scene, const std::optional<Checkpoint>& resumed,
                             const char*& from) {
  if (resumed && resumed->far_flux && uses_far_flux(scene)) {
    const StoredFarFlux& stored = *resumed->far_flux;
    NearFeederClock clock = near_feeder_clock(scene, stored.far_flux);
    if (clock.start_s != stored.start_s) {
      std::ostringstream msg;
      msg << "the far_flux pre-run's clock start " << stored.start_s
          << " s in the checkpoint is not the scene's " << clock.start_s
          << " s at its V: the scene's feeder changed since; start again without --resume";
      throw InputError(resumed->path, "supply.feeder", msg.str());
    }
    from = "checkpoint";
    return clock;
  }
  NearFeederClock clock = near_feeder_clock(scene);
  from = std::strcmp(clock.drift_source, "scene") == 0 ? "scene" : "pre_run";
  return clock;
}

// Points in floe id order (creation order), the same numbering in every frame whatever the
// engine's spatial sort did in between.
void write_vtp(const std::string& path, const Simulation& sim) {
  const auto& f = sim.floes();
  const std::vector<std::size_t> by_id = sim.index_by_id();
  std::ostringstream o;
  o.precision(9);
  const std::size_t n = f.size();
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n"
       "<PolyData><Piece NumberOfPoints=\""
    << n << "\" NumberOfVerts=\"" << n << "\">\n<PointData Vectors=\"velocity_m_per_s\">\n";
  auto vec_array = [&](const char* name, auto get) {
    o << "<DataArray type=\"Float64\" Name=\"" << name
      << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i : by_id) {
      const Eigen::Vector3d v = get(i);
      o << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
    o << "</DataArray>\n";
  };
  vec_array("velocity_m_per_s", [&](std::size_t i) { return f.v[i]; });
  vec_array("axis",
            [&](std::size_t i) { return Eigen::Vector3d(f.q[i].toRotationMatrix().col(2)); });
  vec_array("body_x",
            [&](std::size_t i) { return Eigen::Vector3d(f.q[i].toRotationMatrix().col(0)); });
  o << "<DataArray type=\"Float64\" Name=\"size_m\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << sim.scene().floes.size_m << '\n';
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"thickness_m\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << sim.shape().thickness_m() << '\n';
  o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"shape\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << static_cast<int>(sim.shape().kind) << '\n';
  o << "</DataArray>\n</PointData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (std::size_t i : by_id) o << f.x[i].x() << ' ' << f.x[i].y() << ' ' << f.x[i].z() << '\n';
  o << "</DataArray></Points>\n<Verts><DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i << '\n';
  o << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i + 1 << '\n';
  o << "</DataArray></Verts>\n</Piece></PolyData></VTKFile>\n";
  write_text_atomic(path, o.str());
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

// The force balance of PHYSICS.md s. 2 as the twin has it over the plateau window: the barrier
// force F_b per unit width, the pile's porosity, and the constants the theory's balance needs to
// give the twin's own h_eq with that force: K_r' = F_b / (rho_i g h^2) and
// K_c = F_b 2k / (C g A^2 k^3 rho_i D^2 (1 - e^{-2kh})) with C = 1 (the rafted zone's; deep-water
// omega^2 = g k as eq 11), and the theory's K_r' from the porosity with phi = 0 (passive
// coefficient 1): 0.5 (1 - n) (1 - rho_i / rho_w).
nlohmann::json force_balance(const Scene& scene, const Derived& d, const Accumulators& acc,
                             const Plateau& pl) {
  const WindowStats barrier = window_stats(acc.t, acc.barrier_n_per_m, pl.window_s);
  const WindowStats porosity = window_stats(acc.t, acc.porosity, pl.window_s);
  const double fb = barrier.mean, fb_sd = barrier.sd, n = porosity.mean, n_sd = porosity.sd;
  const double g = scene.run.gravity_m_per_s2;
  const double rho_i = scene.floes.density_kg_m3;
  const double h = pl.mean_m;
  const double k = d.wave_number_rad_per_m;
  const double a = scene.wave.amplitude_m;
  const double size = scene.floes.size_m;
  const double kr_twin =
      h > 0 ? fb / (rho_i * g * h * h) : std::numeric_limits<double>::quiet_NaN();
  const double drive = g * a * a * k * k * k * rho_i * size * size * -std::expm1(-2.0 * k * h);
  const double kc_twin =
      drive > 0 ? fb * 2.0 * k / drive : std::numeric_limits<double>::quiet_NaN();
  const double kr_theory = 0.5 * (1.0 - n) * (1.0 - rho_i / scene.hydro.water_density_kg_m3);
  return {{"barrier_force_n_per_m", finite_or_null(fb)},
          {"barrier_force_sd_n_per_m", fb_sd},
          {"pile_porosity", finite_or_null(n)},
          {"pile_porosity_sd", n_sd},
          {"window_s", pl.window_s},
          {"thickness_m", h},
          {"kr_prime", finite_or_null(kr_twin)},
          {"kc", finite_or_null(kc_twin)},
          {"kc_over_kr_prime", finite_or_null(kc_twin / kr_twin)},
          {"kr_prime_theory_phi0", finite_or_null(kr_theory)}};
}

long steps_for(double interval_s, double dt) {
  return std::max(1L, static_cast<long>(std::llround(interval_s / dt)));
}

}  // namespace

nlohmann::json simulate(const Scene& scene, const SimulationOptions& options) {
  // Dry spheres with LAMMPS's Hooke/history law run on the granular engine (granular.hpp).
  if (scene.contact.law == ContactLawKind::kHookeHistory) return simulate_granular(scene, options);
  const auto start = std::chrono::steady_clock::now();
  const int previous_threads = omp_get_max_threads();
  if (options.threads > 0) omp_set_num_threads(options.threads);
  struct RestoreThreads {
    int n;
    ~RestoreThreads() { omp_set_num_threads(n); }
  } restore{previous_threads};

  Simulation sim(scene);
  const Derived& d = sim.derived();
  const double dt = d.dt_s;
  Accumulators acc;
  std::optional<Checkpoint> resumed;
  if (!options.resume_path.empty()) {
    // The whole checkpoint first (a bad one exits before any pre-run); the clock is not in the
    // simulation block (set_feed_clock below).
    resumed = read_checkpoint(options.resume_path, scene);
    restore_simulation(*resumed, sim);  // forces restored, not recomputed
    acc = std::move(resumed->acc);
  }
  // A near feeder starts the clock when the far feeder's cover would reach its line (0 else).
  const auto clock_start = std::chrono::steady_clock::now();
  const char* drift_from = "scene";
  const NearFeederClock clock = feeder_clock(scene, resumed, drift_from);
  // The lone-floe probe or the far_flux pre-run (~0 for a given V, a far feeder or a far_flux
  // result from the checkpoint).
  const double clock_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  sim.set_feed_clock(clock);  // the near feeder's schedule (the scene's, or the checkpoint's V)
  if (resumed) {
    check_resumed_step(options.resume_path, sim.time_s(), sim.steps(), clock.start_s, dt);
    // The near feeder's line is the running minimum of the fronts seen (minus the gap): replay.
    for (double x0 : acc.x0) sim.follow_front(x0);
  } else {
    sim.start_clock(clock.start_s);
    sim.place_initial_cover();
    sim.compute_forces();
  }
  nlohmann::json warnings = nlohmann::json::array();
  const double period = sim.wave().period_s();
  // The steps from the clock's start to t (the run's end and its extensions' ends).
  auto steps_to = [&](double t) {
    return static_cast<long>(std::ceil((t - clock.start_s) / dt - 1e-9));
  };
  const long stop_after =
      options.stop_after_s > 0
          ? std::max(0L,
                     static_cast<long>(std::llround((options.stop_after_s - clock.start_s) / dt)))
          : std::numeric_limits<long>::max();
  const long probe_every = steps_for(scene.probes.interval_s, dt);
  const long vtk_every =
      steps_for(options.vtk_every_s > 0 ? options.vtk_every_s : scene.probes.interval_s, dt);
  const long checkpoint_every =
      options.checkpoint_every_s > 0 ? steps_for(options.checkpoint_every_s, dt) : 0;
  if (!options.vtk_dir.empty()) ensure_directory(options.vtk_dir);
  const double ramp_end = scene.wave.ramp_periods * period;
  const double x_from =
      scene.probes.x_from_m < scene.probes.x_to_m ? scene.probes.x_from_m : scene.domain.x_min_m;
  const double x_to =
      scene.probes.x_from_m < scene.probes.x_to_m ? scene.probes.x_to_m : scene.domain.barrier_x_m;
  const double smoothing =
      scene.probes.smoothing_m > 0 ? scene.probes.smoothing_m : 2.0 * scene.floes.size_m;
  const double cover = (scene.supply.feeder ? scene.supply.feeder_concentration
                                            : std::max(scene.supply.initial_concentration, 1e-9)) *
                       sim.shape().thickness_m();

  // The orbital gap at the barrier: floes follow the water away from the wall by up to the
  // peak-to-peak surface excursion 2 A coth(kh) every period (probes.hpp).
  const double kh_barrier = d.wave_number_rad_per_m * scene.domain.water_depth_m;
  const double barrier_gap =
      2.0 * scene.wave.amplitude_m *
      (std::isinf(kh_barrier) || kh_barrier > 20.0 ? 1.0 : 1.0 / std::tanh(kh_barrier));

  if (options.on_frame && !(options.frame_every_s > 0)) {
    throw InputError("", "frame_every_s", "a positive frame interval is needed with on_frame");
  }
  long frame_index = 0;
  if (options.on_frame && sim.time_s() > options.frame_from_s) {  // resumed past the first frames
    frame_index = static_cast<long>(
        std::ceil((sim.time_s() - options.frame_from_s) / options.frame_every_s - 1e-9));
  }
  std::vector<Eigen::Vector3d> frame_x;  // the floes in id order (the engine sorts them in space)
  std::vector<Eigen::Quaterniond> frame_q;
  auto emit_frames = [&] {
    if (!options.on_frame) return;
    const auto& f = sim.floes();
    bool ordered = false;
    while (true) {
      const double frame_t = options.frame_from_s + frame_index * options.frame_every_s;
      if (sim.time_s() < frame_t - 0.5 * dt) return;
      FrameState state;
      state.time_s = sim.time_s();
      state.wave_ramp = sim.wave().ramp(sim.time_s());
      if (!ordered) {
        frame_x.resize(f.size());
        frame_q.resize(f.size());
        for (std::size_t i = 0; i < f.size(); ++i) {
          frame_x[f.id[i]] = f.x[i];
          frame_q[f.id[i]] = f.q[i];
        }
        ordered = true;
      }
      state.x = frame_x;
      state.q = frame_q;
      state.shape = sim.shape().kind;
      state.size_m = scene.floes.size_m;
      state.thickness_m = sim.shape().thickness_m();
      options.on_frame(frame_t, state);
      ++frame_index;
    }
  };
  emit_frames();

  // The compression profile is averaged over the plateau window (the last `window` seconds).
  const double window = scene.probes.plateau_window_s > 0 ? scene.probes.plateau_window_s
                                                          : 0.25 * scene.run.duration_s;
  // The run ends at duration_s, or, with run.max_duration_s, at the first of duration_s + n
  // window (n = 0, 1, ...; not beyond max_duration_s) whose last window is a plateau. A resumed
  // run takes up the end it was running to: the first whose step count is not behind it.
  const ExtensionPlan plan{scene.run.duration_s, window,
                           scene.run.max_duration_s.value_or(scene.run.duration_s)};
  int extension = 0;
  while (extension < plan.extensions() && steps_to(plan.end_s(extension)) < sim.steps()) {
    ++extension;
  }
  double compression_from_s = plan.end_s(extension) - window;
  const double compression_spacing = 0.5 * scene.floes.size_m;
  const std::size_t sections = static_cast<std::size_t>(
      std::ceil((scene.domain.barrier_x_m - scene.domain.x_min_m) / compression_spacing - 1e-9));
  auto reset_compression = [&] {
    acc.compression_sum_n.assign(sections, 0.0);
    acc.compression_steps = 0;
  };
  // The step just taken counts in the profile when it lies in the last window (the run's, or
  // after an extension the new one's: the extended run is then the run of that length).
  auto add_compression_in_window = [&] {
    if (sim.time_s() < compression_from_s) return;
    add_compression(sim, scene.domain.barrier_x_m, compression_spacing, acc.compression_sum_n);
    ++acc.compression_steps;
  };
  if (acc.compression_sum_n.size() != sections) reset_compression();  // fresh (or older checkpoint)
  Progress progress("twin " + scene.name, plan.end_s(extension), options.verbosity);
  long stop = std::min(steps_to(plan.end_s(extension)), stop_after);
  while (true) {
    if (sim.steps() >= stop) {
      // The end: the run's (or its extension's), unless the thickness is still moving and the
      // scene allows another window; stop_after_s (tests) ends it where it is.
      if (stop == stop_after || extension >= plan.extensions() ||
          plateau(acc.t, acc.h, window, scene.probes.plateau_tolerance).reached) {
        break;
      }
      ++extension;
      compression_from_s = plan.end_s(extension) - window;  // now: the new last window
      reset_compression();
      add_compression_in_window();  // the step just taken may lie in the new window too
      stop = std::min(steps_to(plan.end_s(extension)), stop_after);
      progress.set_total(plan.end_s(extension));
      continue;
    }
    // The feeder's checks at the fixed times clock.start_s + k P / 20 (a resumed run's clock is
    // the checkpoint's: the same checks); new floes start with zero force: their first half kick
    // is a free drift.
    if (scene.supply.feeder && feed_check_due(sim.time_s(), dt, clock.start_s, period)) {
      sim.feed();
    }
    sim.step();
    emit_frames();
    const long s = sim.steps();
    {
      // One pass over the floes: the floe-step counts and, after the ramp, the free-floe drift
      // (time-weighted mean x velocity of floes touching nothing).
      const auto& f = sim.floes();
      const bool drift = sim.time_s() > ramp_end;
      long touching = 0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        touching += f.in_contact[i];
        if (drift && !f.in_contact[i] && !f.fixed[i]) {
          acc.drift_sum += f.v[i].x() * dt;
          acc.drift_weight += dt;
        }
      }
      acc.floe_steps[0] += static_cast<long>(f.size()) - touching;
      acc.floe_steps[1] += touching;
      acc.floe_steps[2] += sim.last_stats().dry_floes;
      acc.barrier_sum_n += sim.last_stats().barrier_force_n;
      ++acc.barrier_steps;
      // Every step: a contact's deepest moment lasts a few steps and falls between samples.
      acc.max_overlap = std::max(acc.max_overlap, sim.last_stats().max_overlap_m);
      acc.max_wall_overlap = std::max(acc.max_wall_overlap, sim.last_stats().max_wall_overlap_m);
      acc.crossed_contact_steps += sim.last_stats().crossed_contacts;
      add_compression_in_window();
    }
    if (s % probe_every == 0) {
      const Profile p =
          thickness_profile(sim, scene.probes.points, x_from, x_to, smoothing, kProfileLines);
      const RaftedZone z = rafted_zone(p, cover, scene.floes.size_m, barrier_gap);
      acc.t.push_back(sim.time_s());
      acc.h.push_back(z.thickness_m);
      acc.barrier_n_per_m.push_back(
          acc.barrier_sum_n / std::max<std::int64_t>(1, acc.barrier_steps) / scene.domain.width_m);
      acc.barrier_sum_n = 0.0;
      acc.barrier_steps = 0;
      // The pile: the zone from x0 to the orbital gap, or without a zone its seed (3 sizes).
      const double pile_to = scene.domain.barrier_x_m - barrier_gap;
      const double pile_from = z.present ? z.x0_m : pile_to - kPileSeedSizes * scene.floes.size_m;
      acc.porosity.push_back(pile_porosity(sim, p, pile_from, pile_to));
      if (z.present) {
        acc.x0_t.push_back(sim.time_s());
        acc.x0.push_back(z.x0_m);
        sim.follow_front(z.x0_m);
      }
      acc.kinetic_max = std::max(acc.kinetic_max, sim.kinetic_energy_j());
      acc.contacts_per_floe_sum +=
          sim.floes().size() ? 2.0 * sim.last_stats().contacts / sim.floes().size() : 0.0;
      ++acc.contact_samples;
      std::ostringstream detail;
      detail << "t " << sim.time_s() << " s, " << sim.floes().size() << " floes";
      progress.update(sim.time_s(), detail.str());
    }
    if (!options.vtk_dir.empty() && s % vtk_every == 0) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06ld.vtp", s / vtk_every);
      write_vtp((std::filesystem::path(options.vtk_dir) / name).string(), sim);
    }
    if (checkpoint_every > 0 && !options.checkpoint_path.empty() && s % checkpoint_every == 0) {
      write_checkpoint(options.checkpoint_path, scene, sim, acc, clock);
    }
  }
  progress.finish();

  nlohmann::json out;
  const Profile final_profile =
      thickness_profile(sim, scene.probes.points, x_from, x_to, smoothing, kProfileLines);
  const Plateau pl = plateau(acc.t, acc.h, window, scene.probes.plateau_tolerance);
  out["equilibrium_thickness_m"] = pl.mean_m;
  out["equilibrium_thickness_sd_m"] = pl.sd_m;
  out["equilibrium_reached"] = pl.reached;
  out["plateau"] = {{"window_s", pl.window_s},
                    {"relative_change", pl.relative_change},
                    {"tolerance", scene.probes.plateau_tolerance},
                    {"extensions", extension},
                    {"max_duration_s", plan.max_duration_s}};
  if (!pl.reached) {
    std::ostringstream w;
    w << "no plateau: the rafted-zone thickness changed by " << 100 * pl.relative_change
      << " % over the last " << window << " s (tolerance " << 100 * scene.probes.plateau_tolerance
      << " %)";
    if (extension > 0) w << " after " << extension << " extension(s) of the run to its maximum";
    w << "; equilibrium_thickness_m is the mean over that window";
    warnings.push_back(w.str());
  }
  out["force_balance"] = force_balance(scene, d, acc, pl);
  if (acc.compression_steps > 0) {
    std::vector<double> xs, fs;
    for (std::size_t k = 0; k < acc.compression_sum_n.size(); ++k) {
      xs.push_back(scene.domain.barrier_x_m - (k + 1) * compression_spacing);
      fs.push_back(acc.compression_sum_n[k] / acc.compression_steps / scene.domain.width_m);
    }
    out["force_balance"]["compression_profile"] = {{"x_m", xs}, {"f_n_per_m", fs}};
  }
  out["barrier_force_n_per_m"] = out["force_balance"]["barrier_force_n_per_m"];
  out["pile_porosity"] = out["force_balance"]["pile_porosity"];
  out["barrier_force_history"] = {{"t_s", acc.t}, {"f_n_per_m", acc.barrier_n_per_m}};
  out["profile"] = {{"x_m", final_profile.x_m}, {"thickness_m", final_profile.thickness_m}};
  out["thickness_history"] = {{"t_s", acc.t}, {"h_m", acc.h}};
  out["boundary"] = {{"t_s", acc.x0_t}, {"x0_m", acc.x0}};
  // Upwave advance of x0 over the second half of the record (after the zone has formed).
  std::vector<double> bt, bx;
  for (std::size_t i = 0; i < acc.x0_t.size(); ++i) {
    if (acc.x0_t[i] >= 0.5 * sim.time_s()) {
      bt.push_back(acc.x0_t[i]);
      bx.push_back(acc.x0[i]);
    }
  }
  const double slope = trend(bt, bx);
  out["boundary_speed_m_per_s"] =
      std::isfinite(slope) ? nlohmann::json(-slope) : nlohmann::json(nullptr);
  if (!std::isfinite(slope))
    warnings.push_back("no rafted zone long enough to measure a boundary speed");
  out["drift_speed_m_per_s"] = acc.drift_weight > 0
                                   ? nlohmann::json(acc.drift_sum / acc.drift_weight)
                                   : nlohmann::json(nullptr);
  if (acc.drift_weight <= 0)
    warnings.push_back("no free floe after the ramp: drift speed not measured");
  out["floes"] = sim.floes().size();
  out["floe_steps"] = {
      {"free", acc.floe_steps[0]}, {"touching", acc.floe_steps[1]}, {"dry", acc.floe_steps[2]}};
  if (scene.supply.feeder) {
    const double spacing = feeder_row_spacing_m(scene);
    const int across = feeder_floes_per_row(scene);
    const bool near = scene.supply.feeder_follow == FeederFollow::kPile;
    nlohmann::json fj = {{"follow", near ? "pile" : "none"},
                         {"x_m", scene.supply.feeder_x_m},
                         {"line_x_m", sim.feed_line_x_m()},
                         {"rows", sim.feeder_rows()},
                         {"floes_fed", sim.feeder_rows() * across},
                         {"row_spacing_m", spacing},
                         // The cover's speed at the line: rows placed x spacing per time fed.
                         {"fed_cover_speed_m_per_s",
                          sim.time_s() > clock.start_s
                              ? (sim.feeder_rows() - 1) * spacing / (sim.time_s() - clock.start_s)
                              : 0.0},
                         {"floes_per_row", across}};
    if (near) {
      fj["gap_m"] = scene.supply.feeder_gap_m;
      fj["drift_m_per_s"] = clock.drift_m_per_s;
      fj["drift_source"] = clock.drift_source;
      fj["drift_from"] = drift_from;
      fj["drift_measurement_wall_s"] = clock_wall_s;
      if (clock.far_flux.simulated_s > 0) {
        const FarFlux& ff = clock.far_flux;
        fj["far_flux"] = {{"cover_speed_m_per_s", ff.speed_m_per_s},
                          {"front_speed_m_per_s", finite_or_null(ff.front_speed_m_per_s)},
                          {"settle_s", ff.settle_s},
                          {"window_s", ff.window_s},
                          {"rows_fitted", ff.rows_fitted},
                          {"rows_fed", ff.row_times_s.size()},
                          {"simulated_s", ff.simulated_s},
                          {"dt_s", ff.dt_s},
                          {"floe_steps", ff.floe_steps}};
      }
      fj["clock_start_s"] = clock.start_s;
      fj["rows_waiting"] = sim.feeder_rows_due() - sim.feeder_rows();  // due, the line occupied
    }
    out["feeder"] = fj;
  }
  out["steps"] = sim.steps();
  out["dt_s"] = dt;
  out["simulated_s"] = sim.time_s();
  const double wave_steepness =
      2.0 * scene.wave.amplitude_m * d.wave_number_rad_per_m / (2.0 * waves::kPi);
  const double depth = scene.domain.water_depth_m;
  const double miche =
      0.142 * (std::isinf(depth) ? 1.0 : std::tanh(d.wave_number_rad_per_m * depth));
  if (wave_steepness > miche)
    warnings.push_back(
        "wave steeper than the Miche breaking limit H/lambda = 0.142 tanh kh: linear kinematics "
        "are outside their range");
  for (const std::string& w : sim.wave().validity_warnings()) warnings.push_back(w);
  const double deepest = std::max(acc.max_overlap, acc.max_wall_overlap);
  if (deepest > 0.05 * sim.shape().thickness_m()) {
    std::ostringstream w;
    w << "largest contact overlap " << 100 * deepest / sim.shape().thickness_m() << " % of the "
      << (acc.max_wall_overlap > acc.max_overlap ? "floe thickness, at a wall" : "floe thickness")
      << " (soft contacts: raise stiffness for accuracy)";
    warnings.push_back(w.str());
  }
  out["settings"] = {{"fidelity", fidelity_name(scene.fidelity)},
                     {"dispersion", std::isinf(depth) ? "deep" : "finite_depth"},
                     {"wave_number_rad_per_m", d.wave_number_rad_per_m},
                     {"kh", std::isinf(depth) ? nlohmann::json(nullptr)
                                              : nlohmann::json(d.wave_number_rad_per_m * depth)},
                     {"floe_mass_kg", d.mass.mass_kg},
                     {"floe_volume_m3", d.mass.volume_m3},
                     {"contact_stiffness_n_per_m", d.stiffness_n_per_m},
                     {"contact_damping_ratio", d.damping_ratio},
                     {"contact_damping_ratio_integrator", d.integrator_damping_ratio},
                     {"collision_time_s", d.collision_time_s},
                     {"dt_limit_s", d.limit.dt_limit_s},
                     {"dt_limited_by", d.limit.limited_by},
                     {"dt_mode", scene.run.dt_s ? "fixed" : "auto"},
                     {"still_water_draft_m", d.equilibrium_draft_m},
                     {"stokes_drift_surface_m_per_s", sim.wave().stokes_drift_m_per_s()},
                     {"domain_length_m", scene.domain.barrier_x_m - scene.domain.x_min_m},
                     {"barrier_gap_m", barrier_gap},
                     {"initial_concentration", scene.supply.initial_concentration},
                     {"domain_width_m", scene.domain.width_m},
                     {"duration_s", scene.run.duration_s},
                     {"max_duration_s", plan.max_duration_s},
                     {"threads", options.threads > 0 ? options.threads : omp_get_max_threads()}};
  // The switchable wave and added-mass models (docs/twin.md; all off by default).
  nlohmann::json& models = out["settings"];
  models["wave_theory"] = scene.wave.theory == WaveTheory::kStokes2 ? "stokes2" : "linear";
  models["second_order_amplitude_m"] = sim.wave().second_order_amplitude_m();
  models["attenuation_per_m"] = scene.wave.attenuation_per_m;
  models["attenuation_from_x_m"] = scene.wave.attenuation_from_x_m;
  // The face law in force: spheres have no face and keep the point law whatever the scene says.
  models["contact_face"] = face_in_force_name(sim.face_in_force());
  models["hydro_every_steps"] = sim.hydro_every_steps();
  models["added_mass_coefficients"] = {{"surge", scene.hydro.added_mass_surge},
                                       {"sway", scene.hydro.added_mass_sway},
                                       {"heave", scene.hydro.added_mass_heave}};
  out["contacts"] = {
      {"mean_per_floe",
       acc.contact_samples ? acc.contacts_per_floe_sum / acc.contact_samples : 0.0},
      {"max_overlap_m", acc.max_overlap},
      {"max_overlap_fraction_of_thickness", acc.max_overlap / sim.shape().thickness_m()},
      {"max_wall_overlap_m", acc.max_wall_overlap},
      {"max_wall_overlap_fraction_of_thickness", acc.max_wall_overlap / sim.shape().thickness_m()},
      {"crossed_contact_steps", acc.crossed_contact_steps}};
  out["energy"] = {{"kinetic_final_j", sim.kinetic_energy_j()}, {"kinetic_max_j", acc.kinetic_max}};
  out["warnings"] = warnings;
  out["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace wavetank::twin
