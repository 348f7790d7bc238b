// Runs to the plateau (run.max_duration_s, docs/twin.md "Runs to the plateau"): a run whose
// thickness is still moving at run.duration_s goes on a plateau window at a time, to at most
// max_duration_s, and stops at the first end whose last window is a plateau.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>

#include "resume_helpers.hpp"
#include "scene_helpers.hpp"
#include "twin/probes.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

using testing::small_tank;

TEST(RunToPlateau, ThePlanCountsTheWholeWindowsThatFit) {
  EXPECT_EQ((ExtensionPlan{10.0, 2.5, 10.0}.extensions()), 0);  // max = duration: no extension
  EXPECT_EQ((ExtensionPlan{10.0, 2.5, 20.0}.extensions()), 4);
  EXPECT_EQ((ExtensionPlan{10.0, 2.5, 19.9}.extensions()), 3);  // no part window at the end
  EXPECT_EQ((ExtensionPlan{10.0, 2.5, 12.4}.extensions()), 0);
  // A max written as duration + n window in decimal still admits the n-th window.
  EXPECT_EQ((ExtensionPlan{0.3, 0.1, 0.3 + 0.1 + 0.1}.extensions()), 2);
  EXPECT_EQ((ExtensionPlan{10.0, 0.0, 20.0}.extensions()), 0);
  EXPECT_EQ((ExtensionPlan{1.0, 1e-12, 1e6}.extensions()), ExtensionPlan::kMaxExtensions);
  EXPECT_DOUBLE_EQ((ExtensionPlan{10.0, 2.5, 20.0}.end_s(3)), 17.5);
}

// small_tank's rafted-zone thickness moves from sample to sample; a tolerance no trend passes keeps
// it going to its maximum, and the result is then the run of that length with the same window: the
// extension adds steps, not another computation.
TEST(RunToPlateau, AStillMovingRunGoesOnToItsMaximumAndIsTheRunOfThatLength) {
  Scene s = small_tank();
  s.run.duration_s = 1.0;
  s.probes.plateau_window_s = 0.6;  // 3 samples of 0.25 s
  s.probes.plateau_tolerance = 1e-9;
  s.run.max_duration_s = 2.5;  // two whole windows fit, not a third
  const nlohmann::json extended = simulate(s, {});
  EXPECT_EQ(extended["plateau"]["extensions"], 2) << extended["plateau"].dump();
  EXPECT_FALSE(extended["equilibrium_reached"].get<bool>());
  EXPECT_NEAR(extended["simulated_s"].get<double>(), 2.2, extended["dt_s"].get<double>());
  EXPECT_NE(extended["warnings"].dump().find("after 2 extension(s)"), std::string::npos)
      << extended["warnings"].dump();

  Scene whole = s;
  whole.run.duration_s = 2.2;
  whole.run.max_duration_s.reset();
  const nlohmann::json plain = simulate(whole, {});
  EXPECT_EQ(plain["plateau"]["extensions"], 0);
  for (const char* field : {"/thickness_history", "/profile", "/steps", "/equilibrium_thickness_m",
                            "/force_balance", "/boundary", "/energy/kinetic_final_j"}) {
    const nlohmann::json::json_pointer p(field);
    EXPECT_EQ(extended.at(p), plain.at(p)) << field;
  }
}

// A run at its plateau when duration_s is reached stops there, max_duration_s or not: the
// extension costs nothing where the scene does not need it.
TEST(RunToPlateau, ARunAtItsPlateauStopsAtItsDuration) {
  Scene s = small_tank();
  s.run.duration_s = 1.0;
  s.probes.plateau_window_s = 0.6;   // 3 samples of 0.25 s
  s.probes.plateau_tolerance = 1e3;  // every trend passes
  const nlohmann::json fixed = simulate(s, {});
  s.run.max_duration_s = 3.0;
  const nlohmann::json open = simulate(s, {});
  EXPECT_TRUE(open["equilibrium_reached"].get<bool>());
  EXPECT_EQ(open["plateau"]["extensions"], 0);
  EXPECT_EQ(open["steps"], fixed["steps"]);
  EXPECT_EQ(open["thickness_history"], fixed["thickness_history"]);
  EXPECT_EQ(open["settings"]["max_duration_s"].get<double>(), 3.0);
  EXPECT_EQ(fixed["settings"]["max_duration_s"].get<double>(), 1.0);
}

// Stopped inside an extension and resumed, the run takes up the end it was running to and its
// last window's compression profile: bit for bit the uninterrupted run.
TEST(RunToPlateau, AResumeInsideAnExtensionIsBitwise) {
  Scene s = small_tank();
  s.run.duration_s = 1.0;
  s.probes.plateau_window_s = 0.6;  // 3 samples of 0.25 s
  s.probes.plateau_tolerance = 1e-9;
  s.run.max_duration_s = 1.0 + 2 * 0.6;
  const testing::ResumedRun r =
      testing::stop_and_resume(s, {.checkpoint_every_s = 0.25, .stop_after_s = 1.9});
  EXPECT_EQ(r.stopped["plateau"]["extensions"], 2);  // stopped in the second extension
  EXPECT_EQ(r.whole["plateau"]["extensions"], 2);
  testing::expect_resumed_equal(r, {"/thickness_history", "/profile", "/steps", "/plateau",
                                    "/force_balance", "/equilibrium_thickness_m"});
}

TEST(RunToPlateau, AMaximumShorterThanTheDurationIsRefused) {
  const std::string base =
      "domain: {x_min_m: 14.2, barrier_x_m: 15.0, width_m: 0.2, water_depth_m: 0.515}\n"
      "wave: {amplitude_m: 0.02, frequency_hz: 0.86}\n"
      "floes: {size_m: 0.05, thickness_m: 0.006}\n";
  auto field = [&](const std::string& run) {
    return testing::refused_field(base + "run: {duration_s: 2.0, " + run + "}\n", "m.scene.yaml");
  };
  EXPECT_EQ(field("max_duration_s: 1.0").rfind("run.max_duration_s", 0), 0u)
      << field("max_duration_s: 1.0");
  EXPECT_EQ(field("max_duration_s: -3").rfind("run.max_duration_s", 0), 0u)
      << field("max_duration_s: -3");
  EXPECT_EQ(field("max_duration_s: 4.0"), "");
  EXPECT_EQ(parse_scene(base + "run: {duration_s: 2.0, max_duration_s: 4.0}\n", "m.scene.yaml")
                .run.max_duration_s.value_or(0.0),
            4.0);
}

}  // namespace
}  // namespace wavetank::twin
