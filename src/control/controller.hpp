#pragma once
#include "core/layers.hpp"
// The steering controller interface (docs/model.md#controllers). Once per control step the trial program
// hands the controller what it observes and gets back the commanded EEF pose increment
// Delta X = (dx, dy, dz, rx, ry, rz) (m, rad; world frame, core/pose.hpp's convention); the
// command becomes cmd_pose.moved_by(Delta X) and goes to the robot.
//
// The step is split in two by the simulator (prepare: mechanical matrices; finish: free motion,
// constraints, correction for a given needle-base pose). The controller runs between the two,
// so an inverse controller that needs "what would T be if the base were at pose X" (the
// iso-constraint Jacobian, eq. 10) asks the ObjectiveProbe, which the trial program implements
// on a copy of this step's prepared state (same matrices, different base pose).
#include <memory>
#include <optional>
#include <string_view>

#include "control/controller_config.hpp"
#include "control/objectives.hpp"
#include "core/pose.hpp"
#include "nn/model_file.hpp"
#include "robot/robot_config.hpp"
#include "sim/simulator.hpp"

namespace needlesteer::control {

/// Evaluates the objectives after the current (prepared) step finished with another base pose.
class ObjectiveProbe {
 public:
  virtual ~ObjectiveProbe() = default;
  /// With the step's constraint problem solved (which sets the constraint set evaluate_held holds).
  virtual Objectives evaluate(const Pose& base_pose) const = 0;
  /// With the constraint set of the last evaluate() held (sim::Simulator::ConstraintSet::kHoldSet);
  /// a probe without constraints has nothing to hold and evaluates.
  virtual Objectives evaluate_held(const Pose& base_pose) const { return evaluate(base_pose); }
};

/// The objectives' references at the end of the step being controlled, on the current tissue:
/// the virtual target one period on, its trajectory tangent, the entry point (world, m).
struct ObjectiveReferences {
  Vec3 target = Vec3::Zero();
  Vec3 target_tangent = Vec3::UnitX();  // the theta_1 direction (tangent, or pursuit with look_ahead)
  Vec3 entry_point = Vec3::Zero();
};

/// What a controller sees at one control step (world frame, SI).
struct ControlContext {
  int step = 0;
  double t = 0.0;         // s, time at the start of the step
  double dt = 0.02;       // s, control period
  Pose eef;               // actual (measured) EEF pose = needle base pose
  Pose cmd;               // the previous command
  Objectives objectives;  // T at the start of the step
  // What T was computed from (with the controllers' aim): the tip direction t, the aim
  // direction o (theta_1's reference), the current entry point. Unit vectors; world, m.
  Vec3 tip_direction = Vec3::UnitX();
  Vec3 aim_direction = Vec3::UnitX();
  Vec3 entry_point = Vec3::Zero();
  Vec3 target_step = Vec3::Zero();        // the virtual target's motion over the step: target(t + dt) - target(t), the
                                          // tissue's prescribed motion in it
  Vec8 weighted = Vec8::Zero();           // E = diag(w) T
  const ObjectiveProbe* probe = nullptr;  // null where the program offers none
  // The prepared step, for controllers that solve in constraint space (obj-constraint): the
  // simulator after prepare(state, eef) and that state. Null where the program offers none.
  const Simulator* sim = nullptr;
  const SimState* state = nullptr;
  ObjectiveReferences next;  // references at t + dt (meaningful where sim is set)
};

/// Fixed facts about the trial a controller is built for.
struct ControllerSetup {
  Pose start;                                  // initial EEF pose (needle base)
  Vec3 insertion_axis = Vec3::UnitX();         // initial needle axis, base -> tip (unit)
  double insertion_speed = 2e-3;               // m/s, the virtual target's speed (trajectory.target_speed)
  double dt = 0.02;                            // s
  RobotConfig robot;                           // speed limits of the commands
  std::shared_ptr<const nn::ModelFile> model;  // fcn / rfcn: the variant's model file, read once
};

/// A guarded learned controller's record of one step (controller.guard).
struct GuardRecord {
  double score = 0.0;        // the network input's out-of-distribution score (1: the threshold)
  bool handed_over = false;  // the fallback commanded the step
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  /// Delta X for this step (6: m, rad).
  virtual Vec6 command(const ControlContext& ctx) = 0;
  /// The Delta X the robot was sent this step, after command(). It is the returned one unless
  /// another controller drives (dataset.label_with): a labelling expert then follows the motion
  /// actually made (iso-constraint linearizes about it).
  virtual void executed(const Vec6& /*delta*/) {}
  /// Whether command() reads the prepared step (probe, sim, state, next); a controller that
  /// does not (open-loop, the learned ones) is asked before the step's mechanics are prepared,
  /// and those then skip what only another base pose would need (control/insertion_trial.hpp).
  virtual bool reads_prepared_step() const { return true; }
  /// A controller whose need of the prepared step changes from step to step (a guarded learned
  /// controller: its network does not read it, its fallback does) returns true; the program
  /// then asks needs_prepared_step before each step's mechanics, with the step's observation
  /// (a context without probe, sim, state and next), and prepares the step accordingly.
  virtual bool decides_per_step() const { return false; }
  virtual bool needs_prepared_step(const ControlContext& /*observed*/) { return reads_prepared_step(); }
  /// The guard's record of the last command, for a controller with a guard.
  virtual std::optional<GuardRecord> guard_record() const { return std::nullopt; }
};

/// Clamps a pose increment to the robot's speed limits over one period: translation to
/// max_linear_speed * dt, rotation angle to max_angular_speed * dt (directions kept).
Vec6 limit_increment(const Vec6& delta, const RobotConfig& robot, double dt);

/// The controller named by config.kind. Throws InputError for an unknown kind.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config, const ControllerSetup& setup);

}  // namespace needlesteer::control
