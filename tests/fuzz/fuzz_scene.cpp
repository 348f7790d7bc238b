// libFuzzer target: the twin's scene parser (twin/scene.hpp parse_scene, which validates).
// Expected outcomes: a Scene, or InputError naming the file. On success the scene's
// invariants are checked (the ones the simulation divides by or allocates from); a violation
// aborts.

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "fuzz_support.hpp"
#include "twin/scene.hpp"

namespace {

constexpr const char* kPath = "fuzz.scene.yaml";

void check(bool ok) {
  if (!ok) std::abort();
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

void check_scene(const wavetank::twin::Scene& s) {
  check(std::isfinite(s.domain.x_min_m) && std::isfinite(s.domain.barrier_x_m));
  check(s.domain.barrier_x_m > s.domain.x_min_m);
  check(finite_positive(s.domain.width_m));
  check(s.domain.water_depth_m > 0.0);  // may be infinite (deep water)
  check(std::isfinite(s.wave.amplitude_m) && s.wave.amplitude_m >= 0.0);
  check(finite_positive(s.wave.frequency_hz));
  check(finite_positive(s.floes.size_m));
  check(finite_positive(s.floes.density_kg_m3));
  check(s.floes.density_kg_m3 < s.hydro.water_density_kg_m3);
  check(std::isfinite(s.floes.friction) && s.floes.friction >= 0.0);
  check(s.floes.restitution >= 0.0 && s.floes.restitution <= 1.0);
  if (s.floes.stiffness_n_per_m) check(finite_positive(*s.floes.stiffness_n_per_m));
  if (s.floes.collision_time_s) check(finite_positive(*s.floes.collision_time_s));
  check(s.supply.initial_concentration >= 0.0 && s.supply.initial_concentration <= 1.0);
  check(s.supply.initial_layers >= 1);
  check(finite_positive(s.hydro.water_density_kg_m3));
  check(s.hydro.quadrature >= 1);
  check(s.probes.points >= 1);
  check(finite_positive(s.probes.interval_s));
  check(finite_positive(s.run.duration_s));
  if (s.run.dt_s) check(finite_positive(*s.run.dt_s));
  check(finite_positive(s.run.dt_safety));
  check(std::isfinite(s.run.gravity_m_per_s2));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    check_scene(
        wavetank::twin::parse_scene(std::string(wavetank::fuzz::as_text(data, size)), kPath));
  } catch (const wavetank::InputError& e) {
    check(e.file() == kPath);
  }
  return 0;
}
