// Broad phase: the Verlet list against a brute-force search over all pairs (the independent
// truth), for periodic and walled strips of one, two and several cells across, and the
// tangential history carried over a rebuild.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include "twin/broad_phase.hpp"

using namespace wavetank::twin;

namespace {

struct Brute {
  std::uint32_t i, j;
  double shift;
};

// Every pair i < j whose nearest image is closer than reach + skin, in (i, j) order, with the
// image shift of j in y (the same arithmetic as a direct minimum-image calculation).
std::vector<Brute> brute_pairs(const std::vector<Eigen::Vector3d>& x, double cutoff, double width,
                               bool periodic) {
  std::vector<Brute> out;
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      Eigen::Vector3d d = x[j] - x[i];
      const double shift = periodic ? -width * std::round(d.y() / width) : 0.0;
      d.y() += shift;
      if (d.squaredNorm() < cutoff * cutoff) out.push_back({i, j, shift});
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> random_strip(int n, double length, double width, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, length), uy(0.0, width), uz(-0.3, 0.3);
  std::vector<Eigen::Vector3d> x(static_cast<std::size_t>(n));
  for (auto& p : x) p = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
  return x;
}

void expect_matches_brute(const BroadPhase& broad, const std::vector<Eigen::Vector3d>& x,
                          double cutoff, double width, bool periodic) {
  const auto truth = brute_pairs(x, cutoff, width, periodic);
  const auto& pairs = broad.pairs();
  ASSERT_EQ(pairs.size(), truth.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    ASSERT_EQ(pairs[p].i, truth[p].i) << "pair " << p;
    ASSERT_EQ(pairs[p].j, truth[p].j) << "pair " << p;
    ASSERT_EQ(pairs[p].shift_y_m, truth[p].shift) << "pair " << p;
  }
  // The compact copy of the pairs' floes the pair loop reads.
  ASSERT_EQ(broad.pair_floes().size(), pairs.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    ASSERT_EQ(broad.pair_floes()[p].i, pairs[p].i) << "pair " << p;
    ASSERT_EQ(broad.pair_floes()[p].j, pairs[p].j) << "pair " << p;
  }
  // Each floe is in exactly the pairs of its brute-force neighbours, counted over the compact
  // copy the engine builds its per-floe lists from (contact_pass.cpp), and that copy is in strict
  // (i, j) order with i < j: every pair once, in the order a floe's pairs are gathered.
  std::vector<std::uint32_t> listed(x.size(), 0), expected(x.size(), 0);
  for (const PairFloes& f : broad.pair_floes()) {
    ++listed[f.i];
    ++listed[f.j];
  }
  for (const Brute& b : truth) {
    ++expected[b.i];
    ++expected[b.j];
  }
  for (std::uint32_t k = 0; k < x.size(); ++k) ASSERT_EQ(listed[k], expected[k]) << "floe " << k;
  for (std::size_t p = 0; p < broad.pair_floes().size(); ++p) {
    const PairFloes& f = broad.pair_floes()[p];
    ASSERT_LT(f.i, f.j) << "pair " << p;
    if (p > 0) {
      const PairFloes& e = broad.pair_floes()[p - 1];
      ASSERT_TRUE(e.i < f.i || (e.i == f.i && e.j < f.j)) << "pair " << p;
    }
  }
}

}  // namespace

// Widths of 1, 2 and 8 cells across (reach + skin = 1.15): with one or two cells the 3 x 3
// neighbourhood wraps onto the same cells, which must be visited once.
class BroadPhaseVsBrute : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(BroadPhaseVsBrute, ListsExactlyThePairsWithinReachPlusSkin) {
  const auto [width, periodic] = GetParam();
  const double reach = 1.0, skin = 0.15;
  // 2 floes per m^2: about 8 neighbours within the cutoff, so every cell holds several.
  const double length = 40.0;
  const int n = static_cast<int>(2.0 * length * width);
  auto x = random_strip(n, length, width, 7);
  BroadPhase broad(reach, skin, width, periodic);
  broad.rebuild(x);
  EXPECT_GT(broad.pairs().size(), static_cast<std::size_t>(n));  // not a vacuous comparison
  expect_matches_brute(broad, x, reach + skin, width, periodic);
  // A second rebuild on moved positions (reusing the work arrays) is again exact.
  std::mt19937 rng(11);
  std::normal_distribution<double> step(0.0, 0.3);
  for (auto& p : x) {
    p += Eigen::Vector3d(step(rng), step(rng), 0.0);
    if (periodic) p.y() -= width * std::floor(p.y() / width);
  }
  broad.rebuild(x);
  expect_matches_brute(broad, x, reach + skin, width, periodic);
}

INSTANTIATE_TEST_SUITE_P(Strips, BroadPhaseVsBrute,
                         ::testing::Values(std::make_tuple(1.2, true), std::make_tuple(2.4, true),
                                           std::make_tuple(9.3, true), std::make_tuple(1.2, false),
                                           std::make_tuple(9.3, false)));

// Above 1000 floes the rebuild bins and scans on all threads, each over a range of floes: the
// list (pairs, shifts, history, their compact copy) must be the brute-force list and the same bit
// for bit on one and two threads, also for a rebuild that carries history over.
TEST(BroadPhase, ParallelRebuildIsExactAndIndependentOfThreadCount) {
  const double width = 3.75, reach = 1.0, skin = 0.15;
  auto x = random_strip(2400, 300.0, width, 13);  // ~2 floes per m^2, as the strips above
  std::mt19937 rng(17);
  std::normal_distribution<double> step(0.0, 0.2);
  auto moved = x;
  for (auto& p : moved) {
    p += Eigen::Vector3d(step(rng), step(rng), 0.0);
    p.y() -= width * std::floor(p.y() / width);
  }
  auto build = [&](int threads) {
    const int previous = omp_get_max_threads();
    omp_set_num_threads(threads);
    BroadPhase broad(reach, skin, width, true);
    broad.rebuild(x);
    for (auto& e : broad.pairs()) e.spring = Eigen::Vector3d(e.i, e.j, 1.0);
    broad.rebuild(moved);
    omp_set_num_threads(previous);
    return broad;
  };
  const BroadPhase one = build(1), two = build(2);
  expect_matches_brute(one, moved, reach + skin, width, true);
  ASSERT_EQ(one.pairs().size(), two.pairs().size());
  std::size_t kept = 0;
  for (std::size_t p = 0; p < one.pairs().size(); ++p) {
    const PairEntry &a = one.pairs()[p], &b = two.pairs()[p];
    ASSERT_TRUE(a.i == b.i && a.j == b.j && a.shift_y_m == b.shift_y_m && a.spring == b.spring)
        << "pair " << p;
    // A pair of the first list keeps its history; a new pair starts from none.
    const bool was_listed = a.spring.z() == 1.0;
    if (was_listed) {
      ++kept;
      EXPECT_EQ(a.spring, Eigen::Vector3d(a.i, a.j, 1.0));
    } else {
      EXPECT_EQ(a.spring, Eigen::Vector3d::Zero());
    }
  }
  EXPECT_GT(kept, one.pairs().size() / 2);  // most pairs survive a 0.2 m shuffle
  EXPECT_LT(kept, one.pairs().size());      // and some are new
  // The compact copy the pair loop and the engine's per-floe lists read: the same too.
  ASSERT_EQ(one.pair_floes().size(), two.pair_floes().size());
  for (std::size_t p = 0; p < one.pair_floes().size(); ++p) {
    ASSERT_EQ(one.pair_floes()[p].i, two.pair_floes()[p].i) << "pair " << p;
    ASSERT_EQ(one.pair_floes()[p].j, two.pair_floes()[p].j) << "pair " << p;
  }
}

TEST(BroadPhase, KeepsTheTangentialHistoryOfPairsStillListed) {
  const double width = 3.75;
  auto x = random_strip(300, 40.0, width, 5);
  BroadPhase broad(1.0, 0.15, width, true);
  broad.rebuild(x);
  for (auto& e : broad.pairs()) e.spring = Eigen::Vector3d(e.i, e.j, 1.0);
  x[0].x() += 50.0;  // floe 0 leaves every neighbourhood: its pairs go, with their history
  broad.rebuild(x);
  ASSERT_FALSE(broad.pairs().empty());
  for (const auto& e : broad.pairs()) {
    ASSERT_NE(e.i, 0u);
    EXPECT_EQ(e.spring, Eigen::Vector3d(e.i, e.j, 1.0)) << e.i << "-" << e.j;
  }
  EXPECT_FALSE(broad.needs_rebuild(x));
  // One floe moving against the others of its column by more than the skin forces a rebuild
  // (by more than half the skin alone does not: needs_rebuild bounds relative displacements).
  x[7].x() += 0.076;
  EXPECT_FALSE(broad.needs_rebuild(x));
  x[7].x() += 0.076;
  EXPECT_TRUE(broad.needs_rebuild(x));
}

TEST(BroadPhase, PairFloesFollowTheListThroughARenumbering) {
  // After renumber() the list holds only the pairs with history (under their new numbers):
  // pair_floes() must mirror that list too, not the one before.
  const double width = 3.75;
  auto x = random_strip(200, 30.0, width, 21);
  BroadPhase broad(1.0, 0.15, width, true);
  broad.rebuild(x);
  for (std::size_t p = 0; p < broad.pairs().size(); p += 3) {
    broad.pairs()[p].spring = Eigen::Vector3d(1.0, 0.0, 0.0);
  }
  std::vector<std::uint32_t> order(x.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    order[k] = static_cast<std::uint32_t>(order.size() - 1 - k);
  }
  broad.renumber(order);
  ASSERT_FALSE(broad.pairs().empty());
  ASSERT_EQ(broad.pair_floes().size(), broad.pairs().size());
  for (std::size_t p = 0; p < broad.pairs().size(); ++p) {
    EXPECT_EQ(broad.pair_floes()[p].i, broad.pairs()[p].i);
    EXPECT_EQ(broad.pair_floes()[p].j, broad.pairs()[p].j);
  }
}

namespace {

// The pairs within `reach` (nearest image) of x that the list misses.
long missed_pairs(const BroadPhase& broad, const std::vector<Eigen::Vector3d>& x, double reach,
                  double width, bool periodic) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (const PairEntry& e : broad.pairs()) listed.emplace_back(e.i, e.j);
  long missed = 0;
  for (const Brute& b : brute_pairs(x, reach, width, periodic)) {
    missed += std::binary_search(listed.begin(), listed.end(), std::make_pair(b.i, b.j)) ? 0 : 1;
  }
  return missed;
}

}  // namespace

// needs_rebuild bounds the relative displacement of floes by column boxes: it must never keep a
// list that misses a pair within reach (checked against the brute-force search), must keep the
// list under motions that leave the neighbourhoods alone however large (a translation, a long
// wave's orbits) and must ask for a rebuild once floes really rearrange.
class BroadPhaseRebuildTest : public ::testing::TestWithParam<bool> {};

TEST_P(BroadPhaseRebuildTest, KeepsTheListOnlyWhileItHoldsEveryPairWithinReach) {
  const bool periodic = GetParam();
  const double width = 3.75, reach = 1.0, skin = 0.15, length = 60.0;
  const double k = 2.0 * 3.14159265358979323846 / 80.0;  // the pile probe's wave number
  std::mt19937 rng(29);
  std::normal_distribution<double> unit(0.0, 1.0);
  long kept = 0, rebuilt = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto x = random_strip(500, length, width, 100 + trial);
    BroadPhase broad(reach, skin, width, periodic);
    broad.rebuild(x);
    // An orbital displacement of amplitude a (the same at every floe but for the phase k x and
    // the depth decay), plus a translation and a jitter of each floe of size `noise`: first
    // orbits growing to 0.76 m without jitter, then 0.3 m orbits with a jitter growing to 9.5 cm
    // (0.76 m orbits move floes 2.3 m apart by 0.2 m relative to each other: beyond the skin).
    const double a = trial < 20 ? 0.04 * trial : 0.3;
    const double noise = trial < 20 ? 0.0 : 0.005 * (trial - 20);
    const Eigen::Vector3d shift(0.3 * unit(rng), 0.2 * unit(rng), 0.1 * unit(rng));
    auto moved = x;
    for (auto& p : moved) {
      const double decay = std::exp(k * p.z());
      p += shift +
           Eigen::Vector3d(a * decay * std::sin(k * p.x()), 0.0, a * decay * std::cos(k * p.x())) +
           noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      if (periodic) p.y() -= width * std::floor(p.y() / width);
    }
    const bool rebuild = broad.needs_rebuild(moved);
    if (!rebuild) {
      ++kept;
      EXPECT_EQ(missed_pairs(broad, moved, reach, width, periodic), 0) << "trial " << trial;
    } else {
      ++rebuilt;
    }
    if (a == 0.0 && noise == 0.0) {
      EXPECT_FALSE(rebuild) << "a translation keeps the list";
    }
  }
  // Kept under moves far beyond half the skin (the plain criterion's limit) and given up when
  // the floes rearrange (measured: 17 kept, 23 rebuilt, on both sides). With needs_rebuild
  // always false the jitter trials miss pairs within reach (1 to 4 each from 8 cm of jitter).
  EXPECT_GT(kept, 10);
  EXPECT_GT(rebuilt, 10);
}

TEST_P(BroadPhaseRebuildTest, AFloeDrivenIntoANeighbourForcesARebuild) {
  // Two floes 1.2 apart (beyond reach + skin: not listed) in a sparse strip: moving one of them
  // to 0.9 from the other (within reach) must ask for a rebuild.
  const bool periodic = GetParam();
  const double width = 3.75;
  std::vector<Eigen::Vector3d> x;
  for (int c = 0; c < 30; ++c) x.emplace_back(4.0 * c, 1.0, 0.0);
  x.emplace_back(41.2, 1.0, 0.0);  // 1.2 downwave of floe 10
  BroadPhase broad(1.0, 0.15, width, periodic);
  broad.rebuild(x);
  EXPECT_TRUE(broad.pairs().empty());
  EXPECT_FALSE(broad.needs_rebuild(x));
  x.back().x() -= 0.3;
  EXPECT_TRUE(broad.needs_rebuild(x));
}

INSTANTIATE_TEST_SUITE_P(Sides, BroadPhaseRebuildTest, ::testing::Values(true, false));
