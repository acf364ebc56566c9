// io/json.hpp, the one place JSON becomes text and text becomes JSON: the three layouts, the
// numbers' spelling (the model file's bytes depend on it), and what the parser refuses.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "io/json.hpp"

namespace needlesteer::io {
namespace {

Json sample() {
  return {{"a", -3},
          {"b", {"x", true, 0.5, nullptr}},
          {"c", Json::object()},
          {"d", {{"k", {1, 2}}}},
          {"e", Json::array()},
          {"u", 18446744073709551615ULL}};
}

TEST(NnJson, CompactLayout) {
  EXPECT_EQ(json_text(sample(), JsonLayout::kCompact),
            R"({"a":-3,"b":["x",true,0.5,null],"c":{},"d":{"k":[1,2]},"e":[],"u":18446744073709551615})");
}

TEST(NnJson, SpacedLayout) {  // the separators of Python's json.dumps
  EXPECT_EQ(
      json_text(sample(), JsonLayout::kSpaced),
      R"({"a": -3, "b": ["x", true, 0.5, null], "c": {}, "d": {"k": [1, 2]}, "e": [], "u": 18446744073709551615})");
}

TEST(NnJson, IndentedLayoutBreaksOnlyContainersOfContainers) {
  EXPECT_EQ(json_text(sample(), JsonLayout::kIndented),
            "{\n"
            "  \"a\": -3,\n"
            "  \"b\": [\"x\", true, 0.5, null],\n"
            "  \"c\": {},\n"
            "  \"d\": {\n"
            "    \"k\": [1, 2]\n"
            "  },\n"
            "  \"e\": [],\n"
            "  \"u\": 18446744073709551615\n"
            "}");
  EXPECT_EQ(json_text(Json::array(), JsonLayout::kIndented), "[]");
  EXPECT_EQ(json_text(Json(7), JsonLayout::kIndented), "7");
}

TEST(NnJson, KeepsInsertionOrder) {
  Json j = Json::object();
  j["z"] = 1;
  j["a"] = 2;
  j["m"] = 3;
  EXPECT_EQ(json_text(j, JsonLayout::kCompact), R"({"z":1,"a":2,"m":3})");
}

TEST(NnJson, NumbersAreTheShortestTextThatReadsBackExactly) {
  for (const double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, 1e-5, 123456789012345680.0,
                         std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()}) {
    const std::string s = json_number(v);
    double back = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(back, v) << s;
    EXPECT_EQ(parse_json("[" + s + "]").value[0].get<double>(), v) << s;
    EXPECT_EQ(json_text(Json(v), JsonLayout::kCompact), s);
  }
  // std::to_chars' shortest form (what the shipped models' provenance holds), not printf's
  // %.17g (0.10000000000000001) nor the library's own dump (1.0, 10000000000.0).
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(1.0), "1");
  EXPECT_EQ(Json(1.0).dump(), "1.0");
  EXPECT_EQ(json_number(1e10), "1e+10");
  EXPECT_EQ(Json(1e10).dump(), "10000000000.0");
  EXPECT_EQ(json_number(1e-5), "1e-05");
  EXPECT_EQ(json_number(1e22), "1e+22");
  EXPECT_EQ(json_number(0.27136524108915705), "0.27136524108915705");
  EXPECT_EQ(json_number(-0.0), "0");
  EXPECT_EQ(json_number(std::nan("")), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_text(Json({1.5, std::nan("")}), JsonLayout::kSpaced), "[1.5, null]");
}

TEST(NnJson, EscapesStrings) {
  EXPECT_EQ(json_text(Json("a\"b\\c\nd\te\x01\x1f\b\f\r é/"), JsonLayout::kCompact),
            "\"a\\\"b\\\\c\\nd\\te\\u0001\\u001f\\b\\f\\r é/\"");
  // Bytes that are not UTF-8 become U+FFFD: the text stays JSON that any reader accepts.
  const std::string bad = json_text(Json(std::string("path\xff.db")), JsonLayout::kCompact);
  EXPECT_EQ(bad, "\"path\xef\xbf\xbd.db\"");
  EXPECT_NO_THROW(parse_json(bad));
  EXPECT_EQ(json_text(Json({{"k\"ey", 1}}), JsonLayout::kSpaced), R"({"k\"ey": 1})");
}

TEST(NnJson, ParsesAndGivesTheTopLevelMembersVerbatim) {
  const JsonDocument d = parse_json(
      " {\"a\" : [1, {\"b\": null}] ,\"p\":{\"x\":\"}\"},\"e\\\"q\":-0.5e+3, \"s\" : \"t\\\"\" "
      ",\"n\":12,\"t\":true}\n");
  ASSERT_EQ(d.members.size(), 6u);
  EXPECT_EQ(d.members[0].first, "a");
  EXPECT_EQ(d.members[0].second, "[1, {\"b\": null}]");
  EXPECT_EQ(d.members[1].first, "p");
  EXPECT_EQ(d.members[1].second, "{\"x\":\"}\"}");
  EXPECT_EQ(d.members[2].first, "e\"q");  // the name unescaped
  EXPECT_EQ(d.members[2].second, "-0.5e+3");
  EXPECT_EQ(d.members[3].second, "\"t\\\"\"");
  EXPECT_EQ(d.members[4].second, "12");
  EXPECT_EQ(d.members[5].second, "true");
  EXPECT_EQ(d.value["a"][1]["b"], nullptr);
  EXPECT_EQ(d.value["e\"q"].get<double>(), -500.0);
  EXPECT_TRUE(parse_json("{}").members.empty());
  EXPECT_TRUE(parse_json("[{\"a\": 1}]").members.empty());       // not an object at the top
  EXPECT_EQ(parse_json("{\"n\":5}").members.at(0).second, "5");  // a number at the very end
}

TEST(NnJson, RefusesWhatIsNotJson) {
  for (const char* bad : {"",
                          " ",
                          "{",
                          "{\"a\":1,}",
                          "{'a':1}",
                          "{a:1}",
                          "{\"a\":01}",
                          "{\"a\":1.}",
                          "{\"a\":.5}",
                          "{\"a\":NaN}",
                          "{\"a\":True}",
                          "{\"a\":\"x}",
                          "{\"a\":\"\\x\"}",
                          "{\"a\":\"\\u12g4\"}",
                          "{\"a\":\"tab\there\"}",
                          "{\"a\":1} {}",
                          "{\"a\" 1}",
                          "{\"a\":[1 2]}",
                          "{\"a\":-}",
                          "{\"a\":1e}",
                          "{\"a\":1} // c",
                          "{\"a\":\"\xff\"}"}) {
    EXPECT_THROW(parse_json(bad), JsonSyntaxError) << bad;
  }
}

TEST(NnJson, RefusesDeepNestingBeforeBuildingIt) {
  EXPECT_NO_THROW(parse_json(std::string(256, '[') + std::string(256, ']')));
  try {
    parse_json("{\"a\":" + std::string(100000, '[') + std::string(100000, ']') + "}");
    FAIL();
  } catch (const JsonSyntaxError& e) {
    EXPECT_STREQ(e.what(), "nested deeper than 256");
    EXPECT_EQ(e.offset(), 5u + 256u);
  }
}

TEST(NnJson, RefusesANameTwice) {
  EXPECT_NO_THROW(parse_json(R"({"a": {"x": 1}, "b": {"x": 2}})"));  // one per object is fine
  for (const char* bad : {R"({"a": 1, "a": 2})", R"({"o": {"x": 1, "x": 1}})", R"([{"x": 1, "x": 2}])"}) {
    try {
      parse_json(bad);
      ADD_FAILURE() << bad;
    } catch (const JsonSyntaxError& e) {
      EXPECT_NE(std::string(e.what()).find("is given twice in one object"), std::string::npos) << e.what();
    }
  }
}

TEST(NnJson, SaysWhere) {
  try {
    parse_json("{\"a\":1,}");
    FAIL();
  } catch (const JsonSyntaxError& e) {
    EXPECT_EQ(e.offset(), 8u);
    EXPECT_NE(std::string(e.what()).find("line 1, column 8"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("[json.exception"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace needlesteer::io
