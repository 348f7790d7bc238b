#include "twin/study.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/cpu.hpp"
#include "core/error.hpp"
#include "core/gnuplot.hpp"
#include "core/output.hpp"
#include "core/run_file.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::twin {
namespace {

// Reference solutions use this fraction of the stability limit: 1/16 of the finest studied
// step, so the reference error is < 1/256 of the finest case's (second order).
constexpr double kReferenceSafety = 0.003;
// study_twin.csv's significant digits: the sweep's and the campaign's CSVs' 10 (report/).
constexpr int kCsvSignificantDigits = 10;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

Scene single_floe_scene(double safety) {
  Scene s;
  s.name = "study_single";
  s.domain.x_min_m = -10;
  s.domain.barrier_x_m = 10;
  s.domain.width_m = 2;
  s.domain.water_depth_m = 0.515;
  s.wave.amplitude_m = 0.02;
  s.wave.frequency_hz = 0.86;
  s.wave.ramp_periods = 2;
  s.floes.collision_time_s = 0.015;
  s.run.dt_safety = safety;
  return s;
}

struct Timed {
  double value;
  double wall_s;
};

// Position of a lone tank block after 5 s in run 5's wave.
Timed single_floe(double safety, int repeats) {
  std::vector<double> walls;
  double x = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(single_floe_scene(safety));
    sim.add_floe({0, 1, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    while (sim.time_s() < 5.0 - 0.5 * sim.derived().dt_s) sim.step();
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    x = sim.floes().x[0].x();
  }
  return {x, median(walls)};
}

// Rebound ratio of a binary collision (e = 0.25) at this safety factor.
Timed collision(double safety, int repeats) {
  std::vector<double> walls;
  double ratio = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    Scene s = single_floe_scene(safety);
    s.hydro.buoyancy = s.hydro.froude_krylov = false;
    s.hydro.form_drag = s.hydro.skin_drag = s.hydro.linear_damping = 0;
    Simulation sim(s);
    sim.add_floe({-0.03, 1, 0}, {0.2, 0, 0}, Eigen::Quaterniond::Identity());
    sim.add_floe({0.03, 1, 0}, {-0.2, 0, 0}, Eigen::Quaterniond::Identity());
    sim.compute_forces();
    bool touched = false;
    for (long i = 0; i < 10000000; ++i) {
      sim.step();
      const bool touching = sim.last_stats().contacts > 0;
      touched = touched || touching;
      if (touched && !touching) break;
    }
    ratio = (sim.floes().v[1].x() - sim.floes().v[0].x()) / 0.4;
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {ratio, median(walls)};
}

// One feeder-study run: the theory's quantities, the cost and where the floe-steps went.
nlohmann::json feeder_row(const std::string& label, const Scene& scene) {
  SimulationOptions so;
  so.threads = 1;
  const double cpu0 = process_cpu_s();
  const auto j = simulate(scene, so);
  const double cpu = process_cpu_s() - cpu0;
  const auto& bt = j["boundary"]["t_s"];
  nlohmann::json row = {{"case", "feeder"},
                        {"setting", label},
                        {"equilibrium_thickness_m", j["equilibrium_thickness_m"]},
                        {"equilibrium_thickness_sd_m", j["equilibrium_thickness_sd_m"]},
                        {"equilibrium_reached", j["equilibrium_reached"]},
                        {"boundary_speed_m_per_s", j["boundary_speed_m_per_s"]},
                        {"drift_speed_m_per_s", j["drift_speed_m_per_s"]},
                        {"zone_first_t_s", bt.empty() ? nlohmann::json(nullptr) : bt.front()},
                        {"floes", j["floes"]},
                        {"steps", j["steps"]},
                        {"dt_s", j["dt_s"]},
                        {"floe_steps", j["floe_steps"]},
                        {"feeder", j["feeder"]},
                        {"wall_s", j["wall_s"]},
                        {"cpu_s", cpu}};
  const double floe_steps =
      j["floe_steps"]["free"].get<double>() + j["floe_steps"]["touching"].get<double>();
  row["us_per_floe_step"] = floe_steps > 0 ? 1e6 * cpu / floe_steps : 0.0;
  return row;
}

double relative_difference(const nlohmann::json& a, const nlohmann::json& b, const char* key) {
  if (!a[key].is_number() || !b[key].is_number()) return std::nan("");
  const double ref = b[key].get<double>();
  return (a[key].get<double>() - ref) / std::fabs(ref);
}

// A feeder row with its seed ensemble: the row itself is the run at the scene's supply.seed
// (what one seed gives); row["ensemble"] adds seed + 1, ... (seeds in all): each seed's h_eq,
// V and t0 (the far_flux pre-run must not depend on the seed) and the ensemble's mean and
// standard error of h_eq.
nlohmann::json ensemble_feeder_row(const std::string& label, const Scene& scene, int seeds,
                                   EnsembleSummary& summary) {
  nlohmann::json row = feeder_row(label, scene);
  nlohmann::json per_seed = nlohmann::json::array();
  std::vector<double> h_m;
  auto add = [&](unsigned seed, const nlohmann::json& r) {
    const nlohmann::json& fj = r["feeder"];
    per_seed.push_back(
        {{"seed", seed},
         {"equilibrium_thickness_m", r["equilibrium_thickness_m"]},
         {"equilibrium_thickness_sd_m", r["equilibrium_thickness_sd_m"]},
         {"equilibrium_reached", r["equilibrium_reached"]},
         {"floes", r["floes"]},
         {"rows", fj.value("rows", nlohmann::json(nullptr))},
         {"feeder_drift_m_per_s", fj.value("drift_m_per_s", nlohmann::json(nullptr))},
         {"clock_start_s", fj.value("clock_start_s", nlohmann::json(nullptr))},
         {"cpu_s", r["cpu_s"]}});
    h_m.push_back(number_or_nan(r, "equilibrium_thickness_m"));
  };
  add(scene.supply.seed, row);
  for (int i = 1; i < seeds; ++i) {
    Scene other = scene;
    other.supply.seed = scene.supply.seed + static_cast<unsigned>(i);
    add(other.supply.seed, feeder_row(label, other));
  }
  summary = summarize_ensemble(h_m);
  row["ensemble"] = {{"seeds", seeds},
                     {"per_seed", per_seed},
                     {"mean_equilibrium_thickness_m", summary.mean_m},
                     {"sd_equilibrium_thickness_m", summary.sd_m},
                     {"standard_error_equilibrium_thickness_m", summary.standard_error_m}};
  return row;
}

// The tank row run at the full preset's numerics on the default's strip (StudyOptions).
constexpr const char* kFullNumericsRow = "default_full_numerics";

// h_eq (with the plateau's sd) of each tank row against its wall time; the full-numerics row's
// h_eq as the reference line when it was run.
void draw_tank_rows(const std::string& data, double reference_mm, double amplitude_m,
                    const std::string& png) {
  std::ostringstream gp;
  gp << "set logscale x\nset xlabel 'wall time (s)'\nset ylabel 'h_{eq} (mm)'\nset grid\n"
        "set key top left\nset offsets graph 0.1, graph 0.3, graph 0.1, graph 0.1\n"
        "set title 'twin tank presets (run 5 geometry, A = "
     << 1e3 * amplitude_m
     << " mm): h_{eq} +- plateau sd against run time'\n"
        "plot 'tank.dat' using 1:2:3 with yerrorbars pt 7 title 'h_{eq} of the row', "
        "'' using 1:2:4 with labels left offset 1,0 font ',8' noenhanced notitle";
  if (std::isfinite(reference_mm)) {
    gp << ", " << reference_mm << " with lines dt 2 title 'default strip at full numerics'";
  }
  gp << '\n';
  render_png(gp.str(), {{"tank.dat", data}}, png);
}

RunSpec tank_run() {
  RunSpec run;
  run.id = "study_run5";
  run.water_depth_m = 0.515;
  run.nominal_frequency_hz = 0.86;
  run.barrier_x_m = 15.0;
  return run;
}

}  // namespace

Scene reduced_field_scene() {
  Scene s;
  s.name = "reduced_field";
  s.fidelity = Fidelity::kFull;
  s.domain.x_min_m = 0.0;
  s.domain.barrier_x_m = 150.0;
  s.domain.width_m = 2.5;  // 2 floes a row: the field's fed density (3 a row in 3.75 m)
  s.domain.water_depth_m = std::numeric_limits<double>::infinity();
  s.wave.amplitude_m = 2.5;  // H 5 m: drifts (and piles) ~3 x faster than H 3 m
  const double k = 2.0 * waves::kPi / 80.0;
  s.wave.frequency_hz = std::sqrt(9.81 * k) / (2.0 * waves::kPi);
  s.wave.ramp_periods = 3.0;
  s.floes.shape = ShapeKind::kDisc;
  s.floes.size_m = 1.0;
  s.floes.thickness_m = 0.167;
  s.floes.stiffness_n_per_m = 167000.0;
  s.supply.feeder = true;
  s.supply.feeder_concentration = 0.8;
  s.supply.feeder_x_m = 1.0;
  s.hydro.drag_on = DragOn::kBottomLayer;
  s.hydro.quadrature = 2;
  s.run.duration_s = 1000.0;
  s.probes.points = 1500;
  s.probes.interval_s = 5.0;
  s.probes.smoothing_m = 2.0;
  validate_scene(s);
  return s;
}

EnsembleSummary summarize_ensemble(const std::vector<double>& values_m) {
  EnsembleSummary e;
  e.n = static_cast<int>(values_m.size());
  if (e.n < 1) throw InputError("", "--seeds", "an ensemble needs at least one run");
  double sum = 0.0;
  for (double v : values_m) sum += v;
  e.mean_m = sum / e.n;
  if (e.n < 2) {
    e.sd_m = e.standard_error_m = std::nan("");
    return e;
  }
  double ss = 0.0;
  for (double v : values_m) ss += (v - e.mean_m) * (v - e.mean_m);
  e.sd_m = std::sqrt(ss / (e.n - 1));
  e.standard_error_m = e.sd_m / std::sqrt(static_cast<double>(e.n));
  return e;
}

DtCheck ensemble_dt_check(const EnsembleSummary& run, const EnsembleSummary& quarter,
                          double threshold) {
  DtCheck c;
  c.threshold = threshold;
  const double q = quarter.mean_m;
  c.relative_difference = (run.mean_m - q) / std::fabs(q);
  if (run.n < 2 || quarter.n < 2) {
    c.relative_difference_se = c.dof = c.t_quantile = std::nan("");
    c.verdict = "no_noise_estimate";
    return c;
  }
  // Var(d) = se_run^2 / q^2 + run^2 se_q^2 / q^4 (first order in the standard errors).
  const double a = std::pow(run.standard_error_m / q, 2);
  const double b = std::pow(run.mean_m * quarter.standard_error_m / (q * q), 2);
  c.relative_difference_se = std::sqrt(a + b);
  if (a + b > 0.0) {
    c.dof = (a + b) * (a + b) / (a * a / (run.n - 1) + b * b / (quarter.n - 1));
    c.t_quantile = gsl_cdf_tdist_Pinv(0.95, c.dof);
  } else {  // every seed gave the same h_eq in both ensembles: no scatter, d is exact
    c.dof = std::numeric_limits<double>::infinity();
    c.t_quantile = gsl_cdf_ugaussian_Pinv(0.95);
  }
  const double d = std::fabs(c.relative_difference);
  const double margin = c.t_quantile * c.relative_difference_se;
  if (!std::isfinite(d)) {
    c.verdict = "no_noise_estimate";
  } else if (d + margin < threshold) {
    c.verdict = "pass";
  } else if (d - margin > threshold) {
    c.verdict = "fail";
  } else {
    c.verdict = "undecided";
  }
  return c;
}

Scene quarter_step_scene(const Scene& scene) {
  Scene quarter = scene;
  quarter.name = scene.name + "_dt_quarter";
  if (quarter.run.dt_s) {
    quarter.run.dt_s = 0.25 * *quarter.run.dt_s;
  } else {
    quarter.run.dt_safety *= 0.25;  // auto dt scales with dt_safety
  }
  // The whole chain: the far_flux pre-run at a quarter of its own step too.
  quarter.supply.feeder_far_flux_dt_safety *= 0.25;
  return quarter;
}

nlohmann::json run_twin_study(const StudyOptions& o) {
  if (o.feeder_seeds < 1) {
    throw InputError("", "--seeds",
                     "must be >= 1 (runs per dt row), got " + std::to_string(o.feeder_seeds));
  }
  ensure_directory(o.out_dir);
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv;
  // The stream's default 6 digits are too few to difference two study rows.
  csv.precision(kCsvSignificantDigits);
  csv << "case,setting,dt_s,error,wall_s,value\n";
  // The lone floe's fine-step reference, only when there are steps to compare with it.
  const double x_ref = o.dt_safety.empty() ? 0.0 : single_floe(kReferenceSafety, 1).value;
  std::ostringstream single_dat, collision_dat;
  for (double safety : o.dt_safety) {
    const double dt = Simulation(single_floe_scene(safety)).derived().dt_s;
    const Timed a = single_floe(safety, o.repeats);
    const double err = std::fabs(a.value - x_ref);
    csv << "single_floe_position," << safety << ',' << dt << ',' << err << ',' << a.wall_s << ','
        << a.value << '\n';
    single_dat << a.wall_s << ' ' << std::max(err, 1e-16) << ' ' << safety << '\n';
    rows.push_back({{"case", "single_floe_position"},
                    {"dt_safety", safety},
                    {"dt_s", dt},
                    {"error_m", err},
                    {"wall_s", a.wall_s}});
    const Timed c = collision(safety, o.repeats);
    const double cerr = std::fabs(c.value / 0.25 - 1.0);
    csv << "collision_restitution," << safety << ',' << dt << ',' << cerr << ',' << c.wall_s << ','
        << c.value << '\n';
    collision_dat << c.wall_s << ' ' << std::max(cerr, 1e-16) << ' ' << safety << '\n';
    rows.push_back({{"case", "collision_restitution"},
                    {"dt_safety", safety},
                    {"dt_s", dt},
                    {"relative_error", cerr},
                    {"wall_s", c.wall_s}});
  }
  if (o.tank) {
    std::vector<std::pair<std::string, Scene>> cases;
    cases.emplace_back("low", scene_from_run(tank_run(), o.tank_amplitude_m, 0.86, Fidelity::kLow));
    cases.emplace_back("default",
                       scene_from_run(tank_run(), o.tank_amplitude_m, 0.86, Fidelity::kDefault));
    Scene undamped = cases.back().second;
    undamped.hydro.linear_damping = 0.0;
    cases.emplace_back("default_linear_damping_0", undamped);
    // k_n x 4 (collision time halved): h_eq must not depend on the contact softness.
    Scene stiff = cases[1].second;
    stiff.floes.collision_time_s = 0.5 * stiff.floes.collision_time_s.value();
    cases.emplace_back("default_stiffness_x4", stiff);
    // The switchable models (docs/twin.md): the wave damped by the cover from its upwave edge
    // (0.2 1/m: A at the barrier ~0.8 of A0 on this strip), and heave added mass C_a = 2 (a
    // thin disc's free-surface value for the tank's blocks).
    Scene damped = cases[1].second;
    damped.wave.attenuation_per_m = 0.2;
    damped.wave.attenuation_from_x_m = damped.supply.initial_x_from_m;
    cases.emplace_back("default_ice_damping_0.2_per_m", damped);
    Scene added = cases[1].second;
    added.hydro.added_mass_heave = 2.0;
    cases.emplace_back("default_added_mass_heave_2", added);
    if (o.full_numerics) {
      // The default's strip, supply and duration at the full preset's numerics: the reference
      // for the numerical error of the presets (the figure study_twin_tank.png).
      Scene fine = cases[1].second;
      apply_tank_numerics(fine, Fidelity::kFull);
      cases.emplace_back(kFullNumericsRow, fine);
    }
    if (o.full_fidelity) {
      cases.emplace_back("full",
                         scene_from_run(tank_run(), o.tank_amplitude_m, 0.86, Fidelity::kFull));
    }
    // Every row runs its preset's duration exactly (not on to its plateau: run.max_duration_s),
    // so the numerics are compared over the same simulated time.
    for (auto& c : cases) c.second.run.max_duration_s.reset();
    std::vector<nlohmann::json> tank_rows;
    for (const auto& [label, scene] : cases) {
      SimulationOptions so;
      const auto j = simulate(scene, so);
      tank_rows.push_back({{"case", "tank_fidelity"},
                           {"setting", label},
                           {"dt_s", j["dt_s"]},
                           {"equilibrium_thickness_m", j["equilibrium_thickness_m"]},
                           {"equilibrium_thickness_sd_m", j["equilibrium_thickness_sd_m"]},
                           {"drift_speed_m_per_s", j["drift_speed_m_per_s"]},
                           {"equilibrium_reached", j["equilibrium_reached"]},
                           {"floes", j["floes"]},
                           {"max_overlap_fraction_of_thickness",
                            j["contacts"]["max_overlap_fraction_of_thickness"]},
                           {"wall_s", j["wall_s"]}});
    }
    const nlohmann::json* reference = nullptr;
    for (const auto& r : tank_rows) {
      if (r["setting"] == kFullNumericsRow) reference = &r;
    }
    std::ostringstream tank_dat;
    for (auto& r : tank_rows) {
      // The csv's error column: |h_eq - h_eq(full numerics)| / h_eq(full numerics), when run.
      const double err =
          reference ? std::fabs(relative_difference(r, *reference, "equilibrium_thickness_m"))
                    : std::nan("");
      if (reference) {
        r["relative_difference_to_full_numerics_equilibrium_thickness"] =
            relative_difference(r, *reference, "equilibrium_thickness_m");
      }
      const double h = number_or_nan(r, "equilibrium_thickness_m");
      csv << "tank_fidelity," << r["setting"].get<std::string>() << ',' << r["dt_s"].get<double>()
          << ',';
      if (reference) csv << err;  // as the other columns: kCsvSignificantDigits
      csv << ',' << r["wall_s"].get<double>() << ',' << h << '\n';
      tank_dat << r["wall_s"].get<double>() << ' ' << 1e3 * h << ' '
               << 1e3 * number_or_nan(r, "equilibrium_thickness_sd_m") << ' '
               << r["setting"].get<std::string>() << '\n';
      rows.push_back(r);
    }
    if (gnuplot_available()) {
      draw_tank_rows(
          tank_dat.str(),
          reference ? 1e3 * number_or_nan(*reference, "equilibrium_thickness_m") : std::nan(""),
          o.tank_amplitude_m, (std::filesystem::path(o.out_dir) / "study_twin_tank.png").string());
    }
  }
  if (o.feeder) {
    const Scene given = o.feeder_scene.empty() ? reduced_field_scene() : read_scene(o.feeder_scene);
    // A scene that is already a near feeder is the near row itself (no far run: the dt check of
    // a case too long to run with the far feeder, e.g. a paper-grade field scene).
    const bool given_near =
        given.supply.feeder && given.supply.feeder_follow == FeederFollow::kPile;
    Scene near = given;
    if (!given_near) {
      near.name = given.name + "_near";
      near.supply.feeder_follow = FeederFollow::kPile;
      near.supply.feeder_gap_m = o.feeder_gap_m;
      validate_scene(near);
    }
    auto csv_row = [&](const nlohmann::json& r, double error) {
      csv << "feeder," << r["setting"].get<std::string>() << ',' << r["dt_s"].get<double>() << ','
          << error << ',' << r["wall_s"].get<double>() << ','
          << (r["equilibrium_thickness_m"].is_number() ? r["equilibrium_thickness_m"].get<double>()
                                                       : std::nan(""))
          << '\n';
    };
    EnsembleSummary near_ensemble;
    nlohmann::json near_row = ensemble_feeder_row("near", near, o.feeder_seeds, near_ensemble);
    if (!given_near) {
      nlohmann::json far_row = feeder_row("far", given);
      auto against_far = [&](nlohmann::json& r) {
        for (const char* key : {"equilibrium_thickness_m", "boundary_speed_m_per_s"}) {
          r[std::string("relative_difference_to_far_") + key] =
              relative_difference(r, far_row, key);
        }
      };
      against_far(near_row);
      rows.push_back(far_row);
      rows.push_back(near_row);
      csv_row(far_row, 0.0);
      csv_row(near_row, relative_difference(near_row, far_row, "equilibrium_thickness_m"));
      // The near feeder at the far feeder's own flux: V = the far run's fed cover speed (rows x
      // spacing / time fed, i.e. its flux over C0 W / size^2) instead of a lone floe's drift, for
      // both the clock and the stream (docs/twin.md: where rows collide the far cover outruns a
      // lone floe, and the far feeder's flux is its rule's).
      const double far_speed = far_row["feeder"]["fed_cover_speed_m_per_s"].get<double>();
      if (far_speed > 0) {
        Scene matched = near;
        matched.name = near.name + "_far_flux";
        matched.supply.feeder_drift_m_per_s = far_speed;
        validate_scene(matched);
        nlohmann::json m = feeder_row("near_far_flux", matched);
        against_far(m);
        rows.push_back(m);
        csv_row(m, relative_difference(m, far_row, "equilibrium_thickness_m"));
      }
      // The same without the far run: V from the near feeder's own far-feeder pre-run
      // (supply.feeder.drift: far_flux), what a field scene can afford.
      Scene prerun = near;
      prerun.name = near.name + "_far_flux_prerun";
      prerun.supply.feeder_drift_m_per_s.reset();
      prerun.supply.feeder_drift = FeederDrift::kFarFlux;
      nlohmann::json p = feeder_row("near_far_flux_prerun", prerun);
      against_far(p);
      rows.push_back(p);
      csv_row(p, relative_difference(p, far_row, "equilibrium_thickness_m"));
    } else {
      rows.push_back(near_row);
      csv_row(near_row, std::nan(""));
    }
    if (o.feeder_quarter_dt) {
      // The dt check: h_eq at a quarter of the step.
      const Scene quarter = quarter_step_scene(near);
      EnsembleSummary quarter_ensemble;
      nlohmann::json q =
          ensemble_feeder_row("near_dt_quarter", quarter, o.feeder_seeds, quarter_ensemble);
      const double dh = relative_difference(near_row, q, "equilibrium_thickness_m");
      q["relative_difference_of_near_to_this_equilibrium_thickness_m"] = dh;
      // The ensemble dt check: the difference of the means against the realization noise.
      const DtCheck c = ensemble_dt_check(near_ensemble, quarter_ensemble);
      q["dt_check"] = {
          {"seeds", o.feeder_seeds},
          {"relative_difference_of_means", c.relative_difference},
          {"relative_difference_standard_error", c.relative_difference_se},
          {"degrees_of_freedom", c.dof},
          {"t_quantile_0_95", c.t_quantile},
          {"threshold", c.threshold},
          {"criterion",
           "pass: |d| + t(0.95, dof) se < threshold; fail: |d| - t(0.95, dof) se > threshold; "
           "else undecided (two one-sided tests at 5 %, Welch dof)"},
          {"verdict", c.verdict}};
      rows.push_back(q);
      csv_row(q, dh);
    }
  }
  const std::string csv_path = (std::filesystem::path(o.out_dir) / "study_twin.csv").string();
  write_text_atomic(csv_path, csv.str());
  nlohmann::json out;
  out["csv"] = csv_path;
  out["rows"] = rows;
  if (gnuplot_available() && !o.dt_safety.empty()) {  // the dt figure, when dt rows were run
    std::ostringstream gp;
    gp << "set logscale xy\nset xlabel 'wall time (s)'\nset ylabel 'error'\nset grid\n"
          "set title 'twin: error against run time for dt = safety x stability limit'\n"
          "plot 'single.dat' using 1:2 with linespoints title 'lone floe position after 5 s (m)', "
          "'' using 1:2:(sprintf('%g', $3)) with labels offset 1,1 notitle, "
          "'collision.dat' using 1:2 with linespoints title 'restitution, relative', "
          "'' using 1:2:(sprintf('%g', $3)) with labels offset 1,-1 notitle\n";
    const std::string png = (std::filesystem::path(o.out_dir) / "study_twin.png").string();
    render_png(gp.str(), {{"single.dat", single_dat.str()}, {"collision.dat", collision_dat.str()}},
               png);
    out["png"] = png;
  }
  return out;
}

}  // namespace wavetank::twin
