#pragma once
#include "core/layers.hpp"
// The robot that holds the needle base (docs/model.md#robot). The trial loop drives it once per
// control period (50 Hz):
//
//   robot->reset(initial_eef_sim, trial_seed);          // once, before the first step
//   each step k, t = k * dt:
//     Pose target = robot->commanded_pose().moved_by(delta_x);   // controller's Delta X
//     robot->command(target, t);                         // sim frame, issued at time t
//     robot->advance(dt);                                // robot time t -> t + dt
//     needle base <- robot->actual_pose();               // ACTUAL pose, never the command
//     record cmd_pose = commanded_pose(), eef_pose = actual_pose(), joints = joints()
//
// How Delta X becomes a command: Delta X (dx, dy, dz, rx, ry, rz) is a world-frame (simulation
// frame) increment of the EEF pose (core/pose.hpp). The controller's target is the previous
// command moved by Delta X: `commanded_pose().moved_by(delta_x)` (p + dp, exp(dr) R). Adding
// increments to the previous COMMAND (not to the actual pose) is what a position-controlled
// robot with latency does; closing the loop on the actual pose is also legal
// (`actual_pose().moved_by(delta_x)`), it is the caller's choice. Either way the robot limits
// the speed at which it moves towards the target (max_linear_speed, max_angular_speed).
//
// All poses are EEF poses in the SIMULATION frame (m, rad). A robot converts them to its own
// base frame through its registration (mounting) transform and the actual pose back.
//
// Errors: a configuration that cannot work (unreachable mounting / initial pose) is an
// InputError from make_robot or reset; trouble during a trial (target outside the workspace,
// joint position limit, singularity, NaN) is a NumericalError with a reason (the trial becomes
// `diverged`). A robot never silently returns a wrong pose.
//
// Robots are per-trial objects: cheap to clone(), deterministic for a given reset seed, and
// not shared between threads.
#include <cstdint>
#include <memory>
#include <string_view>

#include "core/pose.hpp"
#include "robot/robot_config.hpp"

namespace needlesteer::robot {

class Robot {
 public:
  virtual ~Robot() = default;

  /// A deep copy of the current state (same configuration, clock, delay line and noise stream).
  virtual std::unique_ptr<Robot> clone() const = 0;

  /// Puts the robot at rest with its EEF at `initial_eef_sim` (sim frame) at time 0 and seeds
  /// its pose noise from the trial seed. The initial command is the initial pose.
  /// Throws InputError when the pose cannot be reached from the configured mounting.
  virtual void reset(const Pose& initial_eef_sim, std::uint64_t trial_seed) = 0;

  /// A new target EEF pose (sim frame) issued at time `t` (s, usually the robot's time()).
  /// Throws NumericalError for a NaN pose or a target outside the workspace.
  virtual void command(const Pose& target_sim, double t) = 0;

  /// Advances the robot by `dt` (s). Throws NumericalError on a joint position limit, a
  /// singular configuration or non-finite state.
  virtual void advance(double dt) = 0;

  /// The EEF pose the robot actually has (sim frame), including its positioning noise.
  virtual Pose actual_pose() const = 0;
  /// The last command received (sim frame; the initial pose after reset).
  virtual Pose commanded_pose() const = 0;
  /// Joint angles (rad) of an arm model; NaN for the ideal robot.
  virtual Vec6 joints() const = 0;
  /// Robot clock (s) since reset.
  virtual double time() const = 0;
};

/// Builds the robot of `config` (validated; InputError on inconsistent values).
std::unique_ptr<Robot> make_robot(const RobotConfig& config);

}  // namespace needlesteer::robot
