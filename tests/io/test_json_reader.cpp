// The JSON reader reads back what output/json writes, and refuses malformed text by name.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.h"
#include "io/json_reader.h"
#include "output/json.h"

using namespace scarp;

TEST(JsonReader, ReadsBackTheWriter) {
  Json j = Json::object();
  j.set("stage", "analyze").set("g_level", 80).set("x", 0.1 + 0.2).set("none", nullptr);
  j["distortion_zone"].set("mean_band_width_mm", 12.5).set("ok", true);
  j.set("list", Json::array({1, "two\n\"q\"", Json::array()}));
  j.set("nan", std::nan(""));
  const JsonValue v = parse_json(j.dump(), "mem.json");
  ASSERT_EQ(v.type(), JsonValue::Type::Object);
  EXPECT_EQ(v.get("stage")->string(), "analyze");
  EXPECT_EQ(v.get("g_level")->number(), 80);
  EXPECT_EQ(v.get("x")->number(), 0.1 + 0.2);  // round trip
  EXPECT_TRUE(v.get("none")->is_null());
  EXPECT_TRUE(v.get("nan")->is_null());
  EXPECT_EQ(v.find("distortion_zone.mean_band_width_mm")->number(), 12.5);
  EXPECT_TRUE(v.find("distortion_zone.ok")->boolean());
  EXPECT_EQ(v.find("distortion_zone.missing"), nullptr);
  EXPECT_EQ(v.find("stage.deeper"), nullptr);
  ASSERT_EQ(v.get("list")->items().size(), 3u);
  EXPECT_EQ(v.get("list")->items()[1].string(), "two\n\"q\"");
  EXPECT_EQ(parse_json(" \"\\u00e9\\ud83d\\ude00\" ", "s").string(), "\xc3\xa9\xf0\x9f\x98\x80");
}

TEST(JsonReader, RefusesMalformedText) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\":1,}", "01", "1.", "-", "tru", "\"a", "{} x",
                          "{'a':1}", "[1e999]", "\"\\ud800\"", "nan", "\"\x01\""}) {
    try {
      parse_json(bad, "bad.json");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.json: invalid JSON at byte ", 0), 0u) << e.what();
    }
  }
}
