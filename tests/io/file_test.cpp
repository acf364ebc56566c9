// The generic pieces of io/: the content hash, the size-capped read, the atomic write, the host
// name, and core's trim that they share with the parsers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "core/layers.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/text.hpp"
#include "io/file.hpp"
#include "io/hash.hpp"
#include "io/host_name.hpp"
#include "scratch_dir.hpp"

namespace needlesteer::io {
namespace {

namespace fs = std::filesystem;

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(IoHash, Fnv1a64KnownVectors) {  // the published test vectors of FNV-1a 64
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(content_hash_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(content_hash_hex(""), "cbf29ce484222325");
}

TEST(IoText, TrimDropsTheBlanksAtBothEndsOnly) {
  EXPECT_EQ(trim("  a b\t"), "a b");
  EXPECT_EQ(trim(" \t "), "");
  EXPECT_EQ(trim(""), "");
  EXPECT_EQ(trim("\n{}\r\n", " \t\n\r"), "{}");
  EXPECT_EQ(trim("\nx\n"), "\nx\n");  // newlines stay unless named
}

TEST(IoFile, ReadsAFileAndAPipe) {
  const testing::ScratchDir dir("io_file_read");
  const fs::path p = dir.path() / "a.txt";
  std::ofstream(p, std::ios::binary) << std::string("x\0y", 3);
  EXPECT_EQ(read_input_file(p, "study file"), std::string("x\0y", 3));
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ASSERT_EQ(::write(fds[1], "piped", 5), 5);
  ::close(fds[1]);
  EXPECT_EQ(read_input_file("/dev/fd/" + std::to_string(fds[0]), "study file"), "piped");
  ::close(fds[0]);
}

TEST(IoFile, RefusesWhatIsNoInputFile) {
  const testing::ScratchDir dir("io_file_refuse");
  EXPECT_THAT([&] { read_input_file(dir.path() / "none.yaml", "study file"); },
              ThrowsMessage<InputError>((dir.path() / "none.yaml").string() +
                                        ": cannot read the study file: No such file or directory"));
  EXPECT_THAT([&] { read_input_file(dir.path(), "model file"); },
              ThrowsMessage<InputError>(dir.path().string() + ": cannot read the model file: is a directory"));
  EXPECT_THAT(
      [] { read_input_file("/dev/zero", "study file"); },
      ThrowsMessage<InputError>("/dev/zero: cannot read the study file: not a regular file (a device or socket)"));
  const fs::path big = dir.path() / "big.yaml";
  std::ofstream(big, std::ios::binary) << std::string((1u << 20) + 1, 'x');
  EXPECT_THAT([&] { read_input_file(big, "study file", 1u << 20); },
              ThrowsMessage<InputError>(big.string() + ": the study file is larger than 1 MiB: not a study file"));
  EXPECT_EQ(read_input_file(big, "study file", 2u << 20).size(), (1u << 20) + 1);
}

TEST(IoFile, WritesAtomicallyIntoANewFolder) {
  const testing::ScratchDir dir("io_file_write");
  const fs::path p = dir.path() / "sub" / "m.bin";
  write_file_atomically(p, std::string("a\0b", 3), p.string());
  EXPECT_EQ(read_input_file(p, "model file"), std::string("a\0b", 3));
  write_file_atomically(p, "again", p.string());
  EXPECT_EQ(read_input_file(p, "model file"), "again");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(p.parent_path())) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left behind
  std::ofstream(dir.path() / "plain") << "a file, not a folder";
  EXPECT_THAT([&] { write_file_atomically(dir.path() / "plain" / "x", "y", "here"); },
              ThrowsMessage<InputError>(HasSubstr("here: cannot create the directory")));
}

TEST(IoHostName, IsTheMachinesName) {
  char buf[256] = {};
  ASSERT_EQ(gethostname(buf, sizeof buf - 1), 0);
  EXPECT_EQ(host_name(), buf);
}

}  // namespace
}  // namespace needlesteer::io
