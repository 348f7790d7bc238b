#include "twin/granular.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/cpu.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "twin/twin.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::twin {
namespace {

using waves::kPi;
// Solid sphere: I = 2/5 m r^2 (LAMMPS fix nve/sphere's default).
constexpr double kInertiaFactor = 0.4;
// Auto time step: 50 steps per binary collision (the usual DEM choice); a given dt must leave
// at least 10 (velocity Verlet on the damped oscillator is stable below t_c / pi, and at 10
// steps the restitution is within about 2 % of the analytic value).
constexpr double kAutoStepsPerCollision = 50.0;
constexpr double kMinStepsPerCollision = 10.0;

// Nearest periodic image of a coordinate difference whose magnitude is below 1.5 L (positions
// are wrapped at every rebuild and move less than half a skin between rebuilds).
inline double nearest_image(double d, double l, double half) {
  d -= d > half ? l : 0.0;
  d += d < -half ? l : 0.0;
  return d;
}

}  // namespace

GranularSystem::GranularSystem(const Scene& scene) : scene_(scene) {
  if (scene.contact.law != ContactLawKind::kHookeHistory) {
    throw InputError(scene.source, "contact.law", "the granular engine needs hooke_history");
  }
  const double d = scene.floes.size_m;
  radius_ = 0.5 * d;
  mass_ = scene.floes.density_kg_m3 * kPi / 6.0 * d * d * d;
  law_.kn_n_per_m = scene.contact.kn_n_per_m;
  law_.kt_n_per_m = scene.contact.kt_n_per_m;
  law_.gamma_n_per_s = scene.contact.gamma_n_per_s;
  law_.gamma_t_per_s = scene.contact.gamma_t_per_s;
  law_.friction = scene.floes.friction;
  skin_ = scene.contact.skin_m;
  gravity_ = scene.run.gravity_m_per_s2;
  x_lo_ = scene.domain.x_min_m;
  lx_ = scene.domain.barrier_x_m - scene.domain.x_min_m;
  ly_ = scene.domain.width_m;
  double tc = law_.collision_time_s(0.5 * mass_);
  if (!(tc > 0.0)) tc = kPi / std::sqrt(law_.kn_n_per_m / (0.5 * mass_));  // overdamped
  if (scene.run.dt_s) {
    if (*scene.run.dt_s > tc / kMinStepsPerCollision) {
      std::ostringstream msg;
      msg << "dt " << *scene.run.dt_s << " s leaves fewer than " << kMinStepsPerCollision
          << " steps per collision (collision time " << tc << " s); use at most "
          << tc / kMinStepsPerCollision << " s or 'auto'";
      throw InputError(scene.source, "run.dt_s", msg.str());
    }
    dt_ = *scene.run.dt_s;
  } else {
    dt_ = tc / kAutoStepsPerCollision;
  }
}

void GranularSystem::add_particle(double x, double y, double z, double vx, double vy, double vz,
                                  double wx, double wy, double wz) {
  p_.s.push_back({x, y, z, vx, vy, vz, wx, wy, wz});
  p_.f.push_back({});
  for (int k = 0; k < 3; ++k) p_.floor_shear.push_back(0.0);
  p_.id.push_back(static_cast<std::uint32_t>(p_.id.size()));
  nbr_start_.clear();  // force a rebuild
}

void GranularSystem::load_initial_state() {
  const SupplySpec& s = scene_.supply;
  if (!s.state_csv.empty()) {
    CsvOptions o;
    o.required_columns = {"x_m", "y_m", "z_m"};
    const CsvTable t = read_csv(s.state_csv, o);
    auto col = [&](const char* name) -> const std::vector<double>* {
      return t.has(name) ? &t.column(name) : nullptr;
    };
    const auto* x = col("x_m");
    const auto* y = col("y_m");
    const auto* z = col("z_m");
    const std::vector<double>* v[6] = {col("vx_m_per_s"),   col("vy_m_per_s"),
                                       col("vz_m_per_s"),   col("wx_rad_per_s"),
                                       col("wy_rad_per_s"), col("wz_rad_per_s")};
    for (std::size_t r = 0; r < t.rows(); ++r) {
      double k[6];
      for (int c = 0; c < 6; ++c) k[c] = v[c] ? (*v[c])[r] : 0.0;
      add_particle((*x)[r], (*y)[r], (*z)[r], k[0], k[1], k[2], k[3], k[4], k[5]);
    }
  }
  for (const PlacedFloe& f : s.placed) {
    if (f.fixed) throw InputError(scene_.source, "supply.placed.fixed", "not in granular scenes");
    add_particle(f.x_m, f.y_m, f.z_m, f.vx_m_per_s, f.vy_m_per_s, f.vz_m_per_s);
  }
  if (p_.size() == 0) {
    throw InputError(scene_.source, "supply", "a granular scene needs state_csv or placed spheres");
  }
}

void GranularSystem::wrap_positions() {
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    p_.s[i].x -= lx_ * std::floor((p_.s[i].x - x_lo_) / lx_);
    p_.s[i].y -= ly_ * std::floor(p_.s[i].y / ly_);
  }
}

bool GranularSystem::needs_rebuild() const {
  if (nbr_start_.size() != p_.size() + 1) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const std::size_t n = p_.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p_.s[i].x - x_ref_[i], dy = p_.s[i].y - y_ref_[i], dz = p_.s[i].z - z_ref_[i];
    worst = std::max(worst, dx * dx + dy * dy + dz * dz);
  }
  return worst > limit2;
}

void GranularSystem::sort_by_cell(const std::vector<std::uint32_t>& cell) {
  // order_[k]: the old slot of the particle now in slot k (stable counting sort by cell).
  const std::size_t n = p_.size();
  std::vector<std::uint32_t>& start = cell_start_;  // sized ncells + 1 by the caller
  std::fill(start.begin(), start.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) ++start[cell[i] + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  order_.resize(n);
  slot_of_old_.assign(start.begin(), start.end() - 1);  // running fill pointers
  for (std::size_t i = 0; i < n; ++i)
    order_[slot_of_old_[cell[i]]++] = static_cast<std::uint32_t>(i);
  slot_of_old_.resize(n);
  for (std::size_t k = 0; k < n; ++k) slot_of_old_[order_[k]] = static_cast<std::uint32_t>(k);
  tmp_.resize(3 * n);
  tmp_s_.resize(n);
  tmp_f_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    tmp_s_[k] = p_.s[order_[k]];
    tmp_f_[k] = p_.f[order_[k]];
  }
  p_.s.swap(tmp_s_);
  p_.f.swap(tmp_f_);
  tmp_.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) tmp_[3 * k + c] = p_.floor_shear[3 * order_[k] + c];
  }
  p_.floor_shear.swap(tmp_);
  tmp_id_.resize(n);
  for (std::size_t k = 0; k < n; ++k) tmp_id_[k] = p_.id[order_[k]];
  p_.id.swap(tmp_id_);
}

void GranularSystem::rebuild() {
  ++rebuilds_;
  const std::size_t n = p_.size();
  wrap_positions();
  const double cutoff = 2.0 * radius_ + skin_;
  const double cutoff2 = cutoff * cutoff;
  const int ncx = std::max(1, static_cast<int>(lx_ / cutoff));
  const int ncy = std::max(1, static_cast<int>(ly_ / cutoff));
  double z_lo = p_.s[0].z, z_hi = p_.s[0].z;
  for (const GranularParticle& q : p_.s) {
    z_lo = std::min(z_lo, q.z);
    z_hi = std::max(z_hi, q.z);
  }
  const int ncz = std::max(1, static_cast<int>((z_hi - z_lo) / cutoff) + 1);
  const double sx = ncx / lx_, sy = ncy / ly_;
  auto cell_of = [&](std::size_t i, int& cx, int& cy, int& cz) {
    cx = std::clamp(static_cast<int>((p_.s[i].x - x_lo_) * sx), 0, ncx - 1);
    cy = std::clamp(static_cast<int>(p_.s[i].y * sy), 0, ncy - 1);
    cz = std::clamp(static_cast<int>((p_.s[i].z - z_lo) / cutoff), 0, ncz - 1);
  };
  cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    int cx, cy, cz;
    cell_of(i, cx, cy, cz);
    cell_[i] = static_cast<std::uint32_t>((cx * ncy + cy) * ncz + cz);
  }
  cell_start_.resize(static_cast<std::size_t>(ncx) * ncy * ncz + 1);
  // Keep the old list (old slots) for the history transfer, then re-sort the particles.
  old_start_.swap(nbr_start_);
  old_nbr_.swap(nbr_);
  old_shear_.swap(shear_);
  const bool have_old = old_start_.size() == n + 1;
  sort_by_cell(cell_);
  // Cells of the sorted particles are non-decreasing: cell_start_ now indexes new slots.
  nbr_start_.resize(n + 1);
  nbr_.clear();
  shear_.clear();
  const double hx = 0.5 * lx_, hy = 0.5 * ly_;
  for (std::size_t i = 0; i < n; ++i) {
    nbr_start_[i] = static_cast<std::uint32_t>(nbr_.size());
    int cx, cy, cz;
    cell_of(i, cx, cy, cz);
    // With fewer than three cells along a periodic axis several offsets reach the same cell.
    int xs[3], ys[3], nxs = 0, nys = 0;
    for (int d = -1; d <= 1; ++d) {
      const int kx = ((cx + d) % ncx + ncx) % ncx;
      if (std::find(xs, xs + nxs, kx) == xs + nxs) xs[nxs++] = kx;
      const int ky = ((cy + d) % ncy + ncy) % ncy;
      if (std::find(ys, ys + nys, ky) == ys + nys) ys[nys++] = ky;
    }
    for (int a = 0; a < nxs; ++a) {
      for (int b = 0; b < nys; ++b) {
        for (int kz = std::max(0, cz - 1); kz <= std::min(ncz - 1, cz + 1); ++kz) {
          const std::uint32_t c = static_cast<std::uint32_t>((xs[a] * ncy + ys[b]) * ncz + kz);
          for (std::uint32_t j = std::max<std::uint32_t>(cell_start_[c], i + 1);
               j < cell_start_[c + 1]; ++j) {
            const double dx = nearest_image(p_.s[i].x - p_.s[j].x, lx_, hx);
            const double dy = nearest_image(p_.s[i].y - p_.s[j].y, ly_, hy);
            const double dz = p_.s[i].z - p_.s[j].z;
            if (dx * dx + dy * dy + dz * dz < cutoff2) nbr_.push_back(j);
          }
        }
      }
    }
    // Cell order within a row is arbitrary: sort partners for a monotone walk over memory.
    std::sort(nbr_.begin() + nbr_start_[i], nbr_.end());
  }
  nbr_start_[n] = static_cast<std::uint32_t>(nbr_.size());
  shear_.assign(3 * nbr_.size(), 0.0);
  nbr_i_.resize(nbr_.size());
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(nbr_i_.begin() + nbr_start_[i], nbr_i_.begin() + nbr_start_[i + 1],
              static_cast<std::uint32_t>(i));
  }
  touching_.resize(nbr_.size());
  if (have_old) {
    // Carry the history of pairs still listed: old slots of (i, j), either orientation.
    auto find_old = [&](std::uint32_t a, std::uint32_t b) -> long {
      for (std::uint32_t k = old_start_[a]; k < old_start_[a + 1]; ++k) {
        if (old_nbr_[k] == b) return k;
      }
      return -1;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t oi = order_[i];
      for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
        const std::uint32_t oj = order_[nbr_[k]];
        long o = find_old(oi, oj);
        if (o < 0) o = find_old(oj, oi);
        if (o < 0) continue;
        for (int c = 0; c < 3; ++c) shear_[3 * k + c] = old_shear_[3 * o + c];
      }
    }
  }
  x_ref_.resize(n);
  y_ref_.resize(n);
  z_ref_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    x_ref_[i] = p_.s[i].x;
    y_ref_[i] = p_.s[i].y;
    z_ref_[i] = p_.s[i].z;
  }
}

template <bool kUpdate>
void GranularSystem::compute_forces() {
  const std::size_t n = p_.size();
  const double weight = mass_ * gravity_;
  GranularLoad* __restrict f = p_.f.data();
  const GranularParticle* __restrict q = p_.s.data();
  for (std::size_t i = 0; i < n; ++i) f[i] = {0.0, 0.0, -weight, 0.0, 0.0, 0.0};
  const std::uint32_t* __restrict nbr = nbr_.data();
  double* __restrict shear = shear_.data();
  const double radsum = 2.0 * radius_, radsum2 = radsum * radsum, r = radius_;
  const double meff = 0.5 * mass_, dt = dt_;
  const double lx = lx_, ly = ly_, hx = 0.5 * lx_, hy = 0.5 * ly_;
  const HookeHistoryLaw law = law_;
  // Pass 1 (branch-free): which listed pairs touch. Non-touching pairs lose their history;
  // touching ones are compacted into touching_ (about two thirds of the list in a pile, so a
  // branch here would be mispredicted a third of the time).
  const std::uint32_t* __restrict pair_i = nbr_i_.data();
  std::uint32_t* __restrict touching = touching_.data();
  const std::size_t np = nbr_.size();
  std::size_t nt = 0;
  for (std::size_t k = 0; k < np; ++k) {
    const GranularParticle& a = q[pair_i[k]];
    const GranularParticle& b = q[nbr[k]];
    const double dx = nearest_image(a.x - b.x, lx, hx);
    const double dy = nearest_image(a.y - b.y, ly, hy);
    const double dz = a.z - b.z;
    const bool touch = dx * dx + dy * dy + dz * dz < radsum2;
    const double keep = touch ? 1.0 : 0.0;
    shear[3 * k] *= keep;
    shear[3 * k + 1] *= keep;
    shear[3 * k + 2] *= keep;
    touching[nt] = static_cast<std::uint32_t>(k);
    nt += touch ? 1 : 0;
  }
  // Pass 2: the contact law on touching pairs only.
  for (std::size_t t = 0; t < nt; ++t) {
    const std::uint32_t k = touching[t];
    const std::uint32_t i = pair_i[k], j = nbr[k];
    const GranularParticle& a = q[i];
    const GranularParticle& b = q[j];
    const double dx = nearest_image(a.x - b.x, lx, hx);
    const double dy = nearest_image(a.y - b.y, ly, hy);
    const double dz = a.z - b.z;
    const double rsq = dx * dx + dy * dy + dz * dz;
    const ContactResult c = hooke_history_contact<kUpdate>(
        law, dx, dy, dz, rsq, radsum, a.vx - b.vx, a.vy - b.vy, a.vz - b.vz, r * (a.wx + b.wx),
        r * (a.wy + b.wy), r * (a.wz + b.wz), meff, dt, shear + 3 * k);
    GranularLoad& fi = f[i];
    fi.fx += c.fx;
    fi.fy += c.fy;
    fi.fz += c.fz;
    fi.tx -= r * c.torx;
    fi.ty -= r * c.tory;
    fi.tz -= r * c.torz;
    GranularLoad& fj = f[j];
    fj.fx -= c.fx;
    fj.fy -= c.fy;
    fj.fz -= c.fz;
    fj.tx -= r * c.torx;
    fj.ty -= r * c.tory;
    fj.tz -= r * c.torz;
  }
  const long contacts = static_cast<long>(nt);
  contacts_ = contacts;
  long floor_contacts = 0;
  if (scene_.domain.floor) {
    HookeHistoryLaw wall = law;
    wall.friction = scene_.domain.floor_friction;
    const double z0 = scene_.domain.floor_z_m;
    double* fs = p_.floor_shear.data();
    for (std::size_t i = 0; i < n; ++i) {
      const GranularParticle& a = q[i];
      const double dz = a.z - z0;
      double* s = fs + 3 * i;
      if (dz * dz > r * r) {
        s[0] = s[1] = s[2] = 0.0;
        continue;
      }
      ++floor_contacts;
      // A wall has infinite mass: m_eff is the particle's.
      const ContactResult c =
          hooke_history_contact<kUpdate>(wall, 0.0, 0.0, dz, dz * dz, r, a.vx, a.vy, a.vz, r * a.wx,
                                         r * a.wy, r * a.wz, mass_, dt, s);
      f[i].fx += c.fx;
      f[i].fy += c.fy;
      f[i].fz += c.fz;
      f[i].tx -= r * c.torx;
      f[i].ty -= r * c.tory;
      f[i].tz -= r * c.torz;
    }
  }
  floor_contacts_ = floor_contacts;
}

void GranularSystem::setup() {
  rebuild();
  compute_forces<false>();
}

void GranularSystem::step() {
  const std::size_t n = p_.size();
  const double dtf = 0.5 * dt_, dtfm = dtf / mass_;
  const double dtirot = dtf / (kInertiaFactor * radius_ * radius_ * mass_);
  // Half a step of velocity and spin from the current forces (velocity Verlet's kick).
  const auto half_kick = [&](std::size_t i) {
    p_.s[i].vx += dtfm * p_.f[i].fx;
    p_.s[i].vy += dtfm * p_.f[i].fy;
    p_.s[i].vz += dtfm * p_.f[i].fz;
    p_.s[i].wx += dtirot * p_.f[i].tx;
    p_.s[i].wy += dtirot * p_.f[i].ty;
    p_.s[i].wz += dtirot * p_.f[i].tz;
  };
  for (std::size_t i = 0; i < n; ++i) {
    half_kick(i);
    p_.s[i].x += dt_ * p_.s[i].vx;
    p_.s[i].y += dt_ * p_.s[i].vy;
    p_.s[i].z += dt_ * p_.s[i].vz;
  }
  if (needs_rebuild()) rebuild();
  compute_forces<true>();
  double check = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    half_kick(i);
    check += p_.s[i].vx * p_.s[i].vx + p_.s[i].vy * p_.s[i].vy + p_.s[i].vz * p_.s[i].vz;
  }
  t_ += dt_;
  ++steps_;
  if (!std::isfinite(check)) check_state();
}

void GranularSystem::check_state() const {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double s2 = p_.s[i].vx * p_.s[i].vx + p_.s[i].vy * p_.s[i].vy + p_.s[i].vz * p_.s[i].vz;
    if (std::isfinite(s2) && std::isfinite(p_.s[i].z)) continue;
    std::ostringstream state;
    state << "particle " << p_.id[i] << " at t = " << t_ << " s (step " << steps_
          << "), z = " << p_.s[i].z << " m, dt " << dt_ << " s";
    throw NumericalError("non-finite particle state: the time step is too large for kn",
                         state.str());
  }
}

double GranularSystem::kinetic_energy_j() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += p_.s[i].vx * p_.s[i].vx + p_.s[i].vy * p_.s[i].vy + p_.s[i].vz * p_.s[i].vz;
  }
  return 0.5 * mass_ * e;
}

double GranularSystem::rotational_energy_j() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += p_.s[i].wx * p_.s[i].wx + p_.s[i].wy * p_.s[i].wy + p_.s[i].wz * p_.s[i].wz;
  }
  return 0.5 * kInertiaFactor * mass_ * radius_ * radius_ * e;
}

double GranularSystem::mean_coordination() const {
  return p_.size() > 0 ? 2.0 * static_cast<double>(contacts_) / static_cast<double>(p_.size())
                       : 0.0;
}

nlohmann::json simulate_granular(const Scene& scene, const SimulationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  GranularSystem sys(scene);
  sys.load_initial_state();
  sys.setup();
  const long total = static_cast<long>(std::ceil(scene.run.duration_s / sys.dt_s() - 1e-9));
  const long stop =
      options.stop_after_s > 0
          ? std::min(total, static_cast<long>(std::llround(options.stop_after_s / sys.dt_s())))
          : total;
  const auto loop_start = std::chrono::steady_clock::now();
  const double cpu_start = process_cpu_s();
  while (sys.steps() < stop) sys.step();
  const double loop_cpu_s = process_cpu_s() - cpu_start;
  const auto end = std::chrono::steady_clock::now();
  const double loop_s = std::chrono::duration<double>(end - loop_start).count();
  const double wall_s = std::chrono::duration<double>(end - start).count();
  const double n = static_cast<double>(sys.particles().size());
  const HookeHistoryLaw& law = sys.law();
  nlohmann::json out;
  out["floes"] = sys.particles().size();
  out["steps"] = sys.steps();
  out["dt_s"] = sys.dt_s();
  out["wall_s"] = wall_s;
  out["warnings"] = nlohmann::json::array();
  out["settings"] = {{"engine", "granular"},
                     {"contact_law", "hooke_history"},
                     {"threads", 1},
                     {"kn_n_per_m", law.kn_n_per_m},
                     {"kt_n_per_m", law.kt_n_per_m},
                     {"gamma_n_per_s", law.gamma_n_per_s},
                     {"gamma_t_per_s", law.gamma_t_per_s},
                     {"friction", law.friction},
                     {"skin_m", scene.contact.skin_m},
                     {"mass_kg", sys.mass_kg()},
                     {"collision_time_s", law.collision_time_s(0.5 * sys.mass_kg())},
                     {"restitution", law.restitution(0.5 * sys.mass_kg())}};
  out["contacts"] = {{"pairs", sys.contact_pairs()},
                     {"floor", sys.floor_contacts()},
                     {"mean_coordination", sys.mean_coordination()}};
  out["energy"] = {{"kinetic_j", sys.kinetic_energy_j()},
                   {"rotational_j", sys.rotational_energy_j()}};
  out["granular"] = {{"loop_s", loop_s},
                     {"loop_cpu_s", loop_cpu_s},
                     {"particle_steps_per_s", loop_s > 0 ? n * sys.steps() / loop_s : 0.0},
                     {"kinetic_energy_j", sys.kinetic_energy_j()},
                     {"rotational_energy_j", sys.rotational_energy_j()},
                     {"mean_coordination", sys.mean_coordination()},
                     {"neighbour_rebuilds", sys.rebuilds()},
                     {"listed_pairs", sys.listed_pairs()}};
  return out;
}

}  // namespace wavetank::twin
