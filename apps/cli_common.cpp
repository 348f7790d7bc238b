#include "cli_common.hpp"

#include <omp.h>

#include <cstdio>
#include <sstream>

#include "core/output.hpp"

namespace wavetank::app {
namespace {

constexpr std::size_t kMaxInlineArray = 4;  // longer arrays are summarised by their length

std::string scalar_text(const nlohmann::json& v) {
  if (v.is_number_float()) {
    std::ostringstream out;
    out.precision(6);
    out << v.get<double>();
    return out.str();
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

void add_common_options(CLI::App& sub, CommonOptions& o) {
  sub.add_option("--json", o.json_path, "write the result as JSON to FILE (atomically)");
  sub.add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  sub.add_flag("-v,--verbose", o.verbose, "print more detail");
  sub.add_option("--threads", o.threads, "worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
}

void apply_threads(const CommonOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
}

std::string summary_table(const nlohmann::json& result) {
  std::ostringstream out;
  std::size_t width = 0;
  for (auto it = result.begin(); it != result.end(); ++it) width = std::max(width, it.key().size());
  for (auto it = result.begin(); it != result.end(); ++it) {
    if (it.key() == "warnings") continue;  // listed one per line below
    const auto& v = it.value();
    std::string text;
    if (v.is_object()) {
      text = "{" + std::to_string(v.size()) + " keys}";
    } else if (v.is_array()) {
      bool scalars = true;
      for (const auto& e : v) scalars = scalars && !e.is_structured();
      if (v.empty()) {
        text = "[]";
      } else if (scalars && v.size() <= kMaxInlineArray) {
        for (const auto& e : v) text += (text.empty() ? "[" : ", ") + scalar_text(e);
        text += "]";
      } else {
        text = "[" + std::to_string(v.size()) + " values]";
      }
    } else {
      text = scalar_text(v);
    }
    out << "  " << it.key() << std::string(width - it.key().size() + 2, ' ') << text << "\n";
  }
  if (result.contains("warnings") && result["warnings"].is_array()) {
    for (const auto& w : result["warnings"]) out << "  warning: " << scalar_text(w) << "\n";
  }
  return out.str();
}

void emit_result(const CommonOptions& o, const nlohmann::json& result) {
  if (!o.json_path.empty()) write_json_atomic(o.json_path, result);
  if (!o.quiet) std::fputs(summary_table(result).c_str(), stdout);
}

}  // namespace wavetank::app
