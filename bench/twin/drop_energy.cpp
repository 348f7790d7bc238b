// The contact's energy balance, measured (docs/twin.md "Crossed cores, fixed in session 13"): a
// field plate (1 m x 0.167 m, Table 4's stiffness, restitution 1: no dashpot) in air driven
// onto a fixed flat one, tilted about x and 0.1 m off centre; prints the kinetic energy after
// every contact over before (1 for a contact whose force derives from one potential, up to the
// integrator's error) for each tilt and speed.
//
//   drop_energy [disc|square] [dt_s] [centroid|join]   (dt_s 0: the scene's auto step;
//                                                       contact.face, default centroid)
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "floe_experiments.hpp"  // tests/twin: the drop itself, shared with test_crossing.cpp

using namespace wavetank::twin;

int main(int argc, char** argv) {
  const ShapeKind kind =
      argc > 1 && std::strcmp(argv[1], "square") == 0 ? ShapeKind::kSquare : ShapeKind::kDisc;
  const double dt_s = argc > 2 ? std::atof(argv[2]) : 3e-4;
  const FaceLaw face =
      argc > 3 && std::strcmp(argv[3], "join") == 0 ? FaceLaw::kJoin : FaceLaw::kCentroid;
  const double tilts[] = {5, 10, 20, 30, 45, 60, 75, 90};
  const double speeds[] = {1, 3, 7, 11};
  std::printf("%s, dt %s, contact.face %s: energy after / before (steps with crossed cores)\n",
              kind == ShapeKind::kDisc ? "disc" : "square", dt_s > 0.0 ? argv[2] : "auto",
              face == FaceLaw::kJoin ? "join" : "centroid");
  std::printf("| tilt | 1 m/s | 3 m/s | 7 m/s | 11 m/s |\n|---|---|---|---|---|\n");
  for (const double tilt : tilts) {
    std::printf("| %.0f deg |", tilt);
    for (const double v : speeds) {
      const testing::DropEnergy e = testing::drop_energy(kind, tilt, v, dt_s, face);
      std::printf(" %.4f (%d) |", e.ratio, e.crossed_steps);
    }
    std::printf("\n");
  }
  return 0;
}
