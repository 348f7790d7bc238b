#pragma once
// Shared helpers of the libFuzzer targets: a per-process scratch directory for readers that
// take a path, and the one rule every target enforces: bad input may only end in
// InputError or NumericalError; any other exception escapes and libFuzzer reports it.

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#ifndef WAVETANK_FUZZ_KNOWN_BUGS_FATAL
#define WAVETANK_FUZZ_KNOWN_BUGS_FATAL 1
#endif

namespace wavetank::fuzz {

/// Known bugs (docs/reliability.md, reproducers in tests/fuzz/regressions/ and
/// tests/reliability/): fixed, so by default (WAVETANK_FUZZ_KNOWN_BUGS_FATAL=ON) they crash
/// like any other bug; OFF tolerates them, to fuzz past one while its fix is pending.
inline constexpr bool kKnownBugsFatal = WAVETANK_FUZZ_KNOWN_BUGS_FATAL != 0;

/// The fuzz input as text (may hold NUL bytes and invalid UTF-8 on purpose).
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// A directory under the system temp dir, unique to this process, removed at exit. libFuzzer
/// ends a crashing (and some finishing) run without destructors, so the directories of
/// processes that no longer exist are removed on creation.
class ScratchDir {
 public:
  ScratchDir()
      : path_(std::filesystem::temp_directory_path() /
              (std::string(kPrefix) + std::to_string(::getpid()))) {
    remove_stale();
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

  /// Writes `content` to `name` inside the directory, replacing it; returns the path.
  std::string write(const std::string& name, std::string_view content) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    return p;
  }

 private:
  static constexpr const char* kPrefix = "wavetank-fuzz-";

  static void remove_stale() {
    std::error_code ec;
    const std::string prefix = kPrefix;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::temp_directory_path(), ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string pid = name.substr(prefix.size());
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) {
        std::filesystem::remove_all(entry.path(), ec);
      }
    }
  }

  std::filesystem::path path_;
};

}  // namespace wavetank::fuzz
