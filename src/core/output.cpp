#include "core/output.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "core/error.hpp"

namespace wavetank {

namespace {

// Writes straight into an existing device, FIFO or socket (`--json /dev/stdout`, a named
// pipe, /dev/full): renaming a temporary over it would replace the node itself.
void write_into_special(const std::string& path, const std::string& content) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path, "", std::string("cannot write output: ") + std::strerror(errno));
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  ok = (std::fflush(f) == 0) && ok;
  const int saved_errno = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    throw InputError(path, "", std::string("cannot write output: ") + std::strerror(saved_errno));
  }
}

// A writer killed between creating its temporary and the rename (SIGKILL, power loss) leaves
// `<name>.tmp<pid>-<n>` beside the target. The next successful write of the same target
// removes those whose writer process no longer exists; a live concurrent writer's is kept.
void remove_dead_writers_temporaries(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  const std::string prefix = target.filename().string() + ".tmp";
  std::error_code ec;
  fs::directory_iterator it(target.parent_path().empty() ? fs::path(".") : target.parent_path(),
                            ec);
  if (ec) return;
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos) continue;
    long pid = 0;
    const char* first = name.data() + prefix.size();
    auto [ptr, perr] = std::from_chars(first, name.data() + dash, pid);
    if (perr != std::errc() || ptr != name.data() + dash || pid <= 0) continue;
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_ec;
    fs::remove(entry.path(), remove_ec);  // best effort: the target itself is already whole
  }
}

}  // namespace

void write_text_atomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  fs::path target(path);
  std::error_code status_ec;
  const fs::file_status status = fs::status(target, status_ec);
  if (!status_ec && fs::exists(status) && !fs::is_regular_file(status) &&
      !fs::is_directory(status)) {
    write_into_special(path, content);
    return;
  }
  fs::path dir = target.parent_path();
  std::error_code dir_ec;
  if (!dir.empty() && !fs::is_directory(dir, dir_ec)) {
    throw InputError(path, "", "output directory '" + dir.string() + "' does not exist");
  }
  std::random_device rd;
  fs::path temp = target;
  temp += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(rd() & 0xffffff);
  FILE* f = std::fopen(temp.c_str(), "wb");
  if (!f) throw InputError(path, "", std::string("cannot write output: ") + std::strerror(errno));
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  ok = (std::fflush(f) == 0) && ok;
  ok = (::fsync(::fileno(f)) == 0 || errno == EINVAL) && ok;
  int saved_errno = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(temp.c_str());
    throw InputError(path, "", std::string("cannot write output: ") + std::strerror(saved_errno));
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw InputError(path, "", "cannot replace output: " + ec.message());
  }
  remove_dead_writers_temporaries(target);
}

namespace {

// Replaces non-finite numbers by null so the file stays valid JSON (nlohmann writes them as
// null too, but we make it explicit and recursive).
nlohmann::json sanitized(const nlohmann::json& value) {
  if (value.is_number_float()) {
    double v = value.get<double>();
    return std::isfinite(v) ? value : nlohmann::json(nullptr);
  }
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : value) out.push_back(sanitized(item));
    return out;
  }
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = value.begin(); it != value.end(); ++it) out[it.key()] = sanitized(it.value());
    return out;
  }
  return value;
}

}  // namespace

void write_json_atomic(const std::string& path, const nlohmann::json& value) {
  // Text from lab files may not be UTF-8 (a Latin-1 group name): replace such bytes with
  // U+FFFD rather than fail, so the file is always valid JSON.
  write_text_atomic(
      path, sanitized(value).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

double number_or_nan(const nlohmann::json& object, std::string_view key) {
  if (!object.is_object()) return std::nan("");
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : std::nan("");
}

void ensure_directory(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  std::error_code query_ec;
  if (ec || !std::filesystem::is_directory(path, query_ec)) {
    throw InputError(path, "", "cannot create output directory: " + ec.message());
  }
}

std::string resolve_beside(const std::string& file, const std::string& relative) {
  std::filesystem::path rel(relative);
  if (rel.is_absolute()) return relative;
  return (std::filesystem::path(file).parent_path() / rel).lexically_normal().string();
}

}  // namespace wavetank
