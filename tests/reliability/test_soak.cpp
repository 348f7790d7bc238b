// Soak (issue 8): the twin for 1e6 steps on a dense pile (two stacked layers of ~30 floes
// against the barrier, in waves). Checks, besides "no NumericalError" (step() throws on NaN
// or a runaway):
//  * every floe state finite and inside the domain, sampled every 10^4 steps;
//  * no energy growth beyond what the forcing can supply: the floes take their energy only
//    from the water's orbital motion (buoyancy, Froude-Krylov, drag relative to the water;
//    contacts and damping only remove energy), so the kinetic energy is bounded by N floes
//    moving at twice the surface orbital speed A omega: KE <= N (1/2) m (2 A omega)^2. A
//    numerical instability (energy gained per step) grows past any such bound; the late
//    mean is also compared with the early mean;
//  * flat memory: VmRSS from /proc/self/status after the first 10^4 steps and at the end.
// WAVETANK_SOAK_STEPS overrides the step count (e.g. 20000 for a quick look). Label slow.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "twin/scene.hpp"
#include "twin/simulation.hpp"

namespace {

long rss_kib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return -1;
}

constexpr double kAmplitudeM = 0.01;
constexpr double kFrequencyHz = 1.0;

const char* const kPile =
    "name: soak\n"
    "wave: {amplitude_m: 0.01, frequency_hz: 1.0}\n"
    "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.16, sides: periodic, water_depth_m: "
    "0.5}\n"
    "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900, friction: "
    "0.3}\n"
    "supply: {initial: {concentration: 0.9, x_from_m: 0.7, x_to_m: 1.0, layers: 2}}\n"
    "run: {duration_s: 1000.0}\n";

}  // namespace

TEST(Soak, MillionStepsOnADensePileStayFiniteBoundedAndFlat) {
  const char* env = std::getenv("WAVETANK_SOAK_STEPS");
  const long steps = env ? std::atol(env) : 1000000;
  ASSERT_GE(steps, 20000);
  const wavetank::twin::Scene scene = wavetank::twin::parse_scene(kPile, "soak.scene.yaml");
  wavetank::twin::Simulation sim(scene);
  sim.place_initial_cover();
  sim.compute_forces();
  const std::size_t n = sim.floes().size();
  ASSERT_GE(n, 20u);
  ASSERT_LE(n, 40u);
  const double omega = 2.0 * M_PI * kFrequencyHz;
  const double bound_j =
      n * 0.5 * sim.derived().mass.mass_kg * std::pow(2.0 * kAmplitudeM * omega, 2);
  constexpr long kSample = 10000;
  std::vector<double> ke;
  long rss_start = -1;
  double ke_max = 0.0;
  while (sim.steps() < steps) {
    sim.step();
    if (sim.steps() % kSample != 0) continue;
    const auto& f = sim.floes();
    ASSERT_EQ(f.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(f.x[i].allFinite() && f.v[i].allFinite() && f.l[i].allFinite()) << i;
      ASSERT_GE(f.x[i].x(), scene.domain.x_min_m - 0.1) << i;
      ASSERT_LE(f.x[i].x(), scene.domain.barrier_x_m + 0.05) << i;
      ASSERT_LT(std::abs(f.x[i].z()), 0.2) << i << ": left the surface";
    }
    const double e = sim.kinetic_energy_j();
    ASSERT_TRUE(std::isfinite(e));
    ke.push_back(e);
    ke_max = std::max(ke_max, e);
    if (rss_start < 0) rss_start = rss_kib();
  }
  const long rss_end = rss_kib();
  const std::size_t q = ke.size() / 4;
  double early = 0.0, late = 0.0;
  for (std::size_t i = 0; i < q; ++i) {
    early += ke[q + i] / q;  // second quarter (after the pile settled)
    late += ke[ke.size() - q + i] / q;
  }
  std::cout << "[ soak    ] " << sim.steps() << " steps (" << sim.time_s() << " s simulated), " << n
            << " floes; KE max " << ke_max << " J, bound " << bound_j << " J; mean KE 2nd quarter "
            << early << " J, last quarter " << late << " J; VmRSS " << rss_start << " -> "
            << rss_end << " KiB\n";
  EXPECT_LE(ke_max, bound_j);
  EXPECT_LE(late, 2.0 * early + 1e-12);
  // Flat memory: nothing grows with the step count (Verlet lists and pair tables are sized
  // by the floe count). 2 MiB absorbs allocator noise.
  EXPECT_LE(rss_end - rss_start, 2048);
}
