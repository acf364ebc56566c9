// Input files must be UTF-8: a study's strings go into the database's TEXT columns.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "study/yaml_file.hpp"

namespace needlesteer {
namespace {

constexpr auto npos = std::string_view::npos;

TEST(YamlFile, Utf8ValidationFollowsTheStandard) {
  EXPECT_EQ(first_invalid_utf8(""), npos);
  EXPECT_EQ(first_invalid_utf8("plain ascii: 8 kPa"), npos);
  EXPECT_EQ(first_invalid_utf8("\xC3\xA9t\xC3\xA9, 20 \xC2\xB0, \xE2\x82\xAC, \xF0\x9F\x98\x80"), npos);  // é ° € 😀
  EXPECT_EQ(first_invalid_utf8("ab\xE9" "cd"), 2u);              // Latin-1 é
  EXPECT_EQ(first_invalid_utf8("\x80"), 0u);                     // a lone continuation byte
  EXPECT_EQ(first_invalid_utf8("x\xC0\xAF"), 1u);                // overlong '/'
  EXPECT_EQ(first_invalid_utf8("x\xE0\x80\xAF"), 1u);            // overlong, 3 bytes
  EXPECT_EQ(first_invalid_utf8("x\xED\xA0\x80"), 1u);            // a UTF-16 surrogate
  EXPECT_EQ(first_invalid_utf8("x\xF4\x90\x80\x80"), 1u);        // above U+10FFFF
  EXPECT_EQ(first_invalid_utf8("x\xF5\x80\x80\x80"), 1u);
  EXPECT_EQ(first_invalid_utf8("x\xE2\x82"), 1u);                // cut short
  EXPECT_EQ(first_invalid_utf8("x\xE2(\xAC"), 1u);               // a bad continuation
  EXPECT_EQ(first_invalid_utf8(std::string("a\0b", 3)), npos);   // NUL is UTF-8 (YAML refuses it)
}

TEST(YamlFile, NotUtf8IsAnErrorAtItsPosition) {
  try {
    parse_yaml("study:\n  description: \"caf\xE9 gel\"\n", "s.yaml");
    FAIL() << "accepted Latin-1 bytes";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.yaml:2:20"), std::string::npos) << m;
    EXPECT_NE(m.find("not UTF-8"), std::string::npos) << m;
    EXPECT_NE(m.find("0xE9"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(parse_yaml("study:\n  description: \"caf\xC3\xA9 gel\"\n", "s.yaml"));
}

}  // namespace
}  // namespace needlesteer
