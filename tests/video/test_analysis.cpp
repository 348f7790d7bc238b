// Period averaging, plateau, boundary and speed on column data with analytic truth.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "video/analysis.hpp"

using namespace wavetank::video;

namespace {

constexpr double kD = 0.006, kC0 = 0.8, kHeq = 0.03, kL = 0.2;

double truth_h(double x, double x0) {
  const double lo = x0 - 0.5 * kL;
  const double lin = kC0 * kD + (kHeq - kC0 * kD) * (x - lo) / kL;
  return std::clamp(lin, kD, kHeq);
}

std::vector<double> grid() {
  std::vector<double> x;
  for (double v = 14.0; v <= 14.99; v += 0.002) x.push_back(v);
  return x;
}

}  // namespace

TEST(Analysis, ProfileFeaturesOfALinearTransitionAreExact) {
  const auto x = grid();
  std::vector<double> h;
  for (double v : x) h.push_back(truth_h(v, 14.5));
  const auto f = profile_features(x, h, kD, kC0);
  EXPECT_NEAR(f.plateau_thickness_m, kHeq, 1e-12);
  ASSERT_TRUE(f.x0_m.has_value());
  // The running mean of a straight line is the line itself: the crossing is exact.
  EXPECT_NEAR(*f.x0_m, 14.5, 1e-9);
  // The 2 cm trim leaves a few shoulder columns within 1 % of h_eq in the plateau: sd < 0.1 mm.
  EXPECT_LT(f.plateau_sd_m, 1e-4);
}

// The twin's piles (synth run) are pulled off the barrier and pushed back every period: the
// last few cm (the orbital gap, 2 A coth kh) are a thinner, intermittent wedge. That dip is not
// the plateau's edge: the plateau and x0 are those of the same profile without the dip.
TEST(Analysis, ProfileFeaturesSkipADipAtTheBarrier) {
  const auto x = grid();
  std::vector<double> h;
  constexpr double kGapM = 0.05;  // tank run 5's orbital gap is 5.7 cm
  const double x_end = x.back();
  for (double v : x) {
    double hv = truth_h(v, 14.5);
    // Linear wedge from h_eq down to one floe at the barrier.
    if (v > x_end - kGapM) hv = kHeq + (kD - kHeq) * (v - (x_end - kGapM)) / kGapM;
    h.push_back(hv);
  }
  const auto f = profile_features(x, h, kD, kC0);
  ASSERT_GE(f.plateau_last, f.plateau_first);
  EXPECT_NEAR(f.plateau_thickness_m, kHeq, 1e-12);
  // The plateau stops a shoulder (2 cm) before the wedge: it holds no wedge column.
  EXPECT_LT(x[f.plateau_last], x_end - kGapM);
  ASSERT_TRUE(f.x0_m.has_value());
  EXPECT_NEAR(*f.x0_m, 14.5, 1e-9);
  // Without the wedge the plateau runs to the barrier, as before.
  std::vector<double> flat;
  for (double v : x) flat.push_back(truth_h(v, 14.5));
  EXPECT_EQ(profile_features(x, flat, kD, kC0).plateau_last, static_cast<int>(x.size()) - 1);
}

TEST(Analysis, CrossingFrequencyOfANoisySine) {
  std::vector<double> t, v;
  for (int i = 0; i < 360; ++i) {
    t.push_back(i / 12.0);
    v.push_back(0.01 * std::sin(2 * M_PI * 0.86 * t.back()) + 0.0002 * t.back() +
                0.0005 * std::sin(12.3 * i));
  }
  const auto f = crossing_frequency_hz(t, v);
  ASSERT_TRUE(f.has_value());
  // 25 periods: the first-to-last crossing span is known to a fraction of a sample interval.
  EXPECT_NEAR(*f, 0.86, 0.86 * 0.005);
}

TEST(Analysis, BoundarySpeedAndPlateauFromHeavingFrames) {
  const auto x = grid();
  const double v = -0.002, x0s = 14.55, fps = 12.0, freq = 0.86, k = 3.0, a = 0.01;
  std::vector<FrameColumns> frames;
  for (int n = 0; n < 360; ++n) {
    FrameColumns f;
    f.t_s = n / fps;
    const double x0 = x0s + v * f.t_s;
    for (double xv : x) {
      const double h = truth_h(xv, x0);
      const double eta = a * std::cos(k * xv - 2 * M_PI * freq * f.t_s);
      f.top_z_m.push_back(static_cast<float>(eta + 0.1 * h));
      f.bottom_z_m.push_back(static_cast<float>(eta - 0.9 * h));
    }
    frames.push_back(std::move(f));
  }
  AnalysisInputs in;
  in.x_m = x;
  in.floe_thickness_m = kD;
  in.concentration = kC0;
  in.frequency_hz = freq;
  const auto r = analyse(frames, in);
  // Float storage of z (1e-9 m at these magnitudes) is the only error on the plateau.
  EXPECT_NEAR(r.equilibrium_thickness_m, kHeq, 1e-6);
  ASSERT_TRUE(r.boundary_speed_m_per_s.has_value());
  // A period mean of a profile moving linearly in time is the profile at the period centre;
  // what remains is float rounding of z: 0.1 % of the speed.
  EXPECT_NEAR(*r.boundary_speed_m_per_s, v, 2e-6);
  EXPECT_LE((*r.boundary_speed_ci95_m_per_s)[0], v);
  EXPECT_GE((*r.boundary_speed_ci95_m_per_s)[1], v);
  EXPECT_EQ(r.frequency_source, "given");
  EXPECT_EQ(r.periods.size(), 25u);  // 30 s at 0.86 Hz: 25.8 periods, 25 whole ones
}

TEST(Analysis, NoIceIsANumericalError) {
  const auto x = grid();
  std::vector<FrameColumns> frames(10);
  for (std::size_t n = 0; n < frames.size(); ++n) {
    frames[n].t_s = n * 0.1;
    frames[n].top_z_m.assign(x.size(), NAN);
    frames[n].bottom_z_m.assign(x.size(), NAN);
  }
  AnalysisInputs in;
  in.x_m = x;
  EXPECT_THROW(analyse(frames, in), wavetank::NumericalError);
}
