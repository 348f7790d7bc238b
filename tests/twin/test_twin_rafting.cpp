// End to end: a short, steep tank run rafts against the barrier, a sample tank run and a short
// field case pile up to a plateau. Its own executable with the label `slow`: about a minute in
// Release but many minutes under ASan, whose preset skips it.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

TEST(TwinRafting, SteepTankRunRaftsAgainstTheBarrier) {
  // Run 5's geometry with a steep wave (A = 5 cm, ak = 0.16) at low fidelity for 30 s: the
  // cover (C0 d = 4.8 mm) must pile up at the barrier to more than two block thicknesses,
  // thicker there than upwave. (At A = 2.5 cm the strip does not raft within a default run:
  // docs/twin.md.)
  ScratchDir dir;
  write_text(dir.file("run.yaml"),
             "id: steep\nwater_depth_m: 0.515\nwave: {frequency_hz: 0.86}\n"
             "barrier_x_m: 15.0\n");
  auto r = run_cli("twin " + dir.path().string() +
                   " --amplitude-m 0.05 --fidelity low --duration-s 30 --threads 1 -q --json " +
                   dir.file("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("out.json")));
  const auto& x = j["profile"]["x_m"];
  const auto& h = j["profile"]["thickness_m"];
  double near = 0, far = 0;
  int n_near = 0, n_far = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i].get<double>();
    if (xi > 15.0 - 0.15) {
      near += h[i].get<double>();
      ++n_near;
    } else if (xi < 15.0 - 0.4) {
      far += h[i].get<double>();
      ++n_far;
    }
  }
  near /= n_near;
  far /= n_far;
  EXPECT_GT(near, 2 * 0.006) << "no rafting at the barrier";
  EXPECT_GT(near, 1.5 * far);
  EXPECT_GT(j["equilibrium_thickness_m"].get<double>(), 0.006);
}

TEST(TwinRafting, DefaultFidelitySampleRunPilesUpToAPlateau) {
  // Sample run 5 (A from truth.json, 0.86 Hz) at the default fidelity: closed cover against
  // the barrier (docs/twin.md). The pile near the barrier must be 30 % thicker than the single
  // closed layer upwave as the same probe reads it (~5 mm: rims and gaps; the twin's piles at
  // these amplitudes are 1.1-1.4 block thicknesses, docs/twin.md lists them against the
  // theory's 2-6) and the zone
  // thickness must reach its plateau: the equilibrium the twin predicts, not a transient.
  ScratchDir dir;
  auto r = run_cli("twin " + wavetank::testing::source_path("sample_data/runs/run5") +
                   " --threads 1 -q --json " + dir.file("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("out.json")));
  EXPECT_EQ(j["settings"]["fidelity"], "default");
  EXPECT_EQ(j["settings"]["initial_concentration"].get<double>(), 1.0);
  EXPECT_TRUE(j["equilibrium_reached"].get<bool>()) << j["plateau"].dump();
  const double d = 0.006;
  const double gap = j["settings"]["barrier_gap_m"].get<double>();
  const auto& x = j["profile"]["x_m"];
  const auto& h = j["profile"]["thickness_m"];
  // Pile: the 3 floe sizes upwave of the orbital gap; single layer: 0.3-0.6 m further upwave.
  double near = 0, far = 0;
  int n_near = 0, n_far = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double from_barrier = 15.0 - x[i].get<double>();
    if (from_barrier > gap && from_barrier < gap + 0.15) {
      near += h[i].get<double>();
      ++n_near;
    } else if (from_barrier > gap + 0.6 && from_barrier < gap + 0.9) {
      far += h[i].get<double>();
      ++n_far;
    }
  }
  ASSERT_GT(n_near, 0);
  ASSERT_GT(n_far, 0);
  near /= n_near;
  far /= n_far;
  EXPECT_GT(near, 1.3 * far) << "no pile at the barrier";
  EXPECT_GT(j["equilibrium_thickness_m"].get<double>(), 1.2 * d);
}

TEST(TwinRafting, ShortFieldCaseRaftsToAPlateauAgainstTheBarrier) {
  // The shipped reduced field case with friction 0.35, H 3.5 m, 120 m waves (Table 4's physics
  // on a 20 m closed-cover strip, 351 s: docs/twin.md "Field cases, reduced preset"): the
  // field-scale floes (d = 0.167 m) must raft against the barrier to several thicknesses and
  // the zone thickness must reach the twin's plateau (trend within 5 % over the window).
  ScratchDir dir;
  auto r = run_cli("twin " +
                   wavetank::testing::source_path(
                       "sample_data/scenes/field_reduced/field_mu035_H3.5_L120.scene.yaml") +
                   " --threads 1 -q --json " + dir.file("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("out.json")));
  EXPECT_TRUE(j["equilibrium_reached"].get<bool>()) << j["plateau"].dump();
  const double d = 0.167;
  // Rafted: more than two floe thicknesses (a single closed layer reads about d).
  EXPECT_GT(j["equilibrium_thickness_m"].get<double>(), 2.0 * d);
  // The pile stands at the barrier: the profile is thicker there than at the strip's upwave end.
  const auto& x = j["profile"]["x_m"];
  const auto& h = j["profile"]["thickness_m"];
  const double x_end = x.back().get<double>(), x_start = x.front().get<double>();
  double near = 0, far = 0;
  int n_near = 0, n_far = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i].get<double>();
    if (xi > x_end - 0.25 * (x_end - x_start)) {
      near += h[i].get<double>();
      ++n_near;
    } else if (xi < x_start + 0.25 * (x_end - x_start)) {
      far += h[i].get<double>();
      ++n_far;
    }
  }
  ASSERT_GT(n_near, 0);
  ASSERT_GT(n_far, 0);
  EXPECT_GT(near / n_near, 1.5 * far / n_far);
}
