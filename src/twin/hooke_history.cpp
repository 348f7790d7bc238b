#include "twin/hooke_history.hpp"
#include "waves/dispersion.hpp"

#include <algorithm>

namespace wavetank::twin {
namespace {
using waves::kPi;
}

double HookeHistoryLaw::collision_time_s(double meff) const {
  // m x'' + m gamma_n x' + kn x = 0: omega_d^2 = kn / m - gamma_n^2 / 4.
  const double w2 = kn_n_per_m / meff - 0.25 * gamma_n_per_s * gamma_n_per_s;
  return w2 > 0.0 ? kPi / std::sqrt(w2) : 0.0;  // 0: overdamped, no rebound
}

double HookeHistoryLaw::restitution(double meff) const {
  const double tc = collision_time_s(meff);
  return tc > 0.0 ? std::exp(-0.5 * gamma_n_per_s * tc) : 0.0;
}

}  // namespace wavetank::twin
