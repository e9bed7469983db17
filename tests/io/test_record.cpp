// Field-table records: exact round trips (every double's bits, nan, inf, strings with quotes
// and newlines, nested records, vectors of vectors), strict reading (a renamed, missing,
// reordered or extra field is refused naming the line), and the done-manifest.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/record.h"
#include "support/test_files.h"

using namespace scarp;

namespace {

struct Inner {
  double a = 0;
  std::vector<double> v;
};
struct Outer {
  bool flag = false;
  int small = 0;
  long big = 0;
  std::size_t count = 0;
  std::uint64_t hash = 0;
  double x = 0;
  std::string s;
  Inner inner;
  std::vector<Inner> list;
  std::vector<std::vector<Inner>> nested;
  std::vector<std::string> names;
};

}  // namespace

template <>
struct scarp::record::Fields<Inner> {
  static constexpr const char* name = "inner";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("a", r.a);
    f("v", r.v);
  }
};
template <>
struct scarp::record::Fields<Outer> {
  static constexpr const char* name = "outer";
  static constexpr int version = 3;
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("flag", r.flag);
    f("small", r.small);
    f("big", r.big);
    f("count", r.count);
    f("hash", r.hash);
    f("x", r.x);
    f("s", r.s);
    f("inner", r.inner);
    f("list", r.list);
    f("nested", r.nested);
    f("names", r.names);
  }
};

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

Outer sample() {
  Outer o;
  o.flag = true;
  o.small = -7;
  o.big = -1234567890123L;
  o.count = 42;
  o.hash = 0xfedcba9876543210ULL;
  o.x = 0.1 + 0.2;  // not a short decimal
  o.s = "a \"quoted\" \\ line\nand another";
  o.inner = {std::nextafter(1.0, 2.0), {1e-300, -0.0, std::numeric_limits<double>::denorm_min()}};
  o.list = {{std::numeric_limits<double>::quiet_NaN(), {}},
            {std::numeric_limits<double>::infinity(), {-std::numeric_limits<double>::infinity()}}};
  o.nested = {{}, {{3.5, {1, 2}}}};
  o.names = {"specimen_1g.scarp", "with space.scarp", ""};
  return o;
}

void expect_same(const Inner& a, const Inner& b) {
  EXPECT_TRUE(same_bits(a.a, b.a) || (std::isnan(a.a) && std::isnan(b.a)));
  ASSERT_EQ(a.v.size(), b.v.size());
  for (std::size_t k = 0; k < a.v.size(); ++k) EXPECT_TRUE(same_bits(a.v[k], b.v[k])) << k;
}

}  // namespace

TEST(Record, RoundTripIsExact) {
  const Outer o = sample();
  const std::string text = record::to_text(o);
  EXPECT_EQ(text.rfind("outer 3\n", 0), 0u);
  const Outer r = record::from_text<Outer>(text, "t");
  EXPECT_EQ(r.flag, o.flag);
  EXPECT_EQ(r.small, o.small);
  EXPECT_EQ(r.big, o.big);
  EXPECT_EQ(r.count, o.count);
  EXPECT_EQ(r.hash, o.hash);
  EXPECT_TRUE(same_bits(r.x, o.x));
  EXPECT_EQ(r.s, o.s);
  expect_same(r.inner, o.inner);
  ASSERT_EQ(r.list.size(), 2u);
  expect_same(r.list[0], o.list[0]);
  expect_same(r.list[1], o.list[1]);
  ASSERT_EQ(r.nested.size(), 2u);
  EXPECT_TRUE(r.nested[0].empty());
  ASSERT_EQ(r.nested[1].size(), 1u);
  expect_same(r.nested[1][0], o.nested[1][0]);
  EXPECT_EQ(r.names, o.names);
  EXPECT_EQ(record::to_text(r), text);  // and writing it again gives the same text
}

TEST(Record, InputMayGoOnAfterTheRecord) {
  std::istringstream in(record::to_text(sample()) + "world state bytes\n");
  (void)record::from_text<Outer>(in, "t");
  std::string rest;
  std::getline(in, rest);
  EXPECT_EQ(rest, "world state bytes");
}

namespace {
std::string error_of(const std::string& text) {
  try {
    (void)record::from_text<Outer>(text, "file.txt");
  } catch (const record::RecordError& e) {
    return e.what();
  }
  return "";
}
std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto at = s.find(a);
  EXPECT_NE(at, std::string::npos) << a;
  if (at != std::string::npos) s.replace(at, a.size(), b);
  return s;
}
}  // namespace

TEST(Record, StrictReadingNamesTheLine) {
  const std::string t = record::to_text(sample());
  // another version, another record
  EXPECT_EQ(error_of(replace(t, "outer 3", "outer 2")),
            "file.txt: line 1: expected 'outer 3', found 'outer 2'");
  // a renamed field (an older table): refused at its line, never read into another member
  EXPECT_EQ(error_of(replace(t, "big = ", "large = ")).rfind("file.txt: line 4: expected 'big = ...'", 0), 0u);
  // a missing field: the next one is found where it was expected
  EXPECT_NE(error_of(replace(t, "count = 42\n", "")).find("expected 'count = ...', found 'hash = "),
            std::string::npos);
  EXPECT_NE(error_of(replace(t, "small = -7", "small = -7x")).find("malformed value of 'small'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "small = -7", "small = 99999999999")).find("malformed value of 'small'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "count = 42", "count = -1")).find("malformed value of 'count'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "flag = true", "flag = 1")).find("malformed value of 'flag'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "v = 3 ", "v = 4 ")).find("malformed values of 'v'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "v = 3 ", "v = 2 ")).find("more values than the size of 'v'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "inner = {", "inner = [")).find("expected '{'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "s = \"a", "s = a")).find("malformed value of 's'"), std::string::npos);
  EXPECT_NE(error_of(t.substr(0, t.rfind('\n', t.size() / 2) + 1)).find("ended early"), std::string::npos);
  EXPECT_NE(error_of(t.substr(0, t.size() / 2)), "");  // cut inside a line
  EXPECT_NE(error_of(replace(t, "\nend\n", "\nextra = 1\nend\n")).find("expected 'end'"), std::string::npos);
  EXPECT_NE(error_of(replace(t, "list = 2", "list = 99999999999999")).find("malformed size of 'list'"), std::string::npos);
}

TEST(Record, DoneManifest) {
  test::TempDir tmp("record_done");
  const std::string path = (tmp.path / "stage.done").string();
  EXPECT_FALSE(record::read_done<Outer>(path, "fault"));
  record::write_done(path, {"fault", "0123abcd"}, sample());
  const auto d = record::read_done<Outer>(path, "fault");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->header.stage, "fault");
  EXPECT_EQ(d->header.fingerprint, "0123abcd");
  EXPECT_EQ(d->result.hash, sample().hash);
  try {
    (void)record::read_done<Outer>(path, "generate");
    FAIL() << "another stage's manifest was read";
  } catch (const record::RecordError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": the done-manifest of a fault stage, not generate");
  }
}
