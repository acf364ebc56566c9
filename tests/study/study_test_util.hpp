#pragma once
#include "test_namespaces.hpp"
// Helpers for the study tests: temporary study files and InputError expectations.
#include <gtest/gtest.h>

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>

#include "core/error.hpp"
#include "study/study.hpp"

namespace needlesteer::test {

/// Writes `text` to a fresh file `<stem>.yaml` in a per-process temporary folder.
inline std::filesystem::path write_study(const std::string& stem, const std::string& text) {
  static std::atomic<int> counter{0};
  const auto dir = std::filesystem::temp_directory_path() /
                   ("needlesteer_study_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  const auto path = dir / (stem + ".yaml");
  std::ofstream(path) << text;
  return path;
}

inline Study load_text(const std::string& text, const StudyOverrides& o = {}, const std::string& stem = "t") {
  return load_study(write_study(stem, text), o);
}

/// The message of the InputError that `fn` throws (fails the test if it throws nothing else).
inline std::string input_error(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return "";
}

inline std::string load_error(const std::string& text, const StudyOverrides& o = {}) {
  return input_error([&] { load_text(text, o); });
}

}  // namespace needlesteer::test

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "'" << (needle) << "' not in: " << (haystack)
