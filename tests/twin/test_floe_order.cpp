// The spatial sort of the floes (floe_order.hpp, Simulation::sort_floes): a stable permutation
// by cell that carries every floe's state, its id and its tangential history; a run with the
// sort agrees with one whose sort is the identity to rounding; a checkpoint taken after a sort
// continues bitwise; the ownership ranges cover the floes and pairs and balance the work.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <random>
#include <utility>

#include "order_helpers.hpp"
#include "scene_helpers.hpp"
#include "twin/floe_order.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {

// scene_helpers' layered disc strip (Stability.StepsAboveTheParallelThreshold...'s scene) with
// friction, so pairs carry a tangential history.
Scene layered_strip() {
  Scene s = layered_disc_strip();
  s.floes.friction = 0.3;
  return s;
}

// Tangential springs by floe ids (id of the pair's i, id of its j): j's displacement against i.
std::map<std::pair<std::uint32_t, std::uint32_t>, Eigen::Vector3d> springs_by_id(
    const Simulation& sim) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, Eigen::Vector3d> out;
  for (const PairEntry& e : sim.pairs()) {
    if (e.spring.squaredNorm() == 0.0) continue;
    const std::uint32_t a = sim.floes().id[e.i], b = sim.floes().id[e.j];
    if (a < b) {
      out[{a, b}] = e.spring;
    } else {
      out[{b, a}] = -e.spring;
    }
  }
  return out;
}

}  // namespace

TEST(FloeOrder, SpatialOrderIsAStablePermutationByCell) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-3.0, 40.0), uy(-1.0, 5.0);  // y wraps (periodic)
  std::vector<Eigen::Vector3d> x(3000);
  for (auto& p : x) p = {ux(rng), uy(rng), 0.0};
  x[5] = x[6] = x[7] = {10.0, 1.0, 0.0};  // coincident floes keep their order
  const double cell = 1.15, width = 4.0;
  std::vector<std::uint32_t> order;
  spatial_order(x, cell, width, true, order);
  ASSERT_EQ(order.size(), x.size());
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);  // a permutation
  EXPECT_FALSE(is_identity(order));
  // The key by hand: x cell from the lowest x, then the wrapped y cell (3 across 4 m).
  double x_lo = x[0].x();
  for (const auto& p : x) x_lo = std::min(x_lo, p.x());
  auto key = [&](const Eigen::Vector3d& p) {
    const double y = p.y() - width * std::floor(p.y() / width);
    return static_cast<long>((p.x() - x_lo) / cell) * 3 +
           std::min(2L, static_cast<long>(y / (width / 3)));
  };
  for (std::size_t k = 1; k < order.size(); ++k) {
    const long a = key(x[order[k - 1]]), b = key(x[order[k]]);
    ASSERT_LE(a, b) << k;
    if (a == b) {
      ASSERT_LT(order[k - 1], order[k]) << "stable within a cell";
    }
  }
  // Sorting the sorted set is the identity.
  std::vector<Eigen::Vector3d> y = x;
  apply_order(y, order);
  for (std::size_t k = 0; k < y.size(); ++k) ASSERT_EQ(y[k], x[order[k]]);
  std::vector<std::uint32_t> again;
  spatial_order(y, cell, width, true, again);
  EXPECT_TRUE(is_identity(again));
}

TEST(FloeOrder, OwnershipRangesCoverTheFloesAndPairsAndBalanceTheWork) {
  // 1000 floes, floe k first in k % 7 pairs (sorted by i as the list is).
  const long n = 1000;
  std::vector<PairEntry> pairs;
  for (long k = 0; k < n; ++k) {
    for (long m = 0; m < k % 7; ++m) {
      PairEntry e;
      e.i = static_cast<std::uint32_t>(k);
      e.j = static_cast<std::uint32_t>(k + 1 + m);
      pairs.push_back(e);
    }
  }
  const double floe_weight = 4.0;
  for (int parts : {1, 2, 3, 8}) {
    std::vector<long> fb, pb;
    ownership_ranges(n, parts, floe_weight, pairs, {}, fb, pb);
    ASSERT_EQ(fb.size(), static_cast<std::size_t>(parts) + 1);
    EXPECT_EQ(fb.front(), 0);
    EXPECT_EQ(fb.back(), n);
    EXPECT_EQ(pb.front(), 0);
    EXPECT_EQ(pb.back(), static_cast<long>(pairs.size()));
    const double total = n * floe_weight + static_cast<double>(pairs.size());
    for (int c = 0; c < parts; ++c) {
      ASSERT_LE(fb[c], fb[c + 1]);
      // Owner c's pairs are exactly those whose first floe it owns.
      for (long p = pb[c]; p < pb[c + 1]; ++p) {
        ASSERT_GE(pairs[p].i, fb[c]);
        ASSERT_LT(pairs[p].i, fb[c + 1]);
      }
      // Balanced to within one floe's work (at most floe_weight + 6 pairs).
      const double work =
          (fb[c + 1] - fb[c]) * floe_weight + static_cast<double>(pb[c + 1] - pb[c]);
      EXPECT_NEAR(work, total / parts, floe_weight + 6.0) << parts << " parts, owner " << c;
    }
  }
}

TEST(FloeOrder, OwnershipSharesFollowTheMeasuredSpeeds) {
  // Equal work, owner 1 took twice as long: speeds 2 : 1, shares (2/3, 1/3) averaged half and
  // half with the equal ones: 7/12 and 5/12.
  std::vector<double> shares;
  rebalance_shares({100.0, 100.0}, {1.0, 2.0}, shares);
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_NEAR(shares[0], 7.0 / 12.0, 1e-15);
  EXPECT_NEAR(shares[1], 5.0 / 12.0, 1e-15);
  // A lopsided window is capped at 1.5 x / 0.5 x an equal share.
  std::vector<double> capped = {0.7, 0.3};
  rebalance_shares({100.0, 100.0}, {1.0, 100.0}, capped);  // 0.845 and 0.155 before the cap
  EXPECT_NEAR(capped[0], 0.75, 1e-12);
  EXPECT_NEAR(capped[1], 0.25, 1e-12);
  // No time measured: unchanged.
  std::vector<double> kept = {0.6, 0.4};
  rebalance_shares({100.0, 100.0}, {0.0, 1.0}, kept);
  EXPECT_EQ(kept, (std::vector<double>{0.6, 0.4}));
  // Ranges at shares 0.25 / 0.75 of 1000 equal floes (no pairs): 250 and 750 floes.
  std::vector<long> fb, pb;
  ownership_ranges(1000, 2, 1.0, {}, {0.25, 0.75}, fb, pb);
  EXPECT_EQ(fb, (std::vector<long>{0, 250, 1000}));
  EXPECT_EQ(pb, (std::vector<long>{0, 0, 0}));
}

TEST(FloeOrder, SortCarriesEveryFloeStateIdAndTangentialHistory) {
  Simulation sim(layered_strip());
  sim.set_spatial_sort(false);  // step()'s sorts keep the order: ids are indices
  sim.place_initial_cover();
  sim.compute_forces();
  run_with_feeds(sim, 40, 20);
  const FloeArrays before = sim.floes();
  for (std::size_t i = 0; i < before.size(); ++i) ASSERT_EQ(before.id[i], i);
  const auto springs = springs_by_id(sim);
  ASSERT_GT(springs.size(), 100u) << "friction: touching pairs carry a spring";
  sim.set_spatial_sort(true);
  sim.sort_floes();
  const FloeArrays& after = sim.floes();
  ASSERT_EQ(after.size(), before.size());
  const std::vector<std::size_t> at = sim.index_by_id();
  long moved = 0;
  for (std::size_t id = 0; id < before.size(); ++id) {
    const std::size_t i = at[id];
    ASSERT_EQ(after.id[i], id);
    moved += i != id;
    EXPECT_EQ(after.x[i], before.x[id]);
    EXPECT_EQ(after.v[i], before.v[id]);
    EXPECT_EQ(after.l[i], before.l[id]);
    EXPECT_EQ(after.q[i].coeffs(), before.q[id].coeffs());
    EXPECT_EQ(after.f[i], before.f[id]);
    EXPECT_EQ(after.tau[i], before.tau[id]);
    EXPECT_EQ(after.fixed[i], before.fixed[id]);
    EXPECT_EQ(after.has_floe_below[i], before.has_floe_below[id]);
    EXPECT_EQ(after.in_contact[i], before.in_contact[id]);
  }
  // Layer by layer became cell by cell: most floes moved, and x now rises along the index
  // (within a cell of 1.15 floe sizes).
  EXPECT_GT(moved, static_cast<long>(before.size()) / 2);
  const double cell = 2.0 * sim.shape().bounding_radius_m() * 1.15;
  for (std::size_t i = 1; i < after.size(); ++i)
    ASSERT_GT(after.x[i].x(), after.x[i - 1].x() - cell);
  // The springs under the new numbers, each equal (negated when the pair's order swapped).
  EXPECT_EQ(springs_by_id(sim), springs);
}

TEST(FloeOrder, SortedRunAgreesWithTheIdentityOrderToRounding) {
  // Sorted every 20 steps against the same run whose sort is the identity (the same forced
  // rebuilds): only the order of the per-floe force sums (pairs in pair order) and of the pair's
  // two floes differ. 60 steps, 6 sorts, two fed rows.
  auto final_state = [](bool sort) {
    Simulation sim(layered_strip());
    sim.set_spatial_sort(sort);
    sim.place_initial_cover();
    sim.compute_forces();
    run_with_feeds(sim, 60, 10);
    return sim;
  };
  const Simulation a = final_state(true);
  const Simulation b = final_state(false);
  ASSERT_EQ(a.floes().size(), b.floes().size());
  EXPECT_GT(a.last_stats().contacts, 300);
  const ByIdDifference d = difference_by_id(a, b);
  EXPECT_GT(d.reordered, static_cast<long>(a.floes().size()) / 2) << "the sort did reorder";
  // Rounding: positions are ~4 m (one ulp 8.9e-16 m), measured 1.3e-15 m and 5.8e-14 m/s
  // after the 60 steps; allowed 1000 times that. A physics slip (a lost spring, a flag on the
  // wrong floe) moves a floe by its force x dt^2 / m, above 1e-6 m here.
  EXPECT_LT(d.dx_m, 1e-12);
  EXPECT_LT(d.dv_m_per_s, 1e-10);
  const double ke_a = a.kinetic_energy_j(), ke_b = b.kinetic_energy_j();
  EXPECT_NEAR(ke_a, ke_b, 1e-12 * ke_b);  // measured 1.1e-15 relative
}

TEST(FloeOrder, CheckpointAfterASortContinuesBitwiseAtAnyThreadCount) {
  // A sort every 20 steps; checkpoint at 30 (after the sorts at 0 and 20: ids are not indices),
  // restore into a fresh simulation, and both continue past the sort at 40 to step 60: the same
  // bytes. The continuation on 1 and on 2 threads is bitwise the same too.
  const Scene s = layered_strip();
  const Continued one = continued_after_checkpoint(s, 1);
  const Continued two = continued_after_checkpoint(s, 2);
  EXPECT_GT(one.moved, one.floes / 2);
  EXPECT_TRUE(one.state == two.state) << "the 2-thread state differs from the 1-thread state";
}

TEST(FloeOrder, SeparationCertificatesChangeNothingBitwise) {
  // The contact pass skips the narrow phase of pairs its separation certificates prove apart
  // (docs/twin.md); the narrow phase would have found them apart, so the state is the same
  // bytes with the certificates forced off, through sorts (which drop them), rebuilds (which
  // carry them), two fed rows and friction (a skipped pair's spring is reset as an apart one's),
  // on 1 and 2 threads. Per step the pairs within reach are the same either way: those the
  // certificates skip plus those the narrow phase sees; and most apart ones are skipped.
  const Scene s = layered_strip();
  auto final_state = [&](bool certify, int threads, long& skipped, long& asked) {
    const int previous = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(s);
    sim.use_separation_certificates(certify);
    sim.place_initial_cover();
    sim.compute_forces();
    sim.set_sort_interval_steps(20);
    skipped = asked = 0;
    for (int k = 0; k < 60; ++k) {
      if (k == 0 || k == 30) sim.feed();
      sim.step();
      skipped += sim.last_stats().certified_apart;
      asked += sim.last_stats().narrow_phase_calls;
    }
    omp_set_num_threads(previous);
    EXPECT_GT(sim.last_stats().contacts, 300);
    return sim.serialize();
  };
  long skipped_off = 0, asked_off = 0, skipped_on = 0, asked_on = 0, skipped_2 = 0, asked_2 = 0;
  const std::string off = final_state(false, 1, skipped_off, asked_off);
  const std::string on = final_state(true, 1, skipped_on, asked_on);
  const std::string on_2 = final_state(true, 2, skipped_2, asked_2);
  EXPECT_TRUE(on == off) << "the certificates changed the state";
  EXPECT_TRUE(on_2 == off) << "the certificates on 2 threads changed the state";
  EXPECT_EQ(skipped_off, 0);
  EXPECT_EQ(skipped_on + asked_on, asked_off);  // the same pairs within reach
  EXPECT_EQ(skipped_2, skipped_on);             // the same certificates on 2 threads
  std::printf("within reach %ld pair-steps: %ld skipped by certificates\n", asked_off, skipped_on);
  EXPECT_GT(skipped_on, asked_off / 4);
}

// The contact pass's sweep over the listed pairs (pair_distance.hpp): the AVX2 loop and the
// baseline one keep the same pairs with the same offsets, bit for bit, and both are the plain
// definition: d = x_j - x_i with d.y - width x round(d.y / width) on a periodic strip, kept
// when |d|^2 < reach^2 and no certificate holds (room = budget - (spin_i + spin_j) > 0 and
// |d - d0|^2 < room^2). Floes in and beyond the strip (|d.y / width| up to 4: the rare lanes
// min_image rounds with the library), certificates that hold, fail by a hair or are absent,
// ranges that do not start or end on a multiple of four.
TEST(FloeOrder, PairSweepAvx2IsBitwiseTheBaseline) {
  std::mt19937_64 rng(47);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double width = 3.75, reach = 1.2;
  const long n_floes = 700;
  std::vector<Eigen::Vector3d> x(n_floes);
  for (long i = 0; i < n_floes; ++i) {
    // One floe in 20 far outside the strip (a wrap by more than one width).
    const double y = i % 20 == 0 ? (u(rng) - 0.5) * 8.0 * width : u(rng) * width;
    x[i] = Eigen::Vector3d(30.0 * u(rng), y, 0.3 * (u(rng) - 0.5));
  }
  // Pairs of floes whose x are within 2 reach, in (i, j) order, as a broad phase lists them.
  std::vector<PairFloes> floes;
  for (long i = 0; i < n_floes; ++i) {
    for (long j = i + 1; j < n_floes; ++j) {
      if (std::fabs(x[j].x() - x[i].x()) < 2.0 * reach) {
        floes.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      }
    }
  }
  const long np = static_cast<long>(floes.size());
  std::vector<double> spin(n_floes);
  for (double& s : spin) s = 0.01 * u(rng);
  // Certificates: a third none, a third holding with room to spare, a third at the edge (the
  // closure within 1e-12 of the room either side).
  std::vector<PairCertificate> certs(np);
  for (long p = 0; p < np; ++p) {
    const PairFloes f = floes[p];
    Eigen::Vector3d d = x[f.j] - x[f.i];
    d.y() -= width * std::round(d.y() / width);
    const Eigen::Vector3d shift = 0.02 * Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    const double kind = u(rng);
    certs[p].d = d + shift;
    const double spins = spin[f.i] + spin[f.j];
    if (kind < 1.0 / 3.0) {
      certs[p].budget = 0.0;
    } else if (kind < 2.0 / 3.0) {
      certs[p].budget = shift.norm() * 2.0 + spins;
    } else {
      certs[p].budget = shift.norm() + (u(rng) - 0.5) * 2e-12 + spins;
    }
  }
  const double reach2 = reach * reach;
  long compared = 0, far_lanes = 0, certified_total = 0, kept_total = 0, beyond_total = 0;
  for (const bool periodic : {true, false}) {
    for (const bool certify : {true, false}) {
      for (const auto& [p_begin, p_end] : {std::pair<long, long>{0, np}, {3, np - 2}, {5, 11}}) {
        PairSweep s;
        s.floes = floes.data();
        s.p_begin = p_begin;
        s.p_end = p_end;
        s.x = x.data();
        s.width_m = width;
        s.periodic = periodic;
        s.reach2_m2 = reach2;
        if (certify) {
          s.certs = certs.data();
          s.spin = spin.data();
        }
        // The definition, pair by pair.
        std::vector<NearPair> truth;
        long truth_certified = 0;
        for (long p = p_begin; p < p_end; ++p) {
          const PairFloes f = floes[p];
          Eigen::Vector3d d = x[f.j] - x[f.i];
          if (periodic) {
            far_lanes += std::fabs(d.y() / width) >= 1.5 ? 1 : 0;
            d.y() -= width * std::round(d.y() / width);
          }
          if (!(d.squaredNorm() < reach2)) {
            ++beyond_total;
            continue;
          }
          if (certify) {
            const double room = certs[p].budget - (spin[f.i] + spin[f.j]);
            if (room > 0.0 && (d - certs[p].d).squaredNorm() < room * room) {
              ++truth_certified;
              continue;
            }
          }
          truth.push_back({d, static_cast<std::uint32_t>(p)});
        }
        const long size = p_end - p_begin;
        for (const IsaChoice isa : {IsaChoice::kBaseline, IsaChoice::kAuto}) {
          std::vector<NearPair> out(static_cast<std::size_t>(size));
          const PairSweepCounts c = sweep_pairs(s, out.data(), isa);
          ASSERT_EQ(c.kept, static_cast<long>(truth.size()));
          ASSERT_EQ(c.certified, truth_certified);
          for (long q = 0; q < c.kept; ++q) {
            ASSERT_EQ(out[q].p, truth[q].p) << "slot " << q;
            ASSERT_EQ(std::memcmp(out[q].d.data(), truth[q].d.data(), sizeof(double) * 3), 0)
                << "pair " << out[q].p << " periodic " << periodic;
          }
          ++compared;
        }
        certified_total += truth_certified;
        kept_total += static_cast<long>(truth.size());
      }
    }
  }
  EXPECT_EQ(compared, 24);
  std::printf("AVX2: %s; %ld pairs: %ld kept, %ld certified, %ld beyond reach, %ld far wraps\n",
              pair_sweep_has_avx2() ? "yes" : "no", np, kept_total, certified_total, beyond_total,
              far_lanes);
  EXPECT_GT(far_lanes, 100);
  EXPECT_GT(certified_total, 1000);
  EXPECT_GT(kept_total, 1000);
  EXPECT_GT(beyond_total, 1000);
}

// A strip without floes has no pairs and a null position array (an empty vector's data()):
// both loops must return nothing without touching it (UBSan found the AVX2 loop dereferencing
// the null pointer for the fed strips that start empty).
TEST(FloeOrder, PairSweepOfAnEmptyStripTouchesNoPositions) {
  for (const bool periodic : {false, true}) {
    for (const IsaChoice isa : {IsaChoice::kAuto, IsaChoice::kBaseline}) {
      PairSweep s;
      s.floes = nullptr;
      s.x = nullptr;
      s.p_begin = s.p_end = 0;
      s.width_m = 3.75;
      s.periodic = periodic;
      s.reach2_m2 = 1.44;
      const double spin = 0.0;
      const PairCertificate cert;
      for (const bool certify : {false, true}) {
        s.certs = certify ? &cert : nullptr;
        s.spin = certify ? &spin : nullptr;
        NearPair out[1];
        const PairSweepCounts c = sweep_pairs(s, out, isa);
        EXPECT_EQ(c.kept, 0);
        EXPECT_EQ(c.certified, 0);
      }
    }
  }
}
