// The one string escaper behind the JSON and YAML writers: what each syntax does with quotes,
// control bytes and UTF-8.
#include <gtest/gtest.h>

#include "core/quoted_text.hpp"

namespace needlesteer {
namespace {

TEST(QuotedText, Json) {
  EXPECT_EQ(json_quote(""), "\"\"");
  EXPECT_EQ(json_quote("a\"b\\c\nd\re\tf"), "\"a\\\"b\\\\c\\nd\\re\\tf\"");
  EXPECT_EQ(json_quote("\b\f\x01\x1f"), "\"\\b\\f\\u0001\\u001f\"");
  EXPECT_EQ(json_quote("é \x7f"), "\"é \x7f\"");  // UTF-8 and DEL pass through
}

TEST(QuotedText, Yaml) {
  EXPECT_EQ(quoted("a\"b\\c\nd\re\tf", QuoteSyntax::kYaml), "\"a\\\"b\\\\c\\nd\\re\\tf\"");
  EXPECT_EQ(quoted("\b\f\x01\x1f", QuoteSyntax::kYaml), "\"\\x08\\x0c\\x01\\x1f\"");
  EXPECT_EQ(quoted("é", QuoteSyntax::kYaml), "\"é\"");
}

}  // namespace
}  // namespace needlesteer
