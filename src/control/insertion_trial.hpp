#pragma once
#include "core/layers.hpp"
// The needle-insertion trial (docs/design.md#the-step-pipeline): the program the runner calls for every trial.
//
// InsertionModel is the immutable, shared part of a variant (mesh, tissue model, beam model,
// scene, simulator model), built once. InsertionRun is one trial's state: its sampled
// trajectory, simulator workspace and state, robot and controller. One control step (dt) is
//   1. the clamped face is set to its pose at t + dt (moving gel);
//   2. sim.prepare() builds this step's matrices with the current base pose as nominal end pose;
//   3. the controller sees the EEF pose and T and returns Delta X (timed: Inv);
//   4. command = previous command moved by Delta X -> robot -> the robot's ACTUAL pose;
//   5. sim.finish() with the actual pose as the needle base's end pose (timed: MM, FE by the sim).
// A controller that does not read the prepared step (open-loop, fcn, rfcn; Controller::reads_prepared_step) takes 3 and
// 4 first, on the state at t; 2 then prepares the step at the actual pose alone (no base-response columns:
// Simulator::FinishAt::kBaseEndOnly), and 5 finishes it there. The trial ends (kDone) when the tip has been inserted
// trajectory.length along the path, or when the virtual target has been at the trajectory's end for run.settle_time (a
// lagging controller still ends), or at the step cap. NumericalError -> kDiverged with the reason; the stop flag is
// checked between steps -> kInterrupted.
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/objectives.hpp"
#include "control/trial_config.hpp"
#include "core/trial.hpp"
#include "robot/robot.hpp"
#include "scene/embedded_trajectory.hpp"
#include "scene/tissue_scene.hpp"
#include "sim/simulator.hpp"

namespace needlesteer::control {

/// Shared, immutable per-variant data.
class InsertionModel {
 public:
  struct Options {
    /// Build the controller's own model (scene + simulation) even when controller.internal_model
    /// matches the world: tests check that it then gives the world's results, benches time it.
    bool separate_controller_model = false;
  };
  /// `base_dir` resolves relative mesh files. InputError on inconsistent settings.
  explicit InsertionModel(const TrialConfig& config, const std::string& base_dir = "");
  InsertionModel(const TrialConfig& config, const std::string& base_dir, const Options& options);

  const TrialConfig& config() const { return config_; }
  const TissueScene& scene() const { return *scene_; }
  const std::shared_ptr<const SimModel>& sim_model() const { return sim_; }
  /// The controller's own simulation model (controller.internal_model); null: it uses sim_model().
  const std::shared_ptr<const SimModel>& controller_sim_model() const { return controller_sim_; }
  const BeamModel& needle() const { return *needle_; }
  /// fcn / rfcn: the model file of controller.model, read once (null for other controllers).
  const std::shared_ptr<const nn::ModelFile>& learned_model() const { return learned_; }
  /// Step cap (run.max_steps, or the automatic one).
  int max_steps() const { return max_steps_; }

 private:
  TrialConfig config_;
  std::unique_ptr<TissueScene> scene_;
  std::shared_ptr<const BeamModel> needle_;
  std::shared_ptr<const SimModel> sim_;
  std::unique_ptr<TissueScene> controller_scene_;   // the believed tissue (same mesh, other materials)
  std::shared_ptr<const SimModel> controller_sim_;  // null: the controller uses the world's model
  std::shared_ptr<const nn::ModelFile> learned_;
  int max_steps_ = 0;
};

/// One trial, stepped by the caller (the trial program, tests, the VTU exporter).
class InsertionRun {
 public:
  /// Samples the trial's trajectory from (seed, trial_index) and puts everything at t = 0.
  InsertionRun(const InsertionModel& model, int trial_index, std::uint64_t seed);

  /// One control step; returns its record (state at the end of the step).
  /// Throws NumericalError on divergence (non-finite state or objectives included).
  /// `external_delta_x` (m, rad, world; the Python module's step(delta_x)): command it instead of
  /// asking the controller, through the same robot and speed limits; the step is then prepared
  /// after the command, as for a controller that does not read the prepared step, and the
  /// controller is told it was executed. InputError (state unchanged) when it is not finite.
  StepSample step(const Vec6* external_delta_x = nullptr);
  /// True once an end criterion holds (see the file comment); `why` names it.
  bool finished(std::string* why = nullptr) const;
  /// True when the needle stalls: over the last second of insertion the tip cut less than 20% of
  /// the base's advance into the tissue, the base having advanced at least 0.5 mm. The tip's cut
  /// is the growth of its abscissa on the embedded path (the material it reached). The base's
  /// advance is the growth of its reach: the farthest it has been along its axis beyond the entry
  /// point as the tissue's own motion carries it, so that a needle that drags the tissue along
  /// stalls, while a base that comes back over ground it had covered (after pulling back, or in an
  /// oscillating command) advances nothing. A second of insertion is one throughout which the tip
  /// was behind its virtual target, before the target reached the path's end (a tip ahead of its
  /// target waits; the settle time is not insertion). `why` says by how much and where. The trial
  /// program stores such a trial as failed (docs/model.md#coupling).
  bool stalled(std::string* why = nullptr) const;

  int steps_done() const { return step_; }
  /// controller.guard: the steps its fallback commanded so far; -1 without a guard.
  int handed_over_steps() const { return handed_over_steps_; }
  /// The learning sample of the last step (paper eq. 11-13): the EEF pose and T the controller
  /// saw, the Delta X it commanded (dataset.label_with: the expert's Delta X for that state,
  /// and the command actually executed beside it).
  const LearningSample& last_sample() const { return sample_; }
  double time() const { return t_; }
  const SimState& state() const { return state_; }
  const Simulator& simulator() const { return *sim_; }
  /// The controller's model state of the last step (the world's state at that step's start,
  /// prepared on the controller's model); null without a separate controller model.
  const SimState* controller_state() const { return controller_sim_ ? &controller_state_ : nullptr; }
  const EmbeddedTrajectory& trajectory() const { return *trajectory_; }
  const PathShape& rest_path() const { return path_; }
  const Robot& robot() const { return *robot_; }
  /// Which theta_1 reference: kRecord, the paper's trajectory tangent at the target (what is
  /// stored); kControl, what the controllers minimize (the pursuit direction of
  /// controller.look_ahead, or the tangent when it is 0).
  enum class Aim { kRecord, kControl };
  /// Objectives at the current state with the virtual target at the current time.
  Objectives objectives(Aim aim = Aim::kRecord) const;
  /// T of `state` with the virtual target at time t (s); references(): its target, theta_1
  /// direction and entry point alone. The target is the path point of time t in the tissue as
  /// it is in `state`, carried by the clamp's prescribed motion from state.t to t (the scene's
  /// tissue.motion): a reference ahead (t + dt, the controllers' feed-forward) is where the
  /// moving tissue takes the target, as the entry point is the entry's prescribed position at t.
  Objectives objectives_of(const SimState& state, double t, Aim aim = Aim::kRecord) const;
  ObjectiveReferences references(const SimState& state, double t, Aim aim = Aim::kRecord) const;
  /// T of `state` against given references.
  static Objectives objectives_against(const SimState& state, const ObjectiveReferences& r);
  /// Inserted depth along the trajectory: rest arc length of the tip's closest path point (m).
  double depth() const;
  /// The entry point the RCM and theta_2 objectives hold the shaft to (m): the rest entry point
  /// carried by the tissue's rigid (clamp) motion, not the material point at the entry. The
  /// material point rides on the shaft (a constraint point holds it there), so an objective on
  /// it measures the puncture offset, which no base motion can reduce
  /// (docs/results/2026-12-15-controller-choices.md).
  Vec3 entry_point() const;
  Vec3 entry_reference(double t) const;
  /// The virtual target's current position (m).
  Vec3 virtual_target() const;
  /// Needle node positions, base first (step: the step whose end state this is).
  NeedleShape shape() const;

 private:
  const InsertionModel* model_;
  PathShape path_;
  std::unique_ptr<EmbeddedTrajectory> trajectory_;
  std::unique_ptr<Simulator> sim_;
  SimState state_;
  SimState probe_scratch_;                     // the iso-constraint probe's perturbed step (reused)
  std::unique_ptr<Simulator> controller_sim_;  // the controller's own model (controller.internal_model)
  SimState controller_state_;                  // its state: the world's at the start of each step
  std::unique_ptr<Robot> robot_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<Controller> labeller_;  // dataset.label_with: the expert asked at every step
  LearningSample sample_;
  int step_ = 0;
  int handed_over_steps_ = -1;
  double t_ = 0.0;                // s: time of the current state (step_ * dt)
  double end_reached_at_ = -1.0;  // s: when the virtual target reached the end (-1: not yet)
  // The stall window: per step of the last second, the tip's cut depth (its abscissa on the
  // embedded path, NaN before the puncture), the base's reach (base_reach_ then), and how far the
  // tip is behind its virtual target (m). Ring buffer of stall_window_ + 1 entries.
  struct Advance {
    double cut_depth = 0.0;
    double base_reach = 0.0;
    double lag = 0.0;
  };
  std::vector<Advance> advances_;
  int stall_window_ = 1;
  int behind_steps_ = 0;  // consecutive punctured steps with the tip behind its virtual target
  // m: the farthest the base has been along its axis beyond the entry point as the tissue's own
  // motion carries it, since the puncture (-inf before it).
  double base_reach_ = -std::numeric_limits<double>::infinity();
};

/// The TrialProgram of a TrialConfig (core/trial.hpp): builds the InsertionModel once; run()
/// makes an InsertionRun per trial and records per record.every / record.shape_every.
std::unique_ptr<TrialProgram> make_trial_program(const TrialConfig& config, const std::string& base_dir = "");

}  // namespace needlesteer::control
