// End-to-end: a study whose fcn variant names a bad model file is refused with exit 3 by
// `validate` and `study`, naming the file and what is wrong, and nothing is written.
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <fstream>

#include "cli/exit_codes.hpp"
#include "cli_run.hpp"

namespace needlesteer::cli {
namespace {

using testing::cat;
using testing::CliScratch;
using testing::run_cli;

TEST(CliLearned, BadModelFilesAreInputErrorsAndNothingRuns) {
  CliScratch dir("learned");
  { std::ofstream(dir / "text.nsmodel") << "this is not a model\n"; }
  {
    std::ofstream f(dir / "short.nsmodel", std::ios::binary);
    f.write("NSMODEL\0\1\0\0\0\xff\0\0\0{", 17);  // the header says 255 bytes, 1 follows
  }
  struct Case {
    const char* file;
    const char* says;
  };
  for (const Case& k : {Case{"none.nsmodel", "none.nsmodel"}, Case{"text.nsmodel", "text.nsmodel"},
                        Case{"short.nsmodel", "short.nsmodel"}}) {
    const std::string set = cat({" --set controller.kind=fcn --set controller.model='", (dir / k.file).string(), "'"});
    const std::string study = cat({"'", NEEDLESTEER_SOURCE_DIR, "/studies/smoke.yaml'"});
    const auto v = run_cli(cat({"validate ", study, set}), dir.path());
    EXPECT_EQ(v.code, exit_code::kBadInput) << k.file << ": " << v.err;
    EXPECT_NE(v.err.find(k.says), std::string::npos) << v.err;
    const auto s = run_cli(cat({"study ", study, set, " --db '", (dir / "x.sqlite").string(), "'"}), dir.path());
    EXPECT_EQ(s.code, exit_code::kBadInput) << k.file << ": " << s.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.sqlite")) << k.file;
  }
}

}  // namespace
}  // namespace needlesteer::cli
