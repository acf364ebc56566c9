// The model header's JSON: the writer's output, and the strict checker that guards the
// provenance (anything it lets through must load in Python's json module).
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "nn/json_writer.hpp"

namespace needlesteer::nn {
namespace {

TEST(NnJsonWriter, WritesCompactJson) {
  JsonWriter w;
  w.begin_object().key("a").integer(-3).key("b").begin_array().string("x").boolean(true).number(0.5).end_array();
  w.key("c").begin_object().end_object().key("d").raw("{\"k\": [1, 2]}").key("e").begin_array().end_array();
  w.end_object();
  EXPECT_EQ(w.str(), R"({"a":-3,"b":["x",true,0.5],"c":{},"d":{"k": [1, 2]},"e":[]})");
}

TEST(NnJsonWriter, EscapesStrings) {
  EXPECT_EQ(json_quote("a\"b\\c\nd\te\x01 é"), "\"a\\\"b\\\\c\\nd\\te\\u0001 é\"");
}

TEST(NnJsonWriter, NumbersReadBackExactly) {
  for (const double v : {0.1, 1.0 / 3.0, -2.5e-300, 6.02214076e23, std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::denorm_min()}) {
    JsonWriter w;
    w.begin_array().number(v).end_array();
    const std::string s = w.str().substr(1, w.str().size() - 2);
    double back = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(back, v) << s;
    EXPECT_NO_THROW(json_object_members("{\"v\":" + s + "}")) << s;
  }
  JsonWriter w;
  w.begin_array();
  EXPECT_THROW(w.number(std::nan("")), InvariantError);
}

TEST(NnJsonWriter, RefusesMisuse) {
  JsonWriter w;
  w.begin_object();
  EXPECT_THROW(w.integer(1), InvariantError);  // a value without a key
  EXPECT_THROW(w.str(), InvariantError);       // not closed
  EXPECT_THROW(w.end_array(), InvariantError);
}

TEST(NnJsonCheck, GivesTheMembersVerbatim) {
  const auto m = json_object_members(" {\"a\" : [1, {\"b\": null}] ,\"p\":{\"x\":\"}\"},\"e\\\"q\":-0.5e+3}\n");
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].first, "a");
  EXPECT_EQ(m[0].second, "[1, {\"b\": null}]");
  EXPECT_EQ(m[1].first, "p");
  EXPECT_EQ(m[1].second, "{\"x\":\"}\"}");
  EXPECT_EQ(m[2].first, "e\\\"q");
  EXPECT_EQ(m[2].second, "-0.5e+3");
  EXPECT_TRUE(json_object_members("{}").empty());
}

TEST(NnJsonCheck, RefusesWhatIsNotJson) {
  for (const char* bad : {"", "[]", "{", "{\"a\":1,}", "{'a':1}", "{a:1}", "{\"a\":01}", "{\"a\":1.}",
                          "{\"a\":.5}", "{\"a\":NaN}", "{\"a\":True}", "{\"a\":\"x}", "{\"a\":\"\\x\"}",
                          "{\"a\":\"\\u12g4\"}", "{\"a\":\"tab\there\"}", "{\"a\":1} {}", "{\"a\" 1}",
                          "{\"a\":[1 2]}", "{\"a\":-}", "{\"a\":1e}"}) {
    EXPECT_THROW(json_object_members(bad), JsonSyntaxError) << bad;
  }
  EXPECT_THROW(json_object_members("{\"a\":" + std::string(1000, '[') + std::string(1000, ']') + "}"),
               JsonSyntaxError);  // too deep, refused without exhausting the stack
}

TEST(NnJsonCheck, SaysWhere) {
  try {
    json_object_members("{\"a\":1,}");
    FAIL();
  } catch (const JsonSyntaxError& e) {
    EXPECT_EQ(e.offset(), 7u);
  }
}

}  // namespace
}  // namespace needlesteer::nn
