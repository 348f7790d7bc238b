#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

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

namespace {

// A record long enough to be parsed in two halves (csv.cpp: >= 1 MB after the header), with
// its truth: values written with 17 digits (they round-trip exactly), each row's file line,
// and the (row, line) breaks a single pass records (first row, rows after skipped lines).
struct LongRecord {
  std::string text;
  std::vector<double> time, value;
  std::vector<std::string> label;
  std::vector<std::size_t> line;
  std::vector<std::pair<std::size_t, std::size_t>> breaks;
};

// `skipped_at`: rows preceded by a comment and a blank line; `repeat_time_at`: a row whose
// time repeats the previous one (not increasing).
LongRecord long_record(std::size_t rows, std::size_t skipped_at, std::size_t repeat_time_at) {
  LongRecord r;
  r.text.reserve(rows * 48);
  r.text = "# long record\ntime_s,value,label\n";
  std::size_t line = 2;
  bool skipped = true;
  unsigned state = 12345;
  char cell[64];
  for (std::size_t i = 0; i < rows; ++i) {
    if (i == skipped_at || i % 7919 == 0) {
      r.text += "# a comment\n\n";
      line += 2;
      skipped = true;
    }
    state = state * 1664525u + 1013904223u;
    const double t = i == repeat_time_at ? r.time.back() : 0.01 * static_cast<double>(i);
    const double v = (static_cast<double>(state) / 4294967296.0 - 0.5) * 1e-3;
    std::snprintf(cell, sizeof cell, "%.17g,%.17g,", t, v);
    r.text += cell;
    r.label.push_back(i % 3 == 0 ? "a" : "bb");
    r.text += r.label.back() + "\n";
    ++line;
    if (skipped) r.breaks.emplace_back(i, line);
    skipped = false;
    r.time.push_back(t);
    r.value.push_back(v);
    r.line.push_back(line);
  }
  return r;
}

CsvOptions long_record_options() {
  CsvOptions o;
  o.text_columns = {"label"};
  o.increasing_column = "time_s";
  o.threads = 2;  // two halves on any machine (0 would ask for two only on two cores)
  return o;
}

constexpr std::size_t kLongRows = 30000;  // about 1.3 MB

// The row whose line starts the second half (csv.cpp splits after the first line break at or
// after the middle of what follows the header).
std::size_t split_row(const LongRecord& r) {
  const std::size_t body = r.text.find('\n', r.text.find("time_s")) + 1;
  const std::size_t split = r.text.find('\n', body + (r.text.size() - body) / 2) + 1;
  const auto lines_before = static_cast<std::size_t>(
      std::count(r.text.begin(), r.text.begin() + std::ptrdiff_t(split), '\n'));
  return static_cast<std::size_t>(std::upper_bound(r.line.begin(), r.line.end(), lines_before) -
                                  r.line.begin());
}

}  // namespace

// Skipped lines just before, at and after the split point (mid-file) and elsewhere: the
// two-half parse gives exactly the one pass's table, breaks and row -> line numbers.
TEST(Csv, LongRecordParsedInHalvesIsTheOnePassTable) {
  const std::size_t mid = split_row(long_record(kLongRows, kLongRows, kLongRows));
  for (std::size_t at = mid - 2; at <= mid + 2; ++at) {
    const LongRecord r = long_record(kLongRows, at, kLongRows);
    ASSERT_GE(r.text.size(), std::size_t(1) << 20);
    const auto t = parse_csv(r.text, "t.csv", long_record_options());
    ASSERT_EQ(t.rows(), kLongRows);
    EXPECT_EQ(t.column("time_s"), r.time);
    EXPECT_EQ(t.column("value"), r.value);
    EXPECT_EQ(t.text_column("label"), r.label);
    EXPECT_EQ(t.line_breaks, r.breaks) << "skipped lines before row " << at;
    for (std::size_t i = 0; i < kLongRows; i += 997) ASSERT_EQ(t.line_of_row(i), r.line[i]);
    for (std::size_t i = kLongRows / 2 - 40; i < kLongRows / 2 + 40; ++i)
      ASSERT_EQ(t.line_of_row(i), r.line[i]) << i;
  }
}

// The caller's thread count is obeyed (`--threads 1` parses on the calling thread alone, no
// thread started; 2 in two halves, a thread started) and does not change the table: the
// columns are the same bit for bit, and so are the text, the breaks and the row count.
TEST(Csv, LongRecordThreadCountIsObeyedAndLeavesTheTableBitwise) {
  const LongRecord r =
      long_record(kLongRows, split_row(long_record(kLongRows, kLongRows, kLongRows)), kLongRows);
  CsvOptions one = long_record_options(), two = long_record_options();
  one.threads = 1;
  two.threads = 2;
  const std::size_t before = wavetank::threads_started();
  const auto t1 = parse_csv(r.text, "t.csv", one);
  EXPECT_EQ(wavetank::threads_started(), before) << "a thread was started at --threads 1";
  const auto t2 = parse_csv(r.text, "t.csv", two);
  EXPECT_GT(wavetank::threads_started(), before) << "no thread was started at 2 threads";
  EXPECT_EQ(t1.column("time_s"), r.time);  // the one-thread table is the truth
  EXPECT_EQ(t1.column("value"), r.value);
  ASSERT_EQ(t1.rows(), t2.rows());
  ASSERT_EQ(t1.numeric.size(), t2.numeric.size());
  for (std::size_t c = 0; c < t1.numeric.size(); ++c) {
    ASSERT_EQ(t1.numeric[c].size(), t2.numeric[c].size()) << c;
    if (t1.numeric[c].empty()) continue;  // the text column
    EXPECT_EQ(std::memcmp(t1.numeric[c].data(), t2.numeric[c].data(),
                          t1.numeric[c].size() * sizeof(double)),
              0)
        << "column " << c;
  }
  EXPECT_EQ(t1.text, t2.text);
  EXPECT_EQ(t1.line_breaks, t2.line_breaks);
  EXPECT_EQ(t1.line_breaks, r.breaks);
}

// Errors anywhere (also in the second half, and where the time stops increasing across the
// split) name the line a single pass would.
TEST(Csv, LongRecordErrorsNameTheExactLine) {
  const std::size_t mid = split_row(long_record(kLongRows, kLongRows, kLongRows));
  for (std::size_t at : {mid - 1, mid, mid + 1, kLongRows - 10}) {
    const LongRecord r = long_record(kLongRows, kLongRows, at);
    expect_error(
        r.text, long_record_options(),
        {("line " + std::to_string(r.line[at]) + ", column 'time_s'").c_str(), "not increasing"});
  }
  LongRecord r = long_record(kLongRows, kLongRows, kLongRows);
  const std::size_t bad = kLongRows * 3 / 4;
  // Breaks the value cell of row `bad`: its line is found by its unique time text.
  char time_text[64];
  std::snprintf(time_text, sizeof time_text, "\n%.17g,", r.time[bad]);
  const std::size_t at = r.text.find(time_text);
  ASSERT_NE(at, std::string::npos);
  r.text.insert(at + std::strlen(time_text), "x");
  expect_error(
      r.text, long_record_options(),
      {("line " + std::to_string(r.line[bad]) + ", column 'value'").c_str(), "is not a number"});
}

// A NUL byte anywhere is the first complaint, before any cell's or the header's (the two
// halves look for it while counting lines); a text column and short rows keep their errors.
TEST(Csv, LongRecordNulByteIsBinaryInEitherHalf) {
  const LongRecord r = long_record(kLongRows, kLongRows, kLongRows);
  for (const double at : {0.1, 0.5, 0.9, 1.0}) {
    std::string text = r.text;
    text[std::min(text.size() - 1, std::size_t(at * double(text.size())))] = '\0';
    expect_error(text, long_record_options(), {"binary"});
  }
  std::string bad_header = r.text;
  bad_header.replace(bad_header.find("label"), 5, "value");  // duplicate column name
  expect_error(bad_header, long_record_options(), {"duplicate column"});
  bad_header[bad_header.size() * 3 / 4] = '\0';
  expect_error(bad_header, long_record_options(), {"binary"});
}

// Buffers of 1 MB and more are sized to whole 2 MB pages less the C library's 32 bytes (so it
// maps them on a huge-page boundary); smaller ones as asked.
TEST(Csv, HugePageCapacity) {
  using wavetank::huge_page_capacity;
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  EXPECT_EQ(huge_page_capacity(1000, 8), 1000u);
  EXPECT_EQ(huge_page_capacity((std::size_t(1) << 17) - 1, 8), (std::size_t(1) << 17) - 1);
  EXPECT_EQ(huge_page_capacity(360000, 8), (2 * kHuge - 32) / 8);
  EXPECT_EQ(huge_page_capacity(262140, 8), (kHuge - 32) / 8);
  EXPECT_EQ(huge_page_capacity(262141, 8), (2 * kHuge - 32) / 8);
  EXPECT_EQ(huge_page_capacity(180000, 16), (2 * kHuge - 32) / 16);
  EXPECT_EQ(huge_page_capacity(std::size_t(-1) / 4, 8), std::size_t(-1) / 4);  // no overflow
  std::vector<double> v;
  wavetank::reserve_mapped(v, 360000);
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.capacity(), huge_page_capacity(360000, 8));
  v.assign(360000, 1.5);  // the mapped pages hold what is written
  EXPECT_EQ(std::count(v.begin(), v.end(), 1.5), 360000);
}

namespace {

// parse_double against std::from_chars on one text: the same end, error and (when parsed)
// the same bits.
void expect_same_as_from_chars(const std::string& text) {
  double ours = -1.0, theirs = -1.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto a = wavetank::parse_double(first, last, ours);
  const auto b = std::from_chars(first, last, theirs);
  ASSERT_EQ(a.ptr - first, b.ptr - first) << "'" << text << "'";
  ASSERT_EQ(int(a.ec), int(b.ec)) << "'" << text << "'";
  if (b.ec == std::errc()) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, &ours, sizeof x);
    std::memcpy(&y, &theirs, sizeof y);
    ASSERT_EQ(x, y) << "'" << text << "': " << ours << " vs " << theirs;
  }
}

}  // namespace

// The fast path's edges (bytes next to the digits in eight-digit steps as well): the largest exact
// integer and power of ten, one past each, signed zeros, forms it leaves to from_chars (no integer
// digit, bare point, missing or long exponent, 20 digits, nan/inf), range errors, and the end at a
// comma or a second point.
TEST(Csv, ParseDoubleEdgesMatchFromChars) {
  for (const char* text : {"0",
                           "-0",
                           "0.0",
                           "-0.000",
                           "1",
                           "-1",
                           "9007199254740992",
                           "9007199254740993",
                           "9007199254740993e-5",
                           "1e22",
                           "1e23",
                           "1e-22",
                           "1e-23",
                           "4.5e22",
                           "9999999999999999999",
                           "99999999999999999999",
                           "12345678901234567890e-10",
                           "0000000000000000000001",
                           "0.00000000000000000001",
                           "1.7976931348623157e308",
                           "4.9e-324",
                           "2.2250738585072014e-308",
                           "1e400",
                           "-1e400",
                           "1e-400",
                           "1E5",
                           "1e+5",
                           "1e-5",
                           "1e0005",
                           "1e00005",
                           "1e",
                           "1e+",
                           "1e-",
                           "1ex",
                           "1.",
                           "1.e3",
                           ".5",
                           "-.5",
                           "-",
                           "",
                           "+1",
                           "nan",
                           "-nan",
                           "inf",
                           "-inf",
                           "infinity",
                           "0x10",
                           "12,3",
                           "1.2.3",
                           "3599.99",
                           "1.20229555",
                           "-2e-3",
                           "0.01",
                           "1.23456789e-05",
                           "8.5e+02",
                           "7e-22",
                           "7e22",
                           " 1",
                           "1 "}) {
    expect_same_as_from_chars(text);
  }
}

// One million numbers of the forms transducer records and their writers use (to_chars general
// at 6 to 17 digits of volts, pascals, metres and times; fixed decimals; random digit strings
// with a point and an exponent anywhere, which reach the rounding ties the fast path must not
// get wrong): bit for bit what from_chars gives.
TEST(Csv, ParseDoubleMatchesFromCharsOnAMillionNumbers) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> digits_of(1, 22), precision_of(6, 17), exponent_of(-30, 30);
  char buf[64];
  for (int i = 0; i < 1000000; ++i) {
    std::string text;
    switch (i % 4) {
      case 0: {  // a sensor value of any magnitude and sign, general format
        const double v = (unit(rng) - 0.3) * std::pow(10.0, exponent_of(rng) / 3.0);
        text.assign(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general,
                                       precision_of(rng))
                             .ptr);
        break;
      }
      case 1: {  // a time stamp at 100 Hz to 1 kHz
        const double t = double(i / 4) / (i % 8 == 1 ? 100.0 : 1000.0);
        text.assign(buf, std::to_chars(buf, buf + sizeof buf, t, std::chars_format::general,
                                       precision_of(rng))
                             .ptr);
        break;
      }
      case 2: {  // shortest round trip
        const double v = (unit(rng) - 0.5) * std::pow(10.0, exponent_of(rng) / 2.0);
        text.assign(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
        break;
      }
      default: {  // random digits, a point anywhere, maybe an exponent
        const int n = digits_of(rng);
        for (int d = 0; d < n; ++d) text += char('0' + rng() % 10);
        if (rng() % 4 != 0) text.insert(rng() % (text.size() + 1), ".");
        if (text.front() == '.') text.insert(0, "0");
        if (text.back() == '.') text += '5';
        if (rng() % 2) text += "e" + std::to_string(exponent_of(rng));
        if (rng() % 2) text.insert(0, "-");
      }
    }
    expect_same_as_from_chars(text);
    if (HasFatalFailure()) return;
  }
}
