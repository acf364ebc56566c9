// libFuzzer target: the study reader (load_study), the training reader (load_training) and
// `--set` items, on arbitrary bytes. Built with clang by -DNEEDLESTEER_FUZZ=ON (the `fuzz`
// preset: build/fuzz/tests/fuzz/input_fuzz); its corpus of regressions, tests/fuzz/corpus/, is
// replayed through this same function by the normal test suite (tests/fuzz/corpus_replay_test.cpp,
// built with g++), so a fixed finding stays fixed without clang in CI.
//
// Input layout: byte 0 picks the reader (even: study, odd: training file); the rest is split at
// NUL bytes: the first piece is the file's text, each further piece (up to 4) a --set item.
// The property: every input is read or refused with an InputError that says where (a non-empty
// `where`: file:line:column, the file, or the --set item), and what is read is UTF-8 text (it
// goes into the database's TEXT columns); anything else (another exception, text that is not
// UTF-8, a crash, a hang, an abort, a sanitizer report) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/yaml_file.hpp"
#include "learn/training_loader.hpp"
#include "study/study.hpp"

namespace {

// One file per process, in the temp folder: the readers take a path (relative paths in the
// input, e.g. a model file, resolve next to it).
const std::filesystem::path& input_path(bool training) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("needlesteer_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  static const std::filesystem::path study = dir / "input.yaml", train = dir / "train_input.yaml";
  return training ? train : study;
}

[[noreturn]] void finding(const char* kind, const std::string& what) {
  std::fprintf(stderr, "input_fuzz: %s escaped the reader: %s\n", kind, what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool training = (data[0] & 1) != 0;
  std::vector<std::string> pieces(1);
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == 0 && pieces.size() < 5) pieces.emplace_back();
    else pieces.back().push_back(static_cast<char>(data[i]));
  }
  const std::filesystem::path& file = input_path(training);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << pieces[0];
  }
  const std::vector<std::string> set(pieces.begin() + 1, pieces.end());
  try {
    if (training) {
      needlesteer::learn::TrainingOverrides o;
      o.set = set;
      const auto spec = needlesteer::learn::load_training(file, o);
      if (needlesteer::io::first_invalid_utf8(spec.resolved_yaml) != std::string_view::npos)
        finding("text that is not UTF-8", "in the resolved training file");
    } else {
      needlesteer::study::StudyOverrides o;
      o.set = set;
      const needlesteer::study::Study study = needlesteer::study::load_study(file, o);
      for (const std::string* t : {&study.resolved_yaml, &study.name, &study.description})
        if (needlesteer::io::first_invalid_utf8(*t) != std::string_view::npos)
          finding("text that is not UTF-8", "in the resolved study");
    }
  } catch (const needlesteer::InputError& e) {
    if (e.where().empty()) finding("an InputError without a position", e.what());
  } catch (const std::exception& e) {
    finding("an exception other than InputError", e.what());
  } catch (...) {
    finding("a non-standard exception", "(unknown)");
  }
  return 0;
}
