#include "twin/simulation.hpp"

// Simulation::contact_pass: the neighbour list, the pairs' distance test and separation
// certificates (pair_distance.hpp), the narrow phase of the pairs left (contact_normal.hpp) and
// the force of every touching pair, then the per-floe lists of the touching pairs that the
// force pass (floe_pass.cpp) gathers.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <omp.h>

#include "twin/simulation_detail.hpp"

namespace wavetank::twin {
namespace {

// A contact normal with |n_z| above this is "one floe on top of the other" (bottom layer test).
constexpr double kStackedNormalZ = 0.5;

}  // namespace

void Simulation::contact_pass(bool rebuild) {
  const bool certify = certificates_;
  const FaceLaw face = scene_.contact.face;
  if (rebuild) {
    // The certificates of the pairs still listed carry over (matched by their floes: both lists
    // are in (i, j) order; a certificate is a statement about floes i and j whatever the pair's
    // number) when they belong to the list being replaced and the floes kept their numbers
    // (sort_floes drops them; fed floes are appended: the old numbers stand).
    const bool carry = certify && cert_rebuild_ == broad_.rebuilds() &&
                       certs_.size() == broad_.pairs().size() && spin_.size() == floes_.size();
    if (carry) {
      cert_floes_ = broad_.pair_floes();
      cert_scratch_.swap(certs_);
    }
    broad_.rebuild(floes_.x);
    // Sized, not cleared: a pair's force, torques and stacking flag are read only in a pass
    // where it touches, which writes them first.
    const std::size_t np = broad_.pairs().size();
    pair_force_.resize(np);
    pair_torque_i_.resize(np);
    pair_torque_j_.resize(np);
    pair_below_.resize(np);
    if (carry) {
      certs_.assign(np, Certificate{});
      const std::vector<PairFloes>& now = broad_.pair_floes();
      const std::size_t old_np = cert_floes_.size();
      std::size_t k = 0;
      for (std::size_t p = 0; p < np; ++p) {
        const PairFloes f = now[p];
        while (k < old_np &&
               (cert_floes_[k].i < f.i || (cert_floes_[k].i == f.i && cert_floes_[k].j < f.j))) {
          ++k;
        }
        if (k < old_np && cert_floes_[k].i == f.i && cert_floes_[k].j == f.j) {
          certs_[p] = cert_scratch_[k];
        }
      }
      cert_rebuild_ = broad_.rebuilds();
    }
  }
  auto& pairs = broad_.pairs();
  const auto& floes_of = broad_.pair_floes();
  const long np = static_cast<long>(pairs.size());
  const long n = static_cast<long>(floes_.size());
  // Certificates belong to one pair list and one numbering of the floes: any other rebuild
  // (a checkpoint's), a sort or a state set from outside (compute_forces) drops them all and
  // restarts the spin sums.
  if (certify && (cert_rebuild_ != broad_.rebuilds() || certs_.size() != pairs.size() ||
                  spin_.size() != floes_.size())) {
    certs_.assign(pairs.size(), Certificate{});
    spin_.assign(floes_.size(), 0.0);
    cert_rebuild_ = broad_.rebuilds();
  }
  const double certify_eps =
      detail::kCertifyAbsM + detail::kCertifyRelative * shape_.bounding_radius_m();
  Certificate* const certs = certs_.data();
  const double* const spin = spin_.data();
  update_ownership(owner_count(n), rebuild || pair_bounds_.empty() || pair_bounds_.back() != np);
  const int owners = static_cast<int>(pair_bounds_.size()) - 1;
  if (owner_near_.size() < static_cast<std::size_t>(owners)) {
    owner_near_.resize(owners);
    owner_touching_.resize(owners);
  }
  const double width = scene_.domain.width_m;
  const bool periodic = scene_.domain.sides == SideBoundary::kPeriodic;
  const double m = derived_.mass.mass_kg;
  const bool friction = tangential_.friction > 0.0;
  const double dt = derived_.dt_s;
  const double bound = shape_.bounding_radius_m();
  const double reach2 = 4.0 * bound * bound;
  const double spawn_allowance = spawn_allowance_m_;
  const std::uint32_t fresh_from = fresh_id_from_;
  long contacts = 0, crossed = 0, narrow_calls = 0, certified = 0;
  double max_overlap = 0.0;
  // Owner c takes the pairs whose first floe is in its floe range (ownership_ranges).
#pragma omp parallel for schedule(static, 1) num_threads(owners) reduction(+ : contacts, crossed, narrow_calls, certified) reduction(max : max_overlap) if (owners > 1)
  for (int c = 0; c < owners; ++c) {
    const double t0 = owners > 1 ? omp_get_wtime() : 0.0;
    const long p_begin = pair_bounds_[c], p_end = pair_bounds_[c + 1];
    // The distance test of every listed pair, without branches, and the certificates of those
    // within reach: the pairs left for the narrow phase, in pair order, with their offsets in
    // `near` (on the pile a third of the list is the skin's, beyond reach, and 70 % of the rest
    // certified apart; pair_distance.hpp: AVX2 when the CPU has it, the same bits).
    std::vector<NearPair>& near = owner_near_[c];
    near.resize(static_cast<std::size_t>(p_end - p_begin));
    const PairFloes* const floe_pairs = floes_of.data();
    PairSweep sweep;
    sweep.floes = floe_pairs;
    sweep.p_begin = p_begin;
    sweep.p_end = p_end;
    sweep.x = floes_.x.data();
    sweep.width_m = width;
    sweep.periodic = periodic;
    sweep.reach2_m2 = reach2;
    if (certify) {
      sweep.certs = certs;
      sweep.spin = spin;
    }
    const PairSweepCounts counts = sweep_pairs(sweep, near.data());
    const long kept = counts.kept;
    certified += counts.certified;
    // Without friction every spring stays zero; with it, a pair out of touch loses its history
    // (one certified apart too: the narrow phase would find it apart).
    if (friction) {
      long q = 0;
      for (long p = p_begin; p < p_end; ++p) {
        if (q < kept && near[q].p == static_cast<std::uint32_t>(p)) {
          ++q;
        } else {
          pairs[p].spring.setZero();
        }
      }
    }
    std::vector<std::uint32_t>& touching = owner_touching_[c];
    touching.clear();
    for (long q = 0; q < kept; ++q) {
      const std::uint32_t p = near[q].p;
      const PairFloes f = floe_pairs[p];
      const Eigen::Vector3d& d = near[q].d;
      // The certificate (g0 at offset d0, spin sum S0), checked in the sweep: in i's centre
      // frame A's points have moved by at most spin_[i]'s growth since, B's by |d - d0| plus
      // spin_[j]'s; so the gap is at least g0 - |d - d0| - (S - S0) > eps, the narrow phase
      // would find the pair apart and the only effect of that, the spring's reset, is all there
      // is to do.
      const Pose& a = cached_pose(f.i);
      const Pose b{a.x + d, poses_[f.j].r};
      const ContactGeometry g = contact_between(shape_, samples_, a, b, IsaChoice::kAuto, face);
      ++narrow_calls;
      if (!g.touching) {
        if (friction) pairs[p].spring.setZero();
        if (certify) {
          certs[p].d = d;
          certs[p].budget = g.gap_lower_m > certify_eps
                                ? (g.gap_lower_m - certify_eps) + (spin[f.i] + spin[f.j])
                                : 0.0;
        }
        continue;
      }
      if (certify) certs[p].budget = 0.0;
      const bool fi = floes_.fixed[f.i] != 0, fj = floes_.fixed[f.j] != 0;
      if (fi && fj) continue;
      const double m_eff = (fi || fj) ? m : 0.5 * m;
      const Eigen::Vector3d wa = fi ? angular_velocity(a.r, floes_.l[f.i], 0.0, 0.0) : omega_[f.i];
      const Eigen::Vector3d wb = fj ? angular_velocity(b.r, floes_.l[f.j], 0.0, 0.0) : omega_[f.j];
      const Eigen::Vector3d va = floes_.v[f.i] + wa.cross(g.point - a.x);
      const Eigen::Vector3d vb = floes_.v[f.j] + wb.cross(g.point - b.x);
      const Eigen::Vector3d v_rel = vb - va;
      // The whole overlap is felt, but by a spawned pair (placed overlapping beyond the
      // allowance), which feels the allowance until it first comes within it.
      double felt = g.overlap_m;
      if (g.overlap_m > spawn_allowance) {
        PairEntry& e = pairs[p];
        if (floes_.id[f.i] >= fresh_from || floes_.id[f.j] >= fresh_from) e.spawned = 1;
        if (e.spawned) felt = spawn_allowance;
      } else if (pairs[p].spawned) {
        pairs[p].spawned = 0;
      }
      Eigen::Vector3d force, torque_i, torque_j;  // on B, on floe i, on floe j
      if (face == FaceLaw::kJoin) {
        // The normal force through the felt distance's gradient (face_contact.hpp), the
        // tangential one at g.point.
        const double approach =
            -(g.push.dot(floes_.v[f.j] - floes_.v[f.i]) + g.turn_a.dot(wa) + g.turn_b.dot(wb));
        const double f_n = normal_.force(felt, approach, m_eff);
        force = f_n * g.push;
        torque_i = f_n * g.turn_a;
        torque_j = f_n * g.turn_b;
        if (friction) {
          const Eigen::Vector3d f_t =
              tangential_.force(pairs[p].spring, g.normal, v_rel, f_n, m_eff, dt);
          force += f_t;
          torque_i += (g.point - a.x).cross(-f_t);
          torque_j += (g.point - b.x).cross(f_t);
        }
      } else {
        // The whole force at g.point (the centroid law's bits: its torques from the sum).
        const double f_n = normal_.force(felt, -v_rel.dot(g.normal), m_eff);
        force = f_n * g.normal;
        if (friction) force += tangential_.force(pairs[p].spring, g.normal, v_rel, f_n, m_eff, dt);
        torque_i = (g.point - a.x).cross(-force);
        torque_j = (g.point - b.x).cross(force);
      }
      pair_force_[p] = force;
      pair_torque_i_[p] = torque_i;
      pair_torque_j_[p] = torque_j;
      pair_below_[p] =
          g.normal.z() > kStackedNormalZ ? 1 : (g.normal.z() < -kStackedNormalZ ? 2 : 0);
      touching.push_back(p);
      ++contacts;
      crossed += g.crossed ? 1 : 0;
      max_overlap = std::max(max_overlap, g.overlap_m);
    }
    if (owners > 1) owner_s_[c] += omp_get_wtime() - t0;
  }
  stats_.contacts = contacts;
  stats_.max_overlap_m = max_overlap;
  stats_.crossed_contacts = crossed;
  stats_.narrow_phase_calls = narrow_calls;
  stats_.certified_apart = certified;
  // The touching pairs in pair order (the owners' ranges follow each other), and per floe its
  // touching pairs in pair order (a stable counting sort), each entry 2 p + (floe is j).
  touching_.clear();
  for (int c = 0; c < owners; ++c) {
    touching_.insert(touching_.end(), owner_touching_[c].begin(), owner_touching_[c].end());
  }
  touch_offsets_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const std::uint32_t p : touching_) {
    ++touch_offsets_[floes_of[p].i + 1];
    ++touch_offsets_[floes_of[p].j + 1];
  }
  for (long i = 0; i < n; ++i) touch_offsets_[i + 1] += touch_offsets_[i];
  touch_members_.resize(touch_offsets_[n]);
  touch_fill_.assign(touch_offsets_.begin(), touch_offsets_.end() - 1);
  for (const std::uint32_t p : touching_) {
    touch_members_[touch_fill_[floes_of[p].i]++] = 2 * p;
    touch_members_[touch_fill_[floes_of[p].j]++] = 2 * p + 1;
  }
}

}  // namespace wavetank::twin
