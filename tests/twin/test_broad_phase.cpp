// Broad phase: the Verlet list against a brute-force search over all pairs (the independent
// truth), for periodic and walled strips of one, two and several cells across, and the
// tangential history carried over a rebuild.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <tuple>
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
  // CSR membership: each floe lists exactly the pairs it is in, in pair order.
  const auto& offsets = broad.offsets();
  const auto& members = broad.members();
  ASSERT_EQ(offsets.size(), x.size() + 1);
  for (std::uint32_t k = 0; k < x.size(); ++k) {
    std::vector<std::uint32_t> expected;
    for (std::uint32_t p = 0; p < pairs.size(); ++p) {
      if (pairs[p].i == k || pairs[p].j == k) expected.push_back(p);
    }
    const std::vector<std::uint32_t> listed(members.begin() + offsets[k],
                                            members.begin() + offsets[k + 1]);
    ASSERT_EQ(listed, expected) << "floe " << k;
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
// list (pairs, shifts, history, CSR) must be the brute-force list and the same bit for bit on
// one and two threads, also for a rebuild that carries history over.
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
  EXPECT_EQ(one.offsets(), two.offsets());
  EXPECT_EQ(one.members(), two.members());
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
  x[7].x() += 0.076;  // more than half the skin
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
