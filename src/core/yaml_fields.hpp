#pragma once
// Strict reading of YAML maps: every key read is checked for type and range, errors name the
// file, the dotted key and the line; keys nobody asked for are an error (call finish()).

#include <yaml-cpp/yaml.h>

#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace wavetank {

/// A closed interval check; `min_exclusive`/`max_exclusive` make the ends open.
struct Range {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::max(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::max(), false, false}; }
  static Range unit() { return {0.0, 1.0, false, false}; }
  bool contains(double v) const;
  std::string describe() const;
};

class YamlMap {
 public:
  /// Loads a YAML file whose top level must be a map; throws InputError on syntax errors.
  static YamlMap load_file(const std::string& path);
  /// Parses YAML text (for tests and embedded scenes); `path` is used in messages only.
  static YamlMap parse(const std::string& text, const std::string& path);

  YamlMap(YAML::Node node, std::string file, std::string prefix);

  bool has(const std::string& key) const;
  double number(const std::string& key, Range range = {}) const;
  double number_or(const std::string& key, double fallback, Range range = {}) const;
  std::optional<double> optional_number(const std::string& key, Range range = {}) const;
  long integer(const std::string& key, Range range = {}) const;
  long integer_or(const std::string& key, long fallback, Range range = {}) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string choice_or(const std::string& key, const std::vector<std::string>& choices,
                        const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key, Range range = {}) const;
  /// A scalar broadcast to `count` entries, or a list of exactly `count` numbers.
  std::vector<double> numbers_or_scalar(const std::string& key, std::size_t count,
                                        Range range = {}) const;
  YamlMap map(const std::string& key) const;
  std::vector<YamlMap> maps(const std::string& key) const;

  /// Throws InputError naming the first key present in the map but never read.
  void finish() const;

  const std::string& file() const { return file_; }
  /// Dotted path of `key` inside this map, e.g. "wave.frequency_hz".
  std::string field(const std::string& key) const;
  /// Field with the line number, for messages: "wave.frequency_hz (line 4)".
  std::string located(const std::string& key) const;
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node get(const std::string& key) const;
  double to_number(const YAML::Node& n, const std::string& key, Range range) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  mutable std::set<std::string> used_;
};

}  // namespace wavetank
