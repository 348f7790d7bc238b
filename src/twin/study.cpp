#include "twin/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/gnuplot.hpp"
#include "core/output.hpp"
#include "core/run_file.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

// Reference solutions use this fraction of the stability limit: 1/16 of the finest studied
// step, so the reference error is < 1/256 of the finest case's (second order).
constexpr double kReferenceSafety = 0.003;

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

RunSpec tank_run() {
  RunSpec run;
  run.id = "study_run5";
  run.water_depth_m = 0.515;
  run.nominal_frequency_hz = 0.86;
  run.barrier_x_m = 15.0;
  return run;
}

}  // namespace

nlohmann::json run_twin_study(const StudyOptions& o) {
  ensure_directory(o.out_dir);
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv;
  csv << "case,setting,dt_s,error,wall_s,value\n";
  const double x_ref = single_floe(kReferenceSafety, 1).value;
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
    if (o.full_fidelity) {
      cases.emplace_back("full",
                         scene_from_run(tank_run(), o.tank_amplitude_m, 0.86, Fidelity::kFull));
    }
    for (const auto& [label, scene] : cases) {
      SimulationOptions so;
      const auto j = simulate(scene, so);
      csv << "tank_fidelity," << label << ',' << j["dt_s"].get<double>() << ",,"
          << j["wall_s"].get<double>() << ',' << j["equilibrium_thickness_m"].get<double>() << '\n';
      rows.push_back({{"case", "tank_fidelity"},
                      {"setting", label},
                      {"equilibrium_thickness_m", j["equilibrium_thickness_m"]},
                      {"drift_speed_m_per_s", j["drift_speed_m_per_s"]},
                      {"equilibrium_reached", j["equilibrium_reached"]},
                      {"floes", j["floes"]},
                      {"max_overlap_fraction_of_thickness",
                       j["contacts"]["max_overlap_fraction_of_thickness"]},
                      {"wall_s", j["wall_s"]}});
    }
  }
  const std::string csv_path = (std::filesystem::path(o.out_dir) / "study_twin.csv").string();
  write_text_atomic(csv_path, csv.str());
  nlohmann::json out;
  out["csv"] = csv_path;
  out["rows"] = rows;
  if (gnuplot_available()) {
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
