#pragma once
// The Python module's shared pieces (docs/python.md): the exceptions the C++ errors become and
// the conversions to NumPy. The module is one layer above learn (it uses study, control, store
// and learn's torch-free dataset code); its namespace sees them all.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "core/layers.hpp"
#include "core/pose.hpp"

namespace needlesteer::python {
using namespace learn;

namespace py = pybind11;

/// A copy of a fixed-size Eigen vector as a 1-D float64 array.
template <typename V>
py::array_t<double> to_numpy(const V& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  double* out = a.mutable_data();
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = v[i];
  return a;
}

/// (n, 3) float64 from points.
py::array_t<double> points_to_numpy(const std::vector<Vec3>& points);
/// (n, 3) float64 from a (3n) coordinate vector.
py::array_t<double> coordinates_to_numpy(const Eigen::VectorXd& x);

void bind_trials(py::module_& m);
void bind_data(py::module_& m);

}  // namespace needlesteer::python
