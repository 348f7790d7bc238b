#pragma once
// Independent hydrostatics of the swept solids: horizontal cross-section area at height zeta
// above the mid-plane of a level floe, integrated with GSL, and the Archimedes draft by a GSL
// root bracket. Nothing here uses the twin's column quadrature.

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include <cmath>

#include "twin/shapes.hpp"

namespace wavetank::twin::testing {

inline double section_area(const Shape& s, double zeta) {
  const double r = s.margin_m, a = s.core_half_m;
  if (std::fabs(zeta) >= r) return 0.0;
  const double rho = std::sqrt(r * r - zeta * zeta);
  constexpr double kPi = 3.14159265358979323846;
  switch (s.kind) {
    case ShapeKind::kSquare:
      return 4 * a * a + 8 * a * rho + kPi * rho * rho;
    default:
      return kPi * (a + rho) * (a + rho);
  }
}

/// Volume of a level floe below `draft` (measured up from its bottom).
inline double submerged_volume(const Shape& s, double draft) {
  struct Ctx {
    const Shape* s;
  } ctx{&s};
  gsl_function f;
  f.function = [](double z, void* p) { return section_area(*static_cast<Ctx*>(p)->s, z); };
  f.params = &ctx;
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(200);
  double result = 0, error = 0;
  gsl_integration_qag(&f, -s.margin_m, -s.margin_m + draft, 0.0, 1e-13, 200, GSL_INTEG_GAUSS61, w,
                      &result, &error);
  gsl_integration_workspace_free(w);
  return result;
}

/// Draft (bottom depth below the waterline) at which rho_w V_sub = `mass_kg`.
inline double archimedes_draft(const Shape& s, double mass_kg, double rho_w) {
  struct Ctx {
    const Shape* s;
    double target;
  } ctx{&s, mass_kg / rho_w};
  gsl_function f;
  f.function = [](double d, void* p) {
    auto* c = static_cast<Ctx*>(p);
    return submerged_volume(*c->s, d) - c->target;
  };
  f.params = &ctx;
  gsl_root_fsolver* solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(solver, &f, 0.0, 2 * s.margin_m);
  double root = 0;
  for (int i = 0; i < 200; ++i) {
    gsl_root_fsolver_iterate(solver);
    root = gsl_root_fsolver_root(solver);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(solver), gsl_root_fsolver_x_upper(solver),
                               1e-15, 0) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(solver);
  return root;
}

}  // namespace wavetank::twin::testing
