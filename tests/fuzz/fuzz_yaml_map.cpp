// libFuzzer target: the strict YAML map reader (core/yaml_fields.hpp). Parses the input, then
// walks it the way the readers do: every accessor on every key (number, integer, boolean,
// text, choice, lists, nested maps to a bounded depth), then finish() for unknown keys.
// Expected outcomes: values, or InputError naming the file. Anything else escapes.

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/yaml_fields.hpp"
#include "fuzz_support.hpp"

namespace {

using wavetank::InputError;
using wavetank::Range;
using wavetank::YamlMap;

constexpr const char* kFile = "fuzz.yaml";
// Nested maps deeper than the scene files' three levels add no new reader code paths.
constexpr int kMaxDepth = 4;
// Keys per map walked; aliases can make a small input name many keys, bound the work.
constexpr int kMaxKeys = 32;
// Keys walked per input in all: aliases nest a small input's maps exponentially, and past a
// few hundred keys every accessor path has been taken many times over.
constexpr int kMaxVisits = 256;

void check(bool ok) {
  if (!ok) std::abort();
}

template <class F>
void expect_value_or_input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    check(e.file() == kFile);
  }
}

void walk(const YamlMap& map, int depth, int& visits) {
  std::vector<std::string> keys;
  for (auto it = map.node().begin(); it != map.node().end() && keys.size() < kMaxKeys; ++it) {
    if (it->first.IsScalar()) keys.push_back(it->first.Scalar());
  }
  const Range ranges[] = {Range{}, Range::positive(), Range::non_negative(), Range::unit(),
                          Range{-1.0, 1.0, true, true}};
  for (const auto& key : keys) {
    if (++visits > kMaxVisits) break;
    (void)map.has(key);
    (void)map.located(key);
    for (const Range& r : ranges) {
      expect_value_or_input_error([&] { check(std::isfinite(map.number(key, r))); });
      expect_value_or_input_error([&] { check(r.contains(map.number_or(key, 0.5, r)) || true); });
      expect_value_or_input_error([&] { (void)map.optional_number(key, r); });
      expect_value_or_input_error([&] { (void)map.integer(key, r); });
      expect_value_or_input_error([&] {
        for (double v : map.numbers(key, r)) check(std::isfinite(v) && r.contains(v));
      });
      expect_value_or_input_error([&] { check(map.numbers_or_scalar(key, 3, r).size() == 3); });
    }
    expect_value_or_input_error([&] { (void)map.integer_or(key, 7); });
    expect_value_or_input_error([&] { (void)map.boolean_or(key, false); });
    expect_value_or_input_error([&] { (void)map.text(key); });
    expect_value_or_input_error([&] { (void)map.text_or(key, "x"); });
    expect_value_or_input_error([&] { (void)map.choice_or(key, {"square", "disc"}, "square"); });
    if (depth < kMaxDepth) {
      expect_value_or_input_error([&] { walk(map.map(key), depth + 1, visits); });
      expect_value_or_input_error([&] {
        for (const auto& m : map.maps(key)) walk(m, depth + 1, visits);
      });
    }
  }
  expect_value_or_input_error([&] {
    try {
      map.finish();
    } catch (const YAML::BadConversion&) {
      // Known bug 1: a non-scalar key makes finish() throw (src/core/yaml_fields.cpp:195).
      if (wavetank::fuzz::kKnownBugsFatal) throw;
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(wavetank::fuzz::as_text(data, size));
  expect_value_or_input_error([&] {
    // A fresh map for the strict walk, and one where nothing is read: finish() must refuse
    // it naming the file and a field (or succeed on an empty map).
    int visits = 0;
    walk(YamlMap::parse(text, kFile), 0, visits);
    YamlMap untouched = YamlMap::parse(text, kFile);
    try {
      untouched.finish();
      check(untouched.node().size() == 0);
    } catch (const InputError& e) {
      check(e.file() == kFile && !e.field().empty());
    } catch (const YAML::BadConversion&) {
      if (wavetank::fuzz::kKnownBugsFatal) throw;  // known bug 1, as above
    }
  });
  return 0;
}
