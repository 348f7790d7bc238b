#include "twin/simulation.hpp"

// Simulation::serialize / deserialize: the checkpoint's simulation bytes (the floes' state,
// the tangential histories, the random generator), for a bitwise continuation. The file around
// them: checkpoint.cpp.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <ios>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace wavetank::twin {
namespace {

// The per-floe part of the checkpoint: io(pointer, bytes) for each field in its order, one list
// for serialize (Floes = const FloeArrays) and deserialize.
template <class Floes, class Io>
void floe_fields(Floes& floes, std::size_t i, Io& io) {
  io(floes.x[i].data(), 3 * sizeof(double));
  io(floes.v[i].data(), 3 * sizeof(double));
  io(floes.l[i].data(), 3 * sizeof(double));
  io(floes.q[i].coeffs().data(), 4 * sizeof(double));
  io(floes.f[i].data(), 3 * sizeof(double));
  io(floes.tau[i].data(), 3 * sizeof(double));
  io(&floes.fixed[i], 1);
  io(&floes.has_floe_below[i], 1);
  io(&floes.in_contact[i], 1);
  io(&floes.wall_spawned[i], 1);
  io(&floes.id[i], sizeof floes.id[i]);
}

// The held hydrodynamic loads of floe i (hydrodynamics every N > 1 steps), in their order, one
// list for serialize (const arrays) and deserialize; the effective mass only with added mass.
template <class Held, class InvMass, class Io>
void held_fields(Held& held, InvMass& inv_m, bool added, std::size_t i, Io& io) {
  io(held[i].f.data(), 3 * sizeof(double));
  io(held[i].tau.data(), 3 * sizeof(double));
  io(held[i].df.data(), 3 * sizeof(double));
  io(held[i].dtau.data(), 3 * sizeof(double));
  io(&held[i].step, sizeof held[i].step);
  io(&held[i].volume_m3, sizeof(double));
  io(&held[i].wetted_area_m2, sizeof(double));
  io(held[i].centre_offset_m.data(), 3 * sizeof(double));
  if (added) io(inv_m[i].data(), 3 * sizeof(double));
}

// The held state's layout (and model), written after N: 4 since session 20 (the same bytes as 3,
// but floes in contact hold like free ones: a layout-3 checkpoint would go on under another
// model). Layout 1 (session 18, no tag) held the drag with the pressure loads; 2 (session 19's
// first) also kept the water's kinematics and two flags now derived from the step and the
// volume; 3 (session 19) took the quadrature every step for floes in contact.
constexpr std::uint32_t kHeldLayout = 4;

}  // namespace

std::string Simulation::serialize() const {
  std::ostringstream out(std::ios::binary);
  auto put = [&](const void* p, std::size_t bytes) {
    out.write(static_cast<const char*>(p), bytes);
  };
  const std::uint64_t n = floes_.size();
  put(&t_, sizeof t_);
  put(&steps_, sizeof steps_);
  put(&feeder_rows_, sizeof feeder_rows_);
  put(&n, sizeof n);
  for (std::size_t i = 0; i < n; ++i) {
    floe_fields(floes_, i, put);
  }
  std::uint64_t histories = 0;
  for (const PairEntry& e : broad_.pairs()) histories += e.has_history() ? 1 : 0;
  put(&histories, sizeof histories);
  for (const PairEntry& e : broad_.pairs()) {
    if (!e.has_history()) continue;
    put(&e.i, sizeof e.i);
    put(&e.j, sizeof e.j);
    put(e.spring.data(), 3 * sizeof(double));
    put(&e.spawned, sizeof e.spawned);
  }
  std::ostringstream rng;
  rng << rng_;
  const std::string r = rng.str();
  const std::uint64_t rl = r.size();
  put(&rl, sizeof rl);
  put(r.data(), r.size());
  // Hydrodynamics every N steps: the held loads (only then: the bytes of N = 1 are unchanged).
  if (hydro_every_ > 1) {
    const std::uint32_t every = static_cast<std::uint32_t>(hydro_every_);
    put(&every, sizeof every);
    put(&kHeldLayout, sizeof kHeldLayout);
    for (std::size_t i = 0; i < n; ++i) {
      held_fields(held_, held_inv_m_, added_mass_.any(), i, put);
    }
  }
  return out.str();
}

void Simulation::deserialize(const std::string& bytes) {
  std::size_t pos = 0;
  auto get = [&](void* p, std::size_t count) {
    if (pos + count > bytes.size()) throw InputError("", "checkpoint", "truncated checkpoint data");
    if (count == 0) return;  // empty vectors: data() may be null, memcpy(null, ..., 0) is UB
    std::memcpy(p, bytes.data() + pos, count);
    pos += count;
  };
  std::uint64_t n = 0;
  get(&t_, sizeof t_);
  get(&steps_, sizeof steps_);
  get(&feeder_rows_, sizeof feeder_rows_);
  get(&n, sizeof n);
  floes_ = FloeArrays{};
  f_prev_.clear();
  tau_prev_.clear();
  inv_m_.clear();
  held_.clear();
  held_inv_m_.clear();
  for (std::uint64_t i = 0; i < n; ++i) {
    add_floe(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    floe_fields(floes_, i, get);
  }
  std::vector<unsigned char> seen(n, 0);
  for (std::uint32_t id : floes_.id) {
    if (id >= n || seen[id]) throw InputError("", "checkpoint", "floe ids are not 0..n-1");
    seen[id] = 1;
  }
  std::uint64_t histories = 0;
  get(&histories, sizeof histories);
  broad_.rebuild(floes_.x);
  fresh_id_from_ = static_cast<std::uint32_t>(n);  // restored, not placed: none is fresh
  floe_bounds_.clear();
  pair_bounds_.clear();
  auto& pairs = broad_.pairs();
  for (std::uint64_t s = 0; s < histories; ++s) {
    std::uint32_t i = 0, j = 0;
    Eigen::Vector3d spring;
    std::uint8_t spawned = 0;
    get(&i, sizeof i);
    get(&j, sizeof j);
    get(spring.data(), 3 * sizeof(double));
    get(&spawned, sizeof spawned);
    for (PairEntry& e : pairs) {
      if (e.i == i && e.j == j) {
        e.spring = spring;
        e.spawned = spawned;
      }
    }
  }
  std::uint64_t rl = 0;
  get(&rl, sizeof rl);
  std::string r(rl, '\0');
  get(r.data(), rl);
  std::istringstream rng(r);
  rng >> rng_;
  // The held hydrodynamic loads: present exactly when the scene holds them.
  std::uint32_t every = 1;
  if (pos < bytes.size()) get(&every, sizeof every);
  if (every != static_cast<std::uint32_t>(hydro_every_)) {
    std::ostringstream m;
    m << "written with hydrodynamics.every_steps " << every << ", this scene has " << hydro_every_
      << ": resume with the scene as it was written";
    throw InputError("", "hydrodynamics.every_steps", m.str());
  }
  if (hydro_every_ > 1) {
    std::uint32_t layout = 0;
    get(&layout, sizeof layout);
    if (layout != kHeldLayout) {
      std::ostringstream m;
      m << "the held loads were written by an older wavetank (held layout " << layout
        << ", this one reads " << kHeldLayout << "): this checkpoint cannot be resumed; run the "
        << "case again";
      throw InputError("", "hydrodynamics.every_steps", m.str());
    }
    for (std::uint64_t i = 0; i < n; ++i) {
      held_fields(held_, held_inv_m_, added_mass_.any(), i, get);
    }
  }
  const std::size_t np = pairs.size();
  pair_force_.assign(np, Eigen::Vector3d::Zero());
  pair_torque_i_.assign(np, Eigen::Vector3d::Zero());
  pair_torque_j_.assign(np, Eigen::Vector3d::Zero());
  pair_below_.assign(np, 0);
  // The effective masses belong to the restored forces: recomputed from the same state, or
  // with held loads the held ones (those of the floes' last quadrature).
  if (added_mass_.any()) {
    update_added_mass();
    if (hydro_every_ > 1) {
      for (std::uint64_t i = 0; i < n; ++i) {
        if (held_[i].step != kNoQuadrature && !floes_.fixed[i]) inv_m_[i] = held_inv_m_[i];
      }
    }
  }
}

}  // namespace wavetank::twin
