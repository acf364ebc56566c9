#pragma once
// The insertion as an RGB image for the Python environment's render(): the tissue's tetrahedra at
// their current positions, the trajectory in the tissue, the needle, the virtual and final
// targets, projected on a coordinate plane. report/insertion_view draws stored runs into PNG
// files; this draws a live trial into a buffer, with OpenCV (core, imgproc) only.
#include <cstdint>
#include <string>
#include <vector>

#include "control/insertion_trial.hpp"

namespace needlesteer::python {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // height x width x 3, row-major
};

/// `view`: "xy", "xz" or "yz" (horizontal and vertical world axes); InputError otherwise.
Image render_trial(const control::InsertionRun& run, const control::InsertionModel& model, const std::string& view,
                   int width, int height);

}  // namespace needlesteer::python
