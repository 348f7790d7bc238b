#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/yaml_fields.hpp"

using wavetank::InputError;
using wavetank::Range;
using wavetank::YamlMap;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(YamlFields, ReadsTypedValuesWithDefaults) {
  auto m = YamlMap::parse("a: 1.5\nb: [1, 2, 3]\nc: {d: yes}\ns: hello\n", "s.yaml");
  EXPECT_DOUBLE_EQ(m.number("a", Range::positive()), 1.5);
  EXPECT_EQ(m.numbers("b").size(), 3u);
  EXPECT_TRUE(m.map("c").boolean_or("d", false));
  EXPECT_EQ(m.text("s"), "hello");
  EXPECT_DOUBLE_EQ(m.number_or("missing", 7.0), 7.0);
  EXPECT_NO_THROW(m.finish());
}

TEST(YamlFields, ErrorsNameFileKeyAndLine) {
  auto m = YamlMap::parse("id: x\nwave:\n  frequency_hz: -1\n  typo_key: 3\n", "run.yaml");
  auto wave = m.map("wave");
  std::string e = error_of([&] { wave.number("frequency_hz", Range::positive()); });
  EXPECT_NE(e.find("run.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("wave.frequency_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("> 0"), std::string::npos) << e;
  e = error_of([&] { wave.finish(); });
  EXPECT_NE(e.find("wave.typo_key"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = error_of([&] { m.number("nothing"); });
  EXPECT_NE(e.find("missing value"), std::string::npos) << e;
}

TEST(YamlFields, RejectsNonNumbersInfinitiesAndBadLists) {
  auto m = YamlMap::parse("a: abc\nb: .inf\nc: [1, 2]\nd: maybe\n", "s.yaml");
  EXPECT_THROW(m.number("a"), InputError);
  EXPECT_THROW(m.number("b"), InputError);
  EXPECT_THROW(m.numbers_or_scalar("c", 3), InputError);
  EXPECT_EQ(m.numbers_or_scalar("c", 2).size(), 2u);
  EXPECT_THROW(m.boolean_or("d", false), InputError);
  EXPECT_THROW(m.choice_or("a", {"x", "y"}, "x"), InputError);
}

TEST(YamlFields, SyntaxErrorAndNonMapTopLevel) {
  EXPECT_NE(error_of([] { YamlMap::parse("a: [1, 2\n", "bad.yaml"); }).find("YAML syntax"),
            std::string::npos);
  EXPECT_NE(error_of([] { YamlMap::parse("- 1\n- 2\n", "list.yaml"); }).find("top level"),
            std::string::npos);
}
