#pragma once
// What one trial produces, and the interface the runner (study/) calls to run one.
// The real program is the needle insertion (control/insertion_trial.hpp); tests use doubles.
// All values SI (m, rad, s) except the phase timings, which are milliseconds.
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/parameter_draw.hpp"
#include "core/pose.hpp"

namespace needlesteer {

enum class TrialStatus { kPending, kRunning, kDone, kFailed, kDiverged, kInterrupted };

std::string_view to_string(TrialStatus s);
/// Inverse of to_string; nullopt for an unknown name.
std::optional<TrialStatus> trial_status_from_string(std::string_view s);

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One recorded control step (decimated by record.every).
struct StepSample {
  int step = 0;                        // control step index (0-based)
  double t = 0.0;                      // s
  Vec3 tip = Vec3::Zero();             // needle tip, world frame (m)
  Vec3 target = Vec3::Zero();          // current (virtual, sliding) target q_target (m)
  double tip_error = kNaN;             // |q_target - q_tip| (m), eq. 6
  double theta1 = kNaN;                // trajectory tangent vs tip direction (rad), eq. 7
  double theta2 = kNaN;                // base direction vs entry-point vector (rad), eq. 7
  double rcm_error = kNaN;             // |e_rcm| (m)
  double depth = 0.0;                  // inserted length along the path (m)
  Vec6 cmd_pose = Vec6::Zero();        // commanded EEF pose (x, y, z, rx, ry, rz), sim frame
  Vec6 eef_pose = Vec6::Zero();        // actual EEF pose (the needle base follows this)
  Vec6 delta_x = Vec6::Zero();         // controller output Delta X
  Vec3 base_force = Vec3::Zero();      // reaction force of the tissue on the needle at the base (N)
  Vec6 joints = Vec6::Constant(kNaN);  // robot joint angles (rad); NaN without an arm model
  double mm_ms = 0.0;                  // phase timings (ms): mechanical matrices
  double inv_ms = 0.0;                 //   controller (inverse) work
  double fe_ms = 0.0;                  //   free motion + constraints + solve + correction
  int n_constraints = 0;               // constraint rows in the step's problem
  int solver_iterations = 0;           // Gauss-Seidel iterations
  double solver_residual = 0.0;        // final Gauss-Seidel residual
  int pcg_iterations = 0;              // the tissue free motion's PCG iterations (0: a direct solve)
  double guard_score = kNaN;           // controller.guard: the input's out-of-distribution score (NaN: no guard)
  int handed_over = -1;  // controller.guard: 1 the fallback commanded the step, 0 the network; -1 no guard
};

using Vec14 = Eigen::Matrix<double, 14, 1>;

/// One learning sample (paper III.A, eq. 11-13) of a control step: what the controller saw and
/// what it commanded. input = EEF pose at the start of the step (x, y, z, rx, ry, rz: position
/// m and rotation vector rad, core/pose.hpp) and T as the controller saw it (eq. 12: e_p m,
/// theta_1 rad, theta_2 rad, e_rcm m); output = the commanded Delta X (m, rad, world frame).
struct LearningSample {
  int step = 0;
  Vec14 input = Vec14::Zero();  // the paper's layout: EEF pose, T (eq. 11-12)
  // The geometry of the other input layouts (nn/input_layout.hpp): t, the aim o, the entry point.
  Vec3 tip_direction = Vec3::UnitX();
  Vec3 aim_direction = Vec3::UnitX();
  Vec3 entry_point = Vec3::Zero();
  Vec3 target_step =
      Vec3::Zero();  // the virtual target's motion over the step, t -> t + dt, the tissue's prescribed motion in it (m)
  Vec6 output = Vec6::Zero();    // the label: the labelling controller's Delta X
  bool relabelled = false;       // dataset.label_with: another controller drove
  Vec6 executed = Vec6::Zero();  // relabelled: the Delta X the driving controller commanded
};

/// Needle node positions at one instant (for rendering an insertion).
struct NeedleShape {
  int step = 0;
  double t = 0.0;
  std::vector<Vec3> nodes;  // base first, tip last (m)
};

struct TrialResult {
  TrialStatus status = TrialStatus::kPending;
  std::string reason;             // why it failed / diverged / was interrupted; empty when done
  Vec3 target = Vec3::Zero();     // the final target (end of the trajectory) at t = 0 (m)
  int n_steps = 0;                // control steps simulated
  std::vector<StepSample> steps;  // recorded (decimated) steps; the last step is always kept
  std::vector<NeedleShape> shapes;
  std::vector<LearningSample> samples;  // dataset.record: every dataset.every-th control step
  std::vector<DrawnValue> parameters;   // the values this trial drew for the study's drawn keys (SI)
  int handed_over_steps = -1;           // controller.guard: control steps the fallback commanded; -1 no guard
  double wall_s = 0.0;                  // wall time of the trial
};

/// Per-trial summary metrics derived from the recorded steps (stored with the trial row).
struct TrialSummary {
  double end_tip_error = kNaN, end_theta1 = kNaN, end_theta2 = kNaN, end_rcm_error = kNaN;
  double mean_tip_error = kNaN, max_tip_error = kNaN;
  double mean_theta1 = kNaN, mean_theta2 = kNaN, mean_rcm_error = kNaN;
  double end_depth = kNaN;
  // Phase timings (ms) at the end of insertion: medians over the last recorded steps.
  double end_mm_ms = kNaN, end_inv_ms = kNaN, end_fe_ms = kNaN;
  double mean_step_ms = kNaN;
};

TrialSummary summarize(const TrialResult& r);

/// A cooperative stop request (SIGINT/SIGTERM): a trial checks it between steps and ends as
/// kInterrupted.
using StopFlag = std::atomic<bool>;

/// One variant's trial program: thread-safe, immutable after construction (it holds the
/// variant's shared model: meshes, materials, ...). run() builds its own per-trial state.
class TrialProgram {
 public:
  virtual ~TrialProgram() = default;
  /// Runs trial `trial_index` with its per-trial seed. Never throws for numerical trouble:
  /// that is a kDiverged result with a reason. Returns kInterrupted if `stop` became true.
  virtual TrialResult run(int trial_index, std::uint64_t seed, const StopFlag& stop) const = 0;
};

}  // namespace needlesteer
