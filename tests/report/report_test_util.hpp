#pragma once
#include "test_namespaces.hpp"
// Helpers for the report tests: read CSV files and look at PNG pixels.
#include <unistd.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace needlesteer::test {

/// A fresh, empty directory <temp>/<prefix>_<pid>/<name>, left behind for a look after a failure.
inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// Rows of a CSV without quoted cells, as header -> value maps.
inline std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  if (std::getline(f, line)) header = split(line);
  while (std::getline(f, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// Fraction of pixels that are not pure white.
inline double non_white_fraction(const cv::Mat& img) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255);
  return static_cast<double>(n) / (img.rows * img.cols);
}

/// How many of the given BGR colours occur (within `tol` per channel) in at least `min_pixels` pixels.
inline int colours_present(const cv::Mat& img, const std::vector<cv::Vec3b>& colours, int tol = 6,
                           int min_pixels = 50) {
  int present = 0;
  for (const auto& c : colours) {
    int n = 0;
    for (int y = 0; y < img.rows && n < min_pixels; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const auto& p = img.at<cv::Vec3b>(y, x);
        if (std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol) ++n;
      }
    present += n >= min_pixels;
  }
  return present;
}

}  // namespace needlesteer::test
