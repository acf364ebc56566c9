#include "sim/constraint_problem.hpp"
#include "core/layers.hpp"

namespace needlesteer::sim {

void ConstraintProblem::resize(int m) {
  if (W.rows() != m) W.resize(m, m);
  if (g_free.size() != m) g_free.resize(m);
  W.setZero();
  g_free.setZero();
  blocks.clear();
}

}  // namespace needlesteer::sim
