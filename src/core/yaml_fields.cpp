#include "core/yaml_fields.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace wavetank {

bool Range::contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  std::ostringstream out;
  const bool has_min = min > -std::numeric_limits<double>::max();
  const bool has_max = max < std::numeric_limits<double>::max();
  if (has_min && has_max) {
    out << "in " << (min_exclusive ? "(" : "[") << min << ", " << max
        << (max_exclusive ? ")" : "]");
  } else if (has_min) {
    out << (min_exclusive ? "> " : ">= ") << min;
  } else if (has_max) {
    out << (max_exclusive ? "< " : "<= ") << max;
  } else {
    out << "a finite number";
  }
  return out.str();
}

YamlMap YamlMap::load_file(const std::string& path) { return parse(read_file_text(path), path); }

YamlMap YamlMap::parse(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "line " + std::to_string(e.mark.line + 1),
                     "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path, "", "expected a YAML map of keys at the top level");
  return YamlMap(root, path, "");
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string YamlMap::field(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

std::string YamlMap::located(const std::string& key) const {
  YAML::Node n = node_[key];
  if (n && n.Mark().line >= 0)
    return field(key) + " (line " + std::to_string(n.Mark().line + 1) + ")";
  if (node_.Mark().line >= 0 && !prefix_.empty()) {
    return field(key) + " (in the map at line " + std::to_string(node_.Mark().line + 1) + ")";
  }
  return field(key);
}

void YamlMap::fail(const std::string& key, const std::string& problem) const {
  throw InputError(file_, located(key), problem);
}

bool YamlMap::has(const std::string& key) const {
  YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node YamlMap::get(const std::string& key) const {
  used_.insert(key);
  YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) fail(key, "missing value");
  return n;
}

double YamlMap::to_number(const YAML::Node& n, const std::string& key, Range range) const {
  if (!n.IsScalar()) fail(key, "expected a number");
  const std::string& s = n.Scalar();
  double value = 0.0;
  std::string_view text = s;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) {
    fail(key, "'" + s + "' is not a number");
  }
  if (!std::isfinite(value)) fail(key, "'" + s + "' is not finite, expected a finite number");
  if (!range.contains(value)) fail(key, s + " is out of range, expected " + range.describe());
  return value;
}

double YamlMap::number(const std::string& key, Range range) const {
  return to_number(get(key), key, range);
}

double YamlMap::number_or(const std::string& key, double fallback, Range range) const {
  used_.insert(key);
  return has(key) ? number(key, range) : fallback;
}

std::optional<double> YamlMap::optional_number(const std::string& key, Range range) const {
  used_.insert(key);
  if (!has(key)) return std::nullopt;
  return number(key, range);
}

long YamlMap::integer(const std::string& key, Range range) const {
  double v = number(key, range);
  if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail(key, "expected a whole number");
  return static_cast<long>(v);
}

long YamlMap::integer_or(const std::string& key, long fallback, Range range) const {
  used_.insert(key);
  return has(key) ? integer(key, range) : fallback;
}

bool YamlMap::boolean_or(const std::string& key, bool fallback) const {
  used_.insert(key);
  if (!has(key)) return fallback;
  YAML::Node n = get(key);
  bool value = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, value)) fail(key, "expected true or false");
  return value;
}

std::string YamlMap::text(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string YamlMap::text_or(const std::string& key, const std::string& fallback) const {
  used_.insert(key);
  return has(key) ? text(key) : fallback;
}

std::string YamlMap::choice_or(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& fallback) const {
  std::string value = text_or(key, fallback);
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
  fail(key, "'" + value + "' is not one of: " + list);
}

std::vector<double> YamlMap::numbers(const std::string& key, Range range) const {
  YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  std::vector<double> values;
  values.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    values.push_back(to_number(n[i], key + "[" + std::to_string(i) + "]", range));
  }
  return values;
}

std::vector<double> YamlMap::numbers_or_scalar(const std::string& key, std::size_t count,
                                               Range range) const {
  YAML::Node n = get(key);
  if (n.IsScalar()) return std::vector<double>(count, to_number(n, key, range));
  std::vector<double> values = numbers(key, range);
  if (values.size() != count) {
    fail(key, "has " + std::to_string(values.size()) + " values, expected one or " +
                  std::to_string(count));
  }
  return values;
}

YamlMap YamlMap::map(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsMap()) fail(key, "expected a map of keys");
  return YamlMap(n, file_, field(key));
}

std::vector<YamlMap> YamlMap::maps(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list of maps");
  std::vector<YamlMap> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) fail(key + "[" + std::to_string(i) + "]", "expected a map of keys");
    out.emplace_back(n[i], file_, field(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void YamlMap::finish() const {
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {
      const int line = it->first.Mark().line;
      throw InputError(file_,
                       (prefix_.empty() ? std::string("top level") : prefix_) +
                           (line >= 0 ? " (line " + std::to_string(line + 1) + ")" : ""),
                       "a key must be a plain name, not a list or map");
    }
    const std::string key = it->first.Scalar();
    // yaml-cpp keeps duplicates and node[key] returns the first: YAML requires unique keys.
    if (!seen.insert(key).second) {
      const int line = it->first.Mark().line;
      throw InputError(file_,
                       field(key) + (line >= 0 ? " (line " + std::to_string(line + 1) + ")" : ""),
                       "key given twice");
    }
    if (!used_.count(key)) fail(key, "unknown key");
  }
}

}  // namespace wavetank
