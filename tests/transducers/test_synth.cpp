// The synthesizer's physics: flap transfer function limits.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "transducers/synth.hpp"

using namespace wavetank::transducers;

TEST(Synth, FlapTransferFunctionLimits) {
  // Deep water: H/S -> 2 (kh - 1)/kh -> 2 (Dean & Dalrymple fig. 6.3); shallow: H/S -> kh / 2.
  EXPECT_NEAR(flap_height_per_stroke(30.0), 2.0 * 29.0 / 30.0, 1e-9);
  EXPECT_NEAR(flap_height_per_stroke(1e3), 1.998, 1e-12);
  // The asymptotic branch joins the full expression without a step (relative 1e-8 at kh 20).
  EXPECT_NEAR(flap_height_per_stroke(20.0 + 1e-9), flap_height_per_stroke(20.0 - 1e-9), 1e-7);
  EXPECT_NEAR(flap_height_per_stroke(1e-3) / 1e-3, 0.5, 1e-3);
  // Independent evaluation at kh = 1.65 (run 5): 4 sinh/kh (kh sinh - cosh + 1)/(sinh 2kh + 2kh).
  const double kh = 1.65, s = std::sinh(kh), c = std::cosh(kh);
  EXPECT_NEAR(flap_height_per_stroke(kh),
              4 * s / kh * (kh * s - c + 1) / (std::sinh(2 * kh) + 2 * kh), 1e-14);
}

TEST(Synth, StrokeSettings) {
  EXPECT_GT(paddle_stroke_m("maximum"), paddle_stroke_m("middle"));
  EXPECT_GT(paddle_stroke_m("middle"), paddle_stroke_m("low"));
  EXPECT_THROW(paddle_stroke_m("huge"), wavetank::InputError);
  SynthOptions o;
  EXPECT_THROW(apply_table1_run(9, o), wavetank::InputError);
  apply_table1_run(8, o);
  EXPECT_DOUBLE_EQ(o.depth_m[0], 0.335);  // PHYSICS.md Table 1, run 8
  EXPECT_DOUBLE_EQ(o.frequency_hz, 0.90);
}
