// The JSON writer: escaping, number round trip, ordering, null for non-finite numbers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>

#include "io/atomic_file.h"
#include "output/json.h"

using namespace scarp;

TEST(Json, Escapes) {
  EXPECT_EQ(json_quote("plain"), "\"plain\"");
  EXPECT_EQ(json_quote("a\"b\\c/d"), "\"a\\\"b\\\\c/d\"");
  EXPECT_EQ(json_quote("\n\r\t\b\f"), "\"\\n\\r\\t\\b\\f\"");
  EXPECT_EQ(json_quote(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(json_quote(std::string("nul\0x", 5)), "\"nul\\u0000x\"");
  EXPECT_EQ(json_quote("σ′v (kPa), 36°"), "\"σ′v (kPa), 36°\"");       // valid UTF-8 kept
  EXPECT_EQ(json_quote("bad\xff\xc3"), "\"bad\\ufffd\\ufffd\"");       // invalid bytes replaced
  EXPECT_EQ(json_quote("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");  // a UTF-16 surrogate
}

TEST(Json, NumbersRoundTrip) {
  std::mt19937_64 rng(11);
  std::vector<double> values = {0.0,
                                -0.0,
                                0.1,
                                1.0 / 3.0,
                                0.167,
                                1e-300,
                                5e-324,
                                2.2250738585072014e-308,
                                std::numeric_limits<double>::max(),
                                -1.7976931348623157e308,
                                0.5e7,
                                28759.0,
                                1e21,
                                123456789012345680.0};
  for (int k = 0; k < 20000; ++k) {
    const double d = std::bit_cast<double>(rng());
    if (std::isfinite(d)) values.push_back(d);
  }
  for (double v : values) {
    const std::string s = json_number(v);
    double back = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), back);
    ASSERT_EQ(r.ec, std::errc()) << s;
    ASSERT_EQ(r.ptr, s.data() + s.size()) << s;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(v)) << s;
    // JSON grammar: no leading '+', no "inf"/"nan", no leading zeros like "01"
    ASSERT_NE(s[0], '+');
    ASSERT_EQ(s.find_first_of("in"), std::string::npos) << s;
  }
  EXPECT_EQ(json_number(std::nan("")), "null");
  EXPECT_EQ(json_number(INFINITY), "null");
  EXPECT_EQ(json_number(-INFINITY), "null");
  EXPECT_EQ(Json(std::nan("")).dump(), "null");
}

TEST(Json, OrderedObjectsArraysAndTypes) {
  Json s = Json::object();
  s.set("zeta", 1).set("alpha", 2.5).set("name", "40gRtest21").set("ok", true).set("none", nullptr);
  s["nested"]["deep"] = Json::array({1, "two", 3.0});
  s.set("zeta", -7);  // replaced in place, order kept
  const std::vector<double> g = {1, 10, 20};
  s.set("g", Json::array(g));
  s.set("big", std::numeric_limits<std::int64_t>::max());
  s.set("small", std::numeric_limits<std::int64_t>::min());
  s.set("huge_unsigned", std::numeric_limits<std::uint64_t>::max());
  s.set("nan", std::nan(""));
  EXPECT_EQ(s.dump(0),
            "{\"zeta\":-7,\"alpha\":2.5,\"name\":\"40gRtest21\",\"ok\":true,\"none\":null,"
            "\"nested\":{\"deep\":[1,\"two\",3]},\"g\":[1,10,20],\"big\":9223372036854775807,"
            "\"small\":-9223372036854775808,\"huge_unsigned\":18446744073709551616,\"nan\":null}");
  EXPECT_EQ(s.size(), 11u);

  Json arr;
  arr.push(Json::object({{"a", 1}})).push(Json::array());
  EXPECT_EQ(arr.dump(2), "[\n  {\n    \"a\": 1\n  },\n  []\n]");
  EXPECT_EQ(Json::object().dump(), "{}");
  Json flat = Json::array({1, 2, 3});
  EXPECT_EQ(flat.dump(2), "[1, 2, 3]");
  EXPECT_THROW(flat.set("x", 1), std::logic_error);
  EXPECT_THROW(s.push(1), std::logic_error);
}

TEST(Json, PrettyAndFile) {
  Json s = Json::object({{"stage", "consolidate"}, {"settlement_mm", Json::array({0.167, 0.281})}});
  EXPECT_EQ(s.dump(2), "{\n  \"stage\": \"consolidate\",\n  \"settlement_mm\": [0.167, 0.281]\n}");
  const auto path = std::filesystem::temp_directory_path() /
                    ("scarp_json_" + std::to_string(::getpid()) + ".json");
  write_json(path.string(), s);
  EXPECT_EQ(read_file(path.string()), s.dump(2) + "\n");
  std::filesystem::remove(path);
}
