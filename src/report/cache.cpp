#include "report/cache.hpp"

#include <cstdio>
#include <filesystem>

#include "core/csv.hpp"
#include "core/output.hpp"

namespace wavetank::report {

ContentHash& ContentHash::add(const std::string& bytes) {
  constexpr std::uint64_t kPrime = 1099511628211ull;
  for (unsigned char c : bytes) {
    state_ ^= c;
    state_ *= kPrime;
  }
  // Length-delimit so that ("ab", "c") and ("a", "bc") differ.
  char length[32];
  const int n = std::snprintf(length, sizeof length, "|%zu|", bytes.size());
  for (int i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(length[i]);
    state_ ^= c;
    state_ *= kPrime;
  }
  return *this;
}

ContentHash& ContentHash::add_file(const std::string& path) {
  add(path);
  try {
    add(read_file_text(path));
  } catch (const std::exception&) {
    add("<missing>");
  }
  return *this;
}

std::string ContentHash::hex() const {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(state_));
  return buffer;
}

std::string StageCache::path(const std::string& stage, const std::string& run_id,
                             const std::string& key) const {
  return dir_ + "/" + run_id + "." + stage + "." + key + ".json";
}

std::optional<nlohmann::json> StageCache::load(const std::string& stage, const std::string& run_id,
                                               const std::string& key) const {
  if (!enabled()) return std::nullopt;
  const std::string p = path(stage, run_id, key);
  if (!std::filesystem::exists(p)) return std::nullopt;
  try {
    return nlohmann::json::parse(read_file_text(p));
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged cache entry is recomputed, never trusted
  }
}

void StageCache::store(const std::string& stage, const std::string& run_id, const std::string& key,
                       const nlohmann::json& value) const {
  if (!enabled()) return;
  ensure_directory(dir_);
  write_json_atomic(path(stage, run_id, key), value);
}

}  // namespace wavetank::report
