// The granular engine (LAMMPS-compatible Hooke/history spheres) against closed-form mechanics:
// binary restitution of the damped linear spring, the 5/7 rolling speed of a sphere sliding on
// a frictional floor, momentum conservation through neighbour rebuilds and re-sorting, and the
// strict scene validation of contact.law hooke_history.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "core/error.hpp"
#include "scene_helpers.hpp"
#include "twin/granular.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

// LJ-like units of the peer benchmark: d = 1, m = 1.
constexpr double kPi = 3.14159265358979323846;
constexpr double kUnitMassDensity = 6.0 / kPi;

Scene granular_box(double gravity, double friction) {
  Scene s;
  s.name = "granular-test";
  s.domain.x_min_m = 0.0;
  s.domain.barrier_x_m = 20.0;
  s.domain.width_m = 10.0;
  s.domain.sides = SideBoundary::kPeriodic;
  s.domain.periodic_x = true;
  s.domain.water_depth_m = std::numeric_limits<double>::infinity();
  s.floes.shape = ShapeKind::kSphere;
  s.floes.size_m = 1.0;
  s.floes.thickness_m = 1.0;
  s.floes.density_kg_m3 = kUnitMassDensity;
  s.floes.friction = friction;
  s.contact.law = ContactLawKind::kHookeHistory;
  s.contact.kn_n_per_m = 2.0e4;
  s.contact.kt_n_per_m = 2.0 / 7.0 * 2.0e4;
  s.contact.gamma_n_per_s = 161.4;
  s.contact.gamma_t_per_s = 80.7;
  s.contact.skin_m = 0.1;
  s.hydro.buoyancy = false;
  s.hydro.froude_krylov = false;
  s.hydro.form_drag = s.hydro.skin_drag = s.hydro.vertical_drag = s.hydro.linear_damping = 0.0;
  s.wave.amplitude_m = 0.0;
  s.run.gravity_m_per_s2 = gravity;
  return s;
}

TEST(Granular, BinaryRestitutionMatchesTheDampedSpring) {
  // Head-on collision, no gravity: the outgoing/incoming relative speed of a linear
  // spring-dashpot is exp(-gamma_n t_c / 2) with t_c = pi / sqrt(kn/m_eff - gamma_n^2/4);
  // for these constants e = 0.250. At t_c / dt ~ 170 steps the Verlet error is well below
  // 0.5 % (it is O((dt/t_c)^2)); the cut-off of the pulling tail is what LAMMPS does too.
  Scene s = granular_box(0.0, 0.0);
  GranularSystem sys(s);
  const double tc = sys.law().collision_time_s(0.5 * sys.mass_kg());
  s.run.dt_s = tc / 170.0;
  GranularSystem run(s);
  const double v0 = 0.1;
  run.add_particle(5.0, 5.0, 5.0, v0, 0, 0);
  run.add_particle(6.2, 5.0, 5.0, -v0, 0, 0);
  run.setup();
  const double expected = std::exp(-0.5 * s.contact.gamma_n_per_s * tc);
  EXPECT_NEAR(expected, 0.25, 0.002);
  for (int k = 0; k < 20000; ++k) run.step();
  const auto& p = run.particles();
  const int a = p.id[0] == 0 ? 0 : 1, b = 1 - a;
  const double v_rel_out = p.s[b].vx - p.s[a].vx;
  EXPECT_NEAR(v_rel_out / (2.0 * v0), expected, 0.005 * expected);
  EXPECT_NEAR(p.s[a].vx + p.s[b].vx, 0.0, 1e-12);  // momentum
}

TEST(Granular, CollisionAcrossThePeriodicSeam) {
  // The same collision through the x seam (x = 0 = 20) gives the same rebound.
  Scene s = granular_box(0.0, 0.0);
  GranularSystem probe(s);
  s.run.dt_s = probe.law().collision_time_s(0.5 * probe.mass_kg()) / 170.0;
  GranularSystem run(s);
  run.add_particle(19.4, 5.0, 5.0, 0.1, 0, 0);
  run.add_particle(0.6, 5.0, 5.0, -0.1, 0, 0);
  run.setup();
  for (int k = 0; k < 20000; ++k) run.step();
  const auto& p = run.particles();
  const int a = p.id[0] == 0 ? 0 : 1, b = 1 - a;
  const double e = std::exp(-0.5 * s.contact.gamma_n_per_s * probe.law().collision_time_s(0.5));
  EXPECT_NEAR((p.s[b].vx - p.s[a].vx) / 0.2, e, 0.005 * e);
}

TEST(Granular, SlidingSphereRollsAtFiveSeventhsOnTheFloor) {
  // A solid sphere launched sliding without spin on a frictional floor ends rolling at
  // v = 5/7 v0 whatever mu (angular momentum about the contact point is conserved); it
  // gets there after t = 2 v0 / (7 mu g). The floor's tangential spring then leaves a small
  // oscillation, averaged out here over the last 2000 steps.
  Scene s = granular_box(1.0, 0.5);
  s.domain.floor = true;
  s.domain.floor_z_m = 0.0;
  s.domain.floor_friction = 0.3;
  s.run.dt_s = 5e-4;
  GranularSystem run(s);
  const double v0 = 2.0;
  // Resting height: the floor spring carries m g (overlap m g / kn).
  run.add_particle(5.0, 5.0, 0.5 - 1.0 / 2.0e4, v0, 0, 0);
  run.setup();
  const double t_roll = 2.0 * v0 / (7.0 * 0.3 * 1.0);
  const int steps = static_cast<int>(1.5 * t_roll / 5e-4);
  for (int k = 0; k < steps; ++k) run.step();
  double v_mean = 0.0, w_mean = 0.0;
  const int window = 2000;
  for (int k = 0; k < window; ++k) {
    run.step();
    v_mean += run.particles().s[0].vx / window;
    w_mean += run.particles().s[0].wy / window;
  }
  EXPECT_NEAR(v_mean, 5.0 / 7.0 * v0, 0.005 * v0);
  EXPECT_NEAR(w_mean * 0.5, v_mean, 0.005 * v0);  // rolling: omega r = v
  EXPECT_EQ(run.floor_contacts(), 1);
}

TEST(Granular, FrictionalGasConservesMomentumThroughRebuildsAndSorting) {
  // 400 spheres in a periodic box, no gravity, no floor, frictional contacts: pair forces are
  // equal and opposite, so total momentum stays at its initial value to rounding while the
  // neighbour list is rebuilt and the particles re-sorted many times; tangential history must
  // follow the pairs (a lost history would still conserve momentum, so also check energy
  // decreases monotonically, which dissipative contacts guarantee).
  Scene s = granular_box(0.0, 0.5);
  s.domain.barrier_x_m = 12.0;
  s.domain.width_m = 12.0;
  s.run.dt_s = 5e-4;
  GranularSystem run(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double px = 0, py = 0, pz = 0;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      for (int k = 0; k < 4; ++k) {
        const double vx = u(rng), vy = u(rng), vz = u(rng);
        run.add_particle(0.6 + 1.2 * i, 0.6 + 1.2 * j, 0.6 + 1.2 * k, vx, vy, vz);
        px += vx;
        py += vy;
        pz += vz;
      }
    }
  }
  run.setup();
  double energy = run.kinetic_energy_j() + run.rotational_energy_j();
  const double e0 = energy;
  for (int k = 0; k < 4000; ++k) {
    run.step();
    if (k % 100 == 99) {
      const double e = run.kinetic_energy_j() + run.rotational_energy_j();
      EXPECT_LE(e, energy * (1.0 + 1e-9)) << "step " << k;
      energy = e;
    }
  }
  double qx = 0, qy = 0, qz = 0;
  for (const GranularParticle& p : run.particles().s) {
    qx += p.vx;
    qy += p.vy;
    qz += p.vz;
  }
  EXPECT_NEAR(qx, px, 1e-9);
  EXPECT_NEAR(qy, py, 1e-9);
  EXPECT_NEAR(qz, pz, 1e-9);
  EXPECT_GT(run.rebuilds(), 10);
  EXPECT_LT(energy, 0.9 * e0);  // collisions happened
}

using testing::kGranularScene;

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("test text lacks " + from);
  return text.replace(pos, from.size(), to);
}

std::string field_of(const std::string& text) {
  return testing::refused_field(text, "g.scene.yaml");
}

TEST(Granular, SceneKeysParseWithLammpsDefaults) {
  const Scene s = parse_scene(kGranularScene, "g.scene.yaml");
  EXPECT_EQ(s.contact.law, ContactLawKind::kHookeHistory);
  EXPECT_DOUBLE_EQ(s.contact.kt_n_per_m, 2.0 / 7.0 * 2.0e4);
  EXPECT_DOUBLE_EQ(s.contact.gamma_t_per_s, 0.5 * 161.4);
  EXPECT_DOUBLE_EQ(s.contact.skin_m, 0.1);
  EXPECT_TRUE(s.domain.floor);
  EXPECT_DOUBLE_EQ(s.domain.floor_friction, 0.5);
}

TEST(Granular, SceneValidationNamesTheKey) {
  EXPECT_EQ(field_of(replace(kGranularScene, "buoyancy: false", "buoyancy: true")),
            "hydrodynamics");
  EXPECT_EQ(field_of(replace(kGranularScene, "periodic_x: true", "periodic_x: false")),
            "domain.periodic_x");
  EXPECT_EQ(field_of(replace(kGranularScene, "shape: sphere", "shape: disc, thickness_m: 0.2")),
            "floes.shape");
  EXPECT_NE(field_of(replace(kGranularScene, "gamma_n_per_s: 161.4", "gamma_n: 161.4")), "");
  EXPECT_EQ(field_of(replace(kGranularScene,
                             "{law: hooke_history, kn_n_per_m: 2.0e4, gamma_n_per_s: 161.4}",
                             "{law: spring_dashpot}")),
            "domain.periodic_x");
  // Keys the engine would ignore are refused.
  EXPECT_EQ(field_of(replace(kGranularScene, "run: {duration_s: 0.01,",
                             "run: {duration_s: 0.01, max_duration_s: 0.02,")),
            "run.max_duration_s");
  EXPECT_EQ(
      field_of(replace(kGranularScene, "linear_damping: 0}", "linear_damping: 0, every_steps: 2}")),
      "hydrodynamics.every_steps");
  EXPECT_EQ(field_of(kGranularScene), "");
  // dt above a tenth of the collision time (0.0172 s) is refused when the engine starts.
  Scene s = parse_scene(replace(kGranularScene, "dt_s: 5.0e-4", "dt_s: 0.005"), "g.scene.yaml");
  try {
    GranularSystem sys(s);
    ADD_FAILURE() << "dt 0.005 s accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "run.dt_s");
  }
}

TEST(Granular, StateCsvRunsThroughSimulate) {
  // Two spheres resting on the floor (static overlap m g / kn), overlapping each other by
  // 0.01, loaded from a state CSV next to the scene: after the run both floor contacts and the
  // pair are counted (coordination 2 x 1 / 2) and the pair's push shows as kinetic energy.
  const auto dir = std::filesystem::temp_directory_path() / "wavetank_test_granular_csv";
  std::filesystem::create_directories(dir);
  const double z = 0.5 - 1.0 / 2.0e4;
  {
    std::ofstream csv(dir / "state.csv");
    csv << "x_m,y_m,z_m,vx_m_per_s\n1.0,5.0," << z << ",0\n1.99,5.0," << z << ",0\n";
  }
  const std::string text =
      replace(replace(kGranularScene, "supply: {placed: [{position_m: [1, 1, 0.5]}]}",
                      "supply: {state_csv: state.csv}"),
              "density_kg_m3: 1.9", "density_kg_m3: 1.909859317102744");
  const Scene s = parse_scene(text, (dir / "g.scene.yaml").string());
  const nlohmann::json out = simulate(s, SimulationOptions{});
  EXPECT_EQ(out["floes"].get<int>(), 2);
  EXPECT_EQ(out["steps"].get<int>(), 20);
  EXPECT_EQ(out["contacts"]["floor"].get<int>(), 2);
  EXPECT_EQ(out["contacts"]["pairs"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(out["contacts"]["mean_coordination"].get<double>(), 1.0);
  EXPECT_NEAR(out["settings"]["restitution"].get<double>(), 0.25, 0.002);
  EXPECT_GT(out["energy"]["kinetic_j"].get<double>(), 0.0);

  {
    std::ofstream csv(dir / "state.csv");
    csv << "x_m,y_m\n1.0,5.0\n";
  }
  try {
    simulate(parse_scene(text, (dir / "g.scene.yaml").string()), SimulationOptions{});
    ADD_FAILURE() << "a state without z_m was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("z_m"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wavetank::twin
