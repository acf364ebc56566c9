// The list keys of a typed config (ConfigVisitor::text_list, integer_list): read with the same
// checks and file:line:column messages as the other keys, written as flow lists.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/yaml_file.hpp"
#include "io/yaml_reader.hpp"
#include "io/yaml_writer.hpp"

namespace needlesteer::io {
namespace {

using ::testing::ThrowsMessage;

const std::vector<std::string> kColours{"red", "green", "blue"};

struct Lists {
  std::vector<std::string> files{"a.txt"};
  std::vector<std::string> colours;
  std::vector<int> widths{4, 4};

  void visit_fields(ConfigVisitor& v) {
    v.text_list("files", files, {"file paths", "file path", "list of paths", "files"}, {}, {"input files"});
    v.text_list("colours", colours, {"colours", "colour", "list of choices", ""}, kColours, {"colours"});
    v.integer_list("widths", widths, {"widths", "width", "list of integers", "each >= 1"}, Bounds::at_least(1),
                   {"layer widths"});
  }
};

Lists read(const std::string& text) {
  Lists l;
  apply_yaml(parse_yaml(text, "l.yaml"), {"l.yaml", true}, [&](ConfigVisitor& v) { l.visit_fields(v); });
  return l;
}

TEST(YamlLists, ReadKeepAndWrite) {
  Lists l = read("files: [x, 'y z']\ncolours: [blue, red]\n");
  EXPECT_EQ(l.files, (std::vector<std::string>{"x", "y z"}));
  EXPECT_EQ(l.colours, (std::vector<std::string>{"blue", "red"}));
  EXPECT_EQ(l.widths, (std::vector<int>{4, 4}));  // absent: kept
  EXPECT_EQ(write_yaml([&](ConfigVisitor& v) { l.visit_fields(v); }),
            "files: [x, \"y z\"]\ncolours: [blue, red]\nwidths: [4, 4]\n");
  EXPECT_TRUE(read("files:\nwidths: []\n").files.empty());  // `key:` alone: the empty list
  EXPECT_EQ(config_keys([&](ConfigVisitor& v) { l.visit_fields(v); }),
            (std::vector<std::string>{"files", "colours", "widths"}));
}

TEST(YamlLists, ErrorsNameTheKeyTheItemAndWhere) {
  const auto refused = [](const std::string& text, const std::string& message) {
    EXPECT_THAT([&] { read(text); }, ThrowsMessage<InputError>(message)) << text;
  };
  refused("files: x\n", "l.yaml:1:8: files: got 'x'; expected a list of file paths");
  refused("colours: {a: 1}\n", "l.yaml:1:10: colours: got a mapping; expected a list of colours (red, green, blue)");
  refused("files: [a, '']\n", "l.yaml:1:12: files[1]: got ''; expected a non-empty string");
  refused("files: [a, [b]]\n", "l.yaml:1:12: files[1]: got a list; expected a non-empty string");
  refused("files: [a, a]\n", "l.yaml:1:12: files[1]: 'a' is listed twice");
  refused("colours: [gren]\n",
          "l.yaml:1:11: colours[0]: 'gren' is not a colour; did you mean 'green'? (expected one of: red, green, "
          "blue)");
  refused("widths: 3\n", "l.yaml:1:9: widths: got '3'; expected a list of widths, each an integer >= 1");
  refused("widths: [2, 0]\n", "l.yaml:1:13: widths[1]: got '0'; expected a width, an integer >= 1");
  refused("widths: [2.5]\n", "l.yaml:1:10: widths[0]: got '2.5'; expected a width, an integer >= 1");
  refused("widths: [99999999999]\n", "l.yaml:1:10: widths[0]: got '99999999999'; expected a width, an integer >= 1");
  refused("widhts: [1]\n",
          "l.yaml:1:1: widhts: unknown key; did you mean 'widths'? (expected one of: files, colours, widths)");
}

}  // namespace
}  // namespace needlesteer::io
