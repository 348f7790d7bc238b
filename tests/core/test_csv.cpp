#include <gtest/gtest.h>

#include <cmath>

#include "core/csv.hpp"
#include "core/error.hpp"

using wavetank::CsvOptions;
using wavetank::InputError;
using wavetank::parse_csv;

namespace {

// Asserts that parsing throws InputError whose message contains every fragment.
void expect_error(const std::string& text, const CsvOptions& options,
                  std::initializer_list<const char*> fragments) {
  try {
    parse_csv(text, "t.csv", options);
    FAIL() << "expected InputError for:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "t.csv");
    for (const char* f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
  }
}

}  // namespace

TEST(Csv, ParsesHeaderCommentsBlankLinesAndCrlf) {
  auto t = parse_csv("# logger v2\ntime_s,ch1\r\n\n0.0,1.5\r\n# mid\n0.01,-2e-3\n", "t.csv");
  ASSERT_EQ(t.header.size(), 2u);
  EXPECT_EQ(t.header[1], "ch1");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.column("ch1")[1], -2e-3);
  EXPECT_EQ(t.line_of_row(0), 4u);
  EXPECT_EQ(t.line_of_row(1), 6u);
}

TEST(Csv, NumbersRoundTripExactly) {
  // from_chars is correctly rounded: the shortest representation reads back bit-exact.
  auto t = parse_csv("x\n0.1\n1.7976931348623157e308\n4.9e-324\n+3\n", "t.csv");
  EXPECT_EQ(t.column("x")[0], 0.1);
  EXPECT_EQ(t.column("x")[1], 1.7976931348623157e308);
  EXPECT_EQ(t.column("x")[2], 4.9e-324);
  EXPECT_EQ(t.column("x")[3], 3.0);
}

TEST(Csv, TextColumns) {
  CsvOptions o;
  o.text_columns = {"group"};
  auto t = parse_csv("group,h\n\"a b\",1\nfriction,2\n", "t.csv", o);
  EXPECT_EQ(t.text_column("group")[0], "a b");
  EXPECT_EQ(t.text_column("group")[1], "friction");
}

TEST(Csv, RejectsBadInputNamingLineAndColumn) {
  CsvOptions none;
  expect_error("", none, {"empty file"});
  expect_error("# only comments\n", none, {"empty file"});
  expect_error("a,b\n1,2\n3\n", none, {"line 3", "1 cells, expected 2"});
  expect_error("a,b\n1,x\n", none, {"line 2", "column 'b'", "not a number"});
  expect_error("a,b\n1,nan\n", none, {"line 2", "NaN"});
  expect_error("a,b\n1,inf\n", none, {"line 2", "infinite"});
  expect_error("a,b\n1,\n", none, {"line 2", "empty cell"});
  expect_error("a,b\n1,1e999\n", none, {"line 2", "out of range"});
  expect_error("a,a\n1,2\n", none, {"duplicate column"});
  expect_error(std::string("a\n1\0\n", 5), none, {"binary"});
  CsvOptions time;
  time.increasing_column = "t";
  expect_error("t,x\n0,1\n1,1\n1,2\n", time, {"line 4", "column 't'", "not increasing"});
  expect_error("x\n1\n", time, {"column 't'", "missing"});
  CsvOptions required;
  required.required_columns = {"thickness_m"};
  expect_error("x\n1\n", required, {"thickness_m", "missing"});
}

TEST(Csv, AllowsNanWhenAsked) {
  CsvOptions o;
  o.allow_nan = true;
  auto t = parse_csv("a,b\n1,\n2,nan\n", "t.csv", o);
  EXPECT_TRUE(std::isnan(t.column("b")[0]));
  EXPECT_TRUE(std::isnan(t.column("b")[1]));
}

TEST(Csv, MissingFileIsInputError) {
  EXPECT_THROW(wavetank::read_csv("/nonexistent/dir/x.csv"), InputError);
  // A directory opens like a file on Linux; its "size" must not be trusted (was bad_alloc).
  EXPECT_THROW(wavetank::read_csv("/tmp"), InputError);
}
