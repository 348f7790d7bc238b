#include "twin/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "twin/simulation.hpp"

namespace wavetank::twin {
namespace {

// Version 2 added the checksum; a file of another version is refused, never guessed at.
constexpr char kCheckpointFamily[] = "WAVETANK-TWIN-CHECKPOINT-";
// 3: floe ids; 4: the pairs' spawn allowance flag (the contact law changed with it: a version 3
// state may hold floes a capped law let pass through each other).
constexpr char kCheckpointMagic[] = "WAVETANK-TWIN-CHECKPOINT-4";

void put_vector(std::ostringstream& out, const std::vector<double>& v) {
  const std::uint64_t n = v.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(v.data()), n * sizeof(double));
}

std::string serialize(const Accumulators& a) {
  std::ostringstream out(std::ios::binary);
  put_vector(out, a.t);
  put_vector(out, a.h);
  put_vector(out, a.x0_t);
  put_vector(out, a.x0);
  const double scalars[] = {a.drift_sum,
                            a.drift_weight,
                            a.kinetic_max,
                            static_cast<double>(a.contact_samples),
                            a.contacts_per_floe_sum,
                            a.max_overlap};
  out.write(reinterpret_cast<const char*>(scalars), sizeof scalars);
  out.write(reinterpret_cast<const char*>(a.floe_steps), sizeof a.floe_steps);
  put_vector(out, a.barrier_n_per_m);
  put_vector(out, a.porosity);
  out.write(reinterpret_cast<const char*>(&a.barrier_sum_n), sizeof a.barrier_sum_n);
  out.write(reinterpret_cast<const char*>(&a.barrier_steps), sizeof a.barrier_steps);
  put_vector(out, a.compression_sum_n);
  out.write(reinterpret_cast<const char*>(&a.compression_steps), sizeof a.compression_steps);
  out.write(reinterpret_cast<const char*>(&a.max_wall_overlap), sizeof a.max_wall_overlap);
  out.write(reinterpret_cast<const char*>(&a.crossed_contact_steps),
            sizeof a.crossed_contact_steps);
  return out.str();
}

// Reads a checkpoint block front to back; a read past its end is a truncated checkpoint.
struct BlockReader {
  const std::string& s;
  std::size_t pos = 0;
  bool more() const { return pos < s.size(); }
  void get(void* p, std::size_t n) {
    if (pos + n > s.size()) throw InputError("", "checkpoint", "truncated checkpoint");
    if (n == 0) return;  // an empty vector's data() may be null: memcpy(null, ..., 0) is UB
    std::memcpy(p, s.data() + pos, n);
    pos += n;
  }
  void vec(std::vector<double>& v) {
    std::uint64_t n = 0;
    get(&n, sizeof n);
    // A count larger than the bytes left is damage: refuse it before allocating.
    if (n > (s.size() - pos) / sizeof(double))
      throw InputError("", "checkpoint", "truncated checkpoint");
    v.resize(n);
    get(v.data(), n * sizeof(double));
  }
};

Accumulators deserialize_accumulators(BlockReader& r) {
  Accumulators a;
  r.vec(a.t);
  r.vec(a.h);
  r.vec(a.x0_t);
  r.vec(a.x0);
  double scalars[6];
  r.get(scalars, sizeof scalars);
  a.drift_sum = scalars[0];
  a.drift_weight = scalars[1];
  a.kinetic_max = scalars[2];
  a.contact_samples = static_cast<long>(scalars[3]);
  a.contacts_per_floe_sum = scalars[4];
  a.max_overlap = scalars[5];
  // Written since the floe-step counts were added; a checkpoint without them resumes at zero.
  if (r.more()) r.get(a.floe_steps, sizeof a.floe_steps);
  // Written since the barrier force was added; older checkpoints resume with the samples
  // before the resume unknown (NaN, left out of the means).
  if (r.more()) {
    r.vec(a.barrier_n_per_m);
    r.vec(a.porosity);
    r.get(&a.barrier_sum_n, sizeof a.barrier_sum_n);
    r.get(&a.barrier_steps, sizeof a.barrier_steps);
  }
  if (r.more()) {
    r.vec(a.compression_sum_n);
    r.get(&a.compression_steps, sizeof a.compression_steps);
  }
  if (r.more()) r.get(&a.max_wall_overlap, sizeof a.max_wall_overlap);
  if (r.more()) r.get(&a.crossed_contact_steps, sizeof a.crossed_contact_steps);
  if (a.barrier_n_per_m.size() != a.t.size() || a.porosity.size() != a.t.size()) {
    a.barrier_n_per_m.assign(a.t.size(), std::numeric_limits<double>::quiet_NaN());
    a.porosity.assign(a.t.size(), std::numeric_limits<double>::quiet_NaN());
  }
  return a;
}

// The far_flux record (StoredFarFlux), after the accumulators. A tag first: kNoFarFlux for
// every other run, so that later fields can follow.
constexpr std::uint64_t kNoFarFlux = 0;
constexpr std::uint64_t kFarFluxRecord = 1;

void put_far_flux(std::ostringstream& out, const NearFeederClock& clock) {
  const bool stored = clock.far_flux.simulated_s > 0;  // the pre-run ran (drift: far_flux)
  const std::uint64_t tag = stored ? kFarFluxRecord : kNoFarFlux;
  out.write(reinterpret_cast<const char*>(&tag), sizeof tag);
  if (!stored) return;
  const FarFlux& f = clock.far_flux;
  const double scalars[] = {f.speed_m_per_s, f.front_speed_m_per_s, f.settle_s,
                            f.window_s,      f.simulated_s,         f.dt_s,
                            clock.start_s};
  out.write(reinterpret_cast<const char*>(scalars), sizeof scalars);
  const std::int64_t counts[] = {f.rows_fitted, f.floe_steps};
  out.write(reinterpret_cast<const char*>(counts), sizeof counts);
  put_vector(out, f.row_times_s);
}

// Written since a resume skips the far_flux pre-run; a checkpoint without it (or with
// kNoFarFlux) re-runs the pre-run as before.
std::optional<StoredFarFlux> get_far_flux(BlockReader& r) {
  if (!r.more()) return std::nullopt;
  std::uint64_t tag = 0;
  r.get(&tag, sizeof tag);
  if (tag == kNoFarFlux) return std::nullopt;
  if (tag != kFarFluxRecord)
    throw InputError("", "checkpoint", "unknown far_flux record tag " + std::to_string(tag));
  StoredFarFlux out;
  FarFlux& f = out.far_flux;
  double scalars[7];
  r.get(scalars, sizeof scalars);
  f.speed_m_per_s = scalars[0];
  f.front_speed_m_per_s = scalars[1];
  f.settle_s = scalars[2];
  f.window_s = scalars[3];
  f.simulated_s = scalars[4];
  f.dt_s = scalars[5];
  out.start_s = scalars[6];
  std::int64_t counts[2];
  r.get(counts, sizeof counts);
  f.rows_fitted = static_cast<long>(counts[0]);
  f.floe_steps = counts[1];
  r.vec(f.row_times_s);
  return out;
}

// 64-bit FNV-1a of the payload: a flipped or lost byte anywhere in it is detected.
std::uint64_t checkpoint_checksum(const std::string& a, const std::string& b) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::string* part : {&a, &b}) {
    for (unsigned char c : *part) {
      h ^= c;
      h *= 1099511628211ull;
    }
  }
  return h;
}

}  // namespace

// Layout: magic line, scene name line, then uint64 sizes of the simulation and probe blocks,
// uint64 checksum of both, the two blocks (native byte order; a checkpoint is for resuming on
// the same machine, not for archiving). The probe block holds the accumulators, then the
// far_flux record. Written atomically: a kill leaves the old one whole.
void write_checkpoint(const std::string& path, const Scene& scene, const Simulation& sim,
                      const Accumulators& acc, const NearFeederClock& clock) {
  const std::string body = sim.serialize();
  std::ostringstream probe_block(std::ios::binary);
  probe_block << serialize(acc);
  put_far_flux(probe_block, clock);
  const std::string probes = probe_block.str();
  std::ostringstream out(std::ios::binary);
  out << kCheckpointMagic << '\n' << scene.name << '\n';
  const std::uint64_t header[3] = {body.size(), probes.size(), checkpoint_checksum(body, probes)};
  out.write(reinterpret_cast<const char*>(header), sizeof header);
  out << body << probes;
  write_text_atomic(path, out.str());
}

// Reads and checks the file and its probe block; the simulation block is restored by the
// caller (after the near feeder's clock, which may come from the far_flux record).
Checkpoint read_checkpoint(const std::string& path, const Scene& scene) {
  const std::string data = read_file_text(path);
  std::istringstream in(data);
  std::string magic, name;
  std::getline(in, magic);
  std::getline(in, name);
  if (magic != kCheckpointMagic) {
    if (magic.rfind(kCheckpointFamily, 0) == 0) {
      throw InputError(path, "",
                       "twin checkpoint format '" + magic + "', this wavetank reads '" +
                           kCheckpointMagic + "' only; start again without --resume");
    }
    throw InputError(path, "", "not a twin checkpoint");
  }
  if (!in) throw InputError(path, "", "truncated checkpoint");
  if (name != scene.name) {
    throw InputError(path, "", "checkpoint of scene '" + name + "', not '" + scene.name + "'");
  }
  std::size_t pos = magic.size() + name.size() + 2;
  std::uint64_t header[3];
  if (pos + sizeof header > data.size()) throw InputError(path, "", "truncated checkpoint");
  std::memcpy(header, data.data() + pos, sizeof header);
  pos += sizeof header;
  const std::size_t left = data.size() - pos;
  if (header[0] > left || header[1] > left - header[0])
    throw InputError(path, "", "truncated checkpoint");
  if (header[0] + header[1] != left) {
    throw InputError(path, "",
                     "corrupt checkpoint: " + std::to_string(left - header[0] - header[1]) +
                         " bytes after the data");
  }
  Checkpoint c;
  c.path = path;
  c.body = data.substr(pos, header[0]);
  const std::string probes = data.substr(pos + header[0], header[1]);
  if (checkpoint_checksum(c.body, probes) != header[2])
    throw InputError(path, "", "corrupt checkpoint: checksum mismatch");
  try {
    BlockReader r{probes};
    c.acc = deserialize_accumulators(r);
    c.far_flux = get_far_flux(r);
  } catch (const InputError& e) {
    throw InputError(path, e.field(), e.problem());  // the blocks' readers do not know the file
  }
  return c;
}

void check_resumed_step(const std::string& path, double time_s, long steps, double clock_start_s,
                        double dt_s) {
  if (steps <= 0) return;
  // The clock adds dt every step: its rounding is ~steps x eps relative, far below 1e-6.
  const double written_dt_s = (time_s - clock_start_s) / static_cast<double>(steps);
  if (std::abs(written_dt_s - dt_s) <= 1e-6 * dt_s) return;
  std::ostringstream m;
  m.precision(6);
  m << "written at a step of " << 1e3 * written_dt_s << " ms (t = " << time_s << " s after "
    << steps << " steps from " << clock_start_s << " s), this scene steps " << 1e3 * dt_s
    << " ms: resume with the scene as it was written (run.dt_s, run.dt_safety and contact.face set "
       "the step; the join's step rule, session 15, shortened the auto step of plates by "
       "1/sqrt(2)), or start again without --resume";
  throw InputError(path, "run.dt_s", m.str());
}

void restore_simulation(const Checkpoint& c, Simulation& sim) {
  try {
    sim.deserialize(c.body);
  } catch (const InputError& e) {
    throw InputError(c.path, e.field(), e.problem());
  }
}

}  // namespace wavetank::twin
