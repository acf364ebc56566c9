// Input files must be UTF-8: a study's strings go into the database's TEXT columns.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <functional>
#include <string>

#include "core/error.hpp"
#include "io/file.hpp"
#include "io/yaml_file.hpp"
#include "study/overrides.hpp"

namespace needlesteer::study {
namespace {

constexpr auto npos = std::string_view::npos;

TEST(YamlFile, Utf8ValidationFollowsTheStandard) {
  EXPECT_EQ(first_invalid_utf8(""), npos);
  EXPECT_EQ(first_invalid_utf8("plain ascii: 8 kPa"), npos);
  EXPECT_EQ(first_invalid_utf8("\xC3\xA9t\xC3\xA9, 20 \xC2\xB0, \xE2\x82\xAC, \xF0\x9F\x98\x80"), npos);  // é ° € 😀
  EXPECT_EQ(first_invalid_utf8("ab\xE9"
                               "cd"),
            2u);                                           // Latin-1 é
  EXPECT_EQ(first_invalid_utf8("\x80"), 0u);               // a lone continuation byte
  EXPECT_EQ(first_invalid_utf8("x\xC0\xAF"), 1u);          // overlong '/'
  EXPECT_EQ(first_invalid_utf8("x\xE0\x80\xAF"), 1u);      // overlong, 3 bytes
  EXPECT_EQ(first_invalid_utf8("x\xED\xA0\x80"), 1u);      // a UTF-16 surrogate
  EXPECT_EQ(first_invalid_utf8("x\xF4\x90\x80\x80"), 1u);  // above U+10FFFF
  EXPECT_EQ(first_invalid_utf8("x\xF5\x80\x80\x80"), 1u);
  EXPECT_EQ(first_invalid_utf8("x\xE2\x82"), 1u);               // cut short
  EXPECT_EQ(first_invalid_utf8("x\xE2(\xAC"), 1u);              // a bad continuation
  EXPECT_EQ(first_invalid_utf8(std::string("a\0b", 3)), npos);  // NUL is UTF-8 (YAML refuses it)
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

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// Found by the input fuzzer: a --set value that is not UTF-8 went into the study's text (and the
// database); a device or a directory named as the study file was read until memory ran out, or
// as an empty file.
TEST(YamlFile, SetItemsMustBeUtf8TooAndTheMessageShowsWhere) {
  const std::string m = input_error([] {
    parse_set_item(
        "study.description=ab\xFF\xFE"
        "cd \xC3\xA9");
  });
  EXPECT_NE(m.find("--set 'study.description=ab??cd \xC3\xA9': not UTF-8 text (byte 0xFF at column 21)"),
            std::string::npos)
      << m;
  EXPECT_EQ(first_invalid_utf8(m), std::string_view::npos);  // the message itself is UTF-8
  EXPECT_NO_THROW(parse_set_item("study.description=caf\xC3\xA9"));
}

TEST(YamlFile, ADeviceOrADirectoryIsNotAnInputFile) {
  EXPECT_NE(input_error([] {
              read_input_file("/dev/zero", "study file");
            }).find("/dev/zero: cannot read the study file: not a regular file"),
            std::string::npos);
  EXPECT_NE(input_error([] {
              read_input_file("/tmp", "training file");
            }).find("/tmp: cannot read the training file: is a directory"),
            std::string::npos);
}

}  // namespace
}  // namespace needlesteer::study
