#pragma once
// Stage results cached by content hash: a stage's key hashes every input byte (run.yaml, the
// data files it reads, calibration files) and its settings, so an unchanged run is not
// processed again and any change to an input or setting recomputes it.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wavetank::report {

/// 64-bit FNV-1a, incrementally over strings and files.
class ContentHash {
 public:
  ContentHash& add(const std::string& bytes);
  /// Adds a file's bytes (and its name); a missing file adds a marker, so it still differs.
  ContentHash& add_file(const std::string& path);
  std::string hex() const;

 private:
  std::uint64_t state_ = 14695981039346656037ull;
};

class StageCache {
 public:
  /// `dir` empty disables the cache.
  explicit StageCache(std::string dir) : dir_(std::move(dir)) {}
  std::optional<nlohmann::json> load(const std::string& stage, const std::string& run_id,
                                     const std::string& key) const;
  void store(const std::string& stage, const std::string& run_id, const std::string& key,
             const nlohmann::json& value) const;
  bool enabled() const { return !dir_.empty(); }

 private:
  std::string path(const std::string& stage, const std::string& run_id,
                   const std::string& key) const;
  std::string dir_;
};

}  // namespace wavetank::report
