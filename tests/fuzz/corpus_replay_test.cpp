// Replays the fuzzing regression corpus (tests/fuzz/corpus/: inputs that once crashed, hung or
// escaped the readers, and a few that read fine) through the fuzz target's own function,
// LLVMFuzzerTestOneInput (tests/fuzz/input_fuzz_target.cpp), built with g++ here: a finding that
// comes back aborts this test. The corpus is the one `input_fuzz` (clang, -DNEEDLESTEER_FUZZ=ON)
// reads and extends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

TEST(FuzzCorpus, EveryInputIsReadOrRefusedWithAPositionedInputError) {
  const std::filesystem::path dir = std::filesystem::path(NEEDLESTEER_SOURCE_DIR) / "tests/fuzz/corpus";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u) << "the regression corpus " << dir << " is (nearly) empty";
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // A finding aborts the process (gtest reports the test as crashed, with the file in the log).
    std::fprintf(stderr, "replaying %s (%zu bytes)\n", f.filename().c_str(), bytes.size());
    EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

}  // namespace
