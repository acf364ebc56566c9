#include "control/insertion_trial.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "control/guarded_controller.hpp"
#include "control/internal_model.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "scene/target_sampler.hpp"

namespace needlesteer::control {
namespace {

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

InsertionModel::InsertionModel(const TrialConfig& config, const std::string& base_dir)
    : InsertionModel(config, base_dir, Options{}) {}

InsertionModel::InsertionModel(const TrialConfig& config, const std::string& base_dir, const Options& options)
    : config_(config) {
  scene_ = std::make_unique<TissueScene>(config.tissue, config.start, base_dir);
  needle_ = std::make_shared<const BeamModel>(config.needle);
  sim_ = SimModel::create(scene_->tissue_ptr(), needle_, config.simulation, config.insertion, scene_->puncture_faces());
  const InternalModelConfig& belief = config.controller.internal_model;
  if (!belief.matches_world() || options.separate_controller_model) {
    const std::string& expert = config.dataset.label_with;
    if (!is_model_based(config.controller.kind) && !is_model_based(expert))
      throw InputError("controller.internal_model",
                       "controller " + config.controller.kind +
                           " steers without a simulation model: only iso-constraint and obj-constraint (or a "
                           "dataset.label_with expert) have one (a learned controller's model is its training data: "
                           "change the world's tissue instead)");
    // The same mesh (generated or read again from the same settings), the believed materials.
    controller_scene_ = std::make_unique<TissueScene>(believed_tissue(config.tissue, belief), config.start, base_dir);
    controller_sim_ =
        SimModel::create(controller_scene_->tissue_ptr(), needle_, config.simulation,
                         believed_insertion(config.insertion, belief), controller_scene_->puncture_faces());
  }
  if (config.controller.kind == "fcn" || config.controller.kind == "rfcn") {
    if (config.controller.model.empty())
      throw InputError("controller.model", "controller " + config.controller.kind + " needs a model file (.nsmodel)");
    std::filesystem::path file(config.controller.model);
    if (file.is_relative() && !base_dir.empty()) file = std::filesystem::path(base_dir) / file;
    learned_ = std::make_shared<const nn::ModelFile>(nn::read_model_file(file));
    if (nn::network_kind_name(learned_->arch.kind) != config.controller.kind)
      throw InputError(file.string(), "holds an " + std::string(nn::network_kind_name(learned_->arch.kind)) +
                                          " network; controller.kind is " + config.controller.kind);
    if (config.controller.guard.enabled && !learned_->guard) throw InputError(file.string(), guard_missing_text());
  }
  const std::string& label_with = config.dataset.label_with;
  if (label_with != "self" && !config.dataset.record)
    throw InputError("dataset.label_with", "labels are for recorded samples: set dataset.record: true");
  const double longest = longest_path(config.trajectory, config.targets, *scene_);
  if (!(longest < config.needle.length))
    throw InputError(
        region_targets(config.targets) ? "targets.radius" : "trajectory.length",
        "the longest path (" + std::to_string(longest) + " m) must be shorter than the needle (needle.length)");
  if (config.run.max_steps > 0) {
    max_steps_ = config.run.max_steps;
  } else {
    const double t_end = (longest + config.start.tip_offset) / config.trajectory.target_speed + config.run.settle_time;
    max_steps_ = static_cast<int>(std::ceil(2.0 * t_end / config.simulation.dt)) + 1;
  }
}

InsertionRun::InsertionRun(const InsertionModel& model, int trial_index, std::uint64_t seed) : model_(&model) {
  const TrialConfig& c = model.config();
  const TissueScene& scene = model.scene();
  path_ = trial_trajectory(c.trajectory, c.targets, scene, seed, trial_index);
  trajectory_ = std::make_unique<EmbeddedTrajectory>(path_, scene.mesh(), scene.rest_locator());
  const Pose start = scene.needle_start_pose(c.start, c.needle.length, path_);
  sim_ = std::make_unique<Simulator>(model.sim_model());
  state_ = sim_->initial_state(start);
  if (model.controller_sim_model()) controller_sim_ = std::make_unique<Simulator>(model.controller_sim_model());
  robot_ = make_robot(c.robot);
  robot_->reset(start, seed);
  stall_window_ = std::max(1, static_cast<int>(std::lround(1.0 / c.simulation.dt)));
  advances_.assign(static_cast<std::size_t>(stall_window_ + 1), {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  ControllerSetup setup;
  setup.start = start;
  setup.insertion_axis = start.R.col(0);
  setup.insertion_speed = c.trajectory.target_speed;
  setup.dt = c.simulation.dt;
  setup.robot = c.robot;
  setup.model = model.learned_model();
  controller_ = make_controller(c.controller, setup);
  if (c.dataset.record && c.dataset.label_with != "self" && c.dataset.label_with != c.controller.kind) {
    ControllerConfig expert = c.controller;  // the same weights, aim and expert sections
    expert.kind = c.dataset.label_with;
    labeller_ = make_controller(expert, setup);
  }
}

Vec3 InsertionRun::entry_point() const { return entry_reference(t_); }

Vec3 InsertionRun::entry_reference(double t) const {
  return model_->scene().entry_point() + model_->scene().entry_displacement(t);
}

Vec3 InsertionRun::virtual_target() const {
  const TrajectoryConfig& tc = model_->config().trajectory;
  return trajectory_->point(virtual_target_abscissa(t_, tc.target_speed, path_.length()), state_.tissue.x);
}

double InsertionRun::depth() const { return trajectory_->abscissa_of(state_.needle.tip(), state_.tissue.x); }

Objectives InsertionRun::objectives(Aim aim) const { return objectives_of(state_, t_, aim); }

ObjectiveReferences InsertionRun::references(const SimState& state, double t, Aim aim) const {
  const TrajectoryConfig& tc = model_->config().trajectory;
  const double length = path_.length();  // trajectory.length, or the tumour's distance (region targets)
  const double s = virtual_target_abscissa(t, tc.target_speed, length);
  ObjectiveReferences r;
  // The tissue in `state` is at state.t; ahead of it (t + dt) the target rides the clamp's
  // motion over the gap. Without it obj-constraint aimed at where a moving gel's target had
  // been and lagged it (docs/results/2026-12-21-gel-studies.md#gel_moving). At the
  // state's own time nothing is added: state.t is a sum of steps and t a product, and their
  // last-bit difference, fed to iso-constraint's probes, moved its trials by up to 0.2 mm.
  Vec3 carried = Vec3::Zero();
  if (std::abs(t - state.t) > 1e-9)
    carried = model_->scene().motion().displacement(t) - model_->scene().motion().displacement(state.t);
  r.target = trajectory_->point(s, state.tissue.x) + carried;
  r.target_tangent = trajectory_->tangent(s, state.tissue.x);
  r.entry_point = entry_reference(t);
  const double ahead = model_->config().controller.look_ahead;
  if (aim == Aim::kControl && ahead > 0.0) {
    // Pure pursuit: the path point `ahead` beyond the tip's own closest path point (not beyond
    // the target: then pushing on would steepen the aim and the step would hold the insertion
    // back), continued straight past the end of the path.
    const double s_tip = std::max(trajectory_->abscissa_of(state.needle.tip(), state.tissue.x), 0.0);
    const double sa = std::min(s_tip + ahead, length);
    const Vec3 aim_point = trajectory_->point(sa, state.tissue.x) +
                           (s_tip + ahead - sa) * trajectory_->tangent(length, state.tissue.x).normalized();
    const Vec3 to_aim = aim_point - state.needle.tip();
    if (to_aim.norm() > 1e-3 * ahead) r.target_tangent = to_aim.normalized();
  }
  return r;
}

Objectives InsertionRun::objectives_of(const SimState& state, double t, Aim aim) const {
  return objectives_against(state, references(state, t, aim));
}

Objectives InsertionRun::objectives_against(const SimState& state, const ObjectiveReferences& r) {
  ObjectiveInputs in;
  in.target = r.target;
  in.target_tangent = r.target_tangent;
  in.needle = state.needle.x;
  in.tip_direction = state.needle.tip_direction();
  in.base_direction = state.needle.base.R.col(0);
  in.entry_point = r.entry_point;
  return compute_objectives(in);
}

namespace {

/// The iso-constraint probe: finishes the prepared step into a scratch state with another base
/// pose and evaluates T there at the end of the step (t + dt).
class PreparedStepProbe final : public ObjectiveProbe {
 public:
  PreparedStepProbe(const InsertionRun& run, Simulator& sim, const SimState& prepared, double t_end, SimState& scratch)
      : run_(run), sim_(sim), prepared_(prepared), t_end_(t_end), scratch_(scratch) {}
  Objectives evaluate(const Pose& base_pose) const override { return at(base_pose, Simulator::ConstraintSet::kSolve); }
  Objectives evaluate_held(const Pose& base_pose) const override {
    return at(base_pose, Simulator::ConstraintSet::kHoldSet);
  }

 private:
  const InsertionRun& run_;
  Simulator& sim_;
  const SimState& prepared_;
  double t_end_;
  SimState& scratch_;

  Objectives at(const Pose& base_pose, Simulator::ConstraintSet set) const {
    sim_.finish(prepared_, base_pose, scratch_, set);
    return run_.objectives_of(scratch_, t_end_, InsertionRun::Aim::kControl);
  }
};

}  // namespace

NeedleShape InsertionRun::shape() const { return {std::max(step_ - 1, 0), t_, state_.needle.x}; }

bool InsertionRun::finished(std::string* why) const {
  const TrialConfig& c = model_->config();
  auto say = [&](const char* w) {
    if (why) *why = w;
    return true;
  };
  if (depth() >= path_.length()) return say("inserted the trajectory length");
  if (end_reached_at_ >= 0.0 && t_ >= end_reached_at_ + c.run.settle_time - 1e-12)
    return say("virtual target at the end for the settle time");
  if (step_ >= model_->max_steps()) return say("step cap reached");
  return false;
}

bool InsertionRun::stalled(std::string* why) const {
  // Once the virtual target stopped at the path's end the insertion is over: a base that still
  // nudges the tip toward it while the tip holds its depth is settling, not stalling. A tip at or
  // ahead of its target is waiting for it, whatever the tissue's motion does to the base's
  // distance: only a second throughout which the tip was behind its target is insertion. Those
  // steps are all punctured (behind_steps_ counts punctured steps), so the window is filled.
  if (end_reached_at_ >= 0.0 || behind_steps_ <= stall_window_) return false;
  const Advance& now = advances_[static_cast<std::size_t>(step_ % (stall_window_ + 1))];
  const Advance& then = advances_[static_cast<std::size_t>((step_ - stall_window_) % (stall_window_ + 1))];
  const double base = now.base_reach - then.base_reach, tip = now.cut_depth - then.cut_depth;
  if (base < 5e-4 || tip >= 0.2 * base) return false;
  if (why) {
    char text[240];
    std::snprintf(
        text, sizeof text,
        "stalled: over %.2f s to t = %.2f s the base advanced %.2f mm beyond its reach into the tissue and the "
        "tip cut %.2f mm (depth %.1f mm, %.1f mm behind its target)",
        stall_window_ * model_->config().simulation.dt, t_, base * 1e3, tip * 1e3, now.cut_depth * 1e3, now.lag * 1e3);
    *why = text;
  }
  return true;
}

StepSample InsertionRun::step(const Vec6* external_delta_x) {
  if (external_delta_x && !external_delta_x->allFinite())
    throw InputError("delta_x", "the commanded Delta X must be 6 finite numbers (m, rad), got a NaN or an infinity");
  const TrialConfig& c = model_->config();
  const double dt = c.simulation.dt, t = t_;
  sim_->set_clamp_targets(state_, model_->scene().fixed_targets(t + dt));
  const Pose base_now = robot_->actual_pose();
  // A controller that does not read the prepared step (open-loop, the learned ones) commands from
  // the EEF pose and T alone, before the step's mechanics; they are then prepared for the pose the
  // robot reaches, without the base-response columns that only a step finished at other poses needs.
  bool command_first = (external_delta_x || !controller_->reads_prepared_step()) &&
                       !(labeller_ && labeller_->reads_prepared_step()) && !controller_sim_;
  ControlContext ctx;
  ctx.step = step_;
  ctx.t = t;
  ctx.dt = dt;
  ctx.eef = base_now;
  ctx.cmd = robot_->commanded_pose();
  // What the controller observes: T and its geometry, from the state's positions (the prepare
  // below changes none of them).
  const auto observe = [&] {
    const ObjectiveReferences now = references(state_, t, Aim::kControl);
    ctx.objectives = objectives_against(state_, now);
    ctx.tip_direction = state_.needle.tip_direction().normalized();
    ctx.aim_direction = now.target_tangent.normalized();
    ctx.entry_point = now.entry_point;
    // The reference's feed-forward: where the virtual target goes over this period (the path in
    // the tissue as it is now; the inverse controllers aim at t + dt the same way).
    ctx.target_step = references(state_, t + dt, Aim::kRecord).target - now.target;
    ctx.weighted = weighted_objectives(ctx.objectives, c.controller.weights);
  };
  // A guarded learned controller decides from the observation whether this step needs the
  // prepared step (its fallback does, its network does not).
  const bool decides = !command_first && !external_delta_x && controller_->decides_per_step() &&
                       !(labeller_ && labeller_->reads_prepared_step()) && !controller_sim_;
  Stopwatch decide;
  if (decides) {
    observe();
    command_first = !controller_->needs_prepared_step(ctx);
  }
  const double decide_ms = decides ? decide.elapsed_ms() : 0.0;
  if (!command_first) {
    // Registration: the controller's model starts the step from the world's state (copied
    // before the world's prepare, which updates the element rotations; the model's prepare
    // does the same).
    if (controller_sim_) controller_state_ = state_;
    sim_->prepare(state_, base_now);
  }

  Stopwatch inv;
  // The controller's model: its own prepared step (timed as the controller's work), or the world's.
  Simulator& model_sim = controller_sim_ ? *controller_sim_ : *sim_;
  SimState& model_state = controller_sim_ ? controller_state_ : state_;
  if (controller_sim_) controller_sim_->prepare(controller_state_, base_now);
  if (!decides) observe();
  const PreparedStepProbe probe(*this, model_sim, model_state, t + dt, probe_scratch_);
  if (!command_first) {
    ctx.probe = &probe;
    ctx.sim = &model_sim;
    ctx.state = &model_state;
    ctx.next = references(model_state, t + dt, Aim::kControl);
  }
  const Vec6 delta = external_delta_x ? *external_delta_x : controller_->command(ctx);
  const double inv_ms = inv.elapsed_ms() + decide_ms;
  const std::optional<GuardRecord> guard = external_delta_x ? std::nullopt : controller_->guard_record();
  if (!delta.allFinite()) throw NumericalError("controller returned a non-finite Delta X");
  sample_.step = step_;
  sample_.input << ctx.eef.to_vector(), ctx.objectives.vector();
  sample_.tip_direction = ctx.tip_direction;
  sample_.aim_direction = ctx.aim_direction;
  sample_.entry_point = ctx.entry_point;
  sample_.target_step = ctx.target_step;
  sample_.output = delta;
  if (labeller_) {
    // The expert answers for the state the driving controller reached; the probes finish the
    // prepared step into scratch, so the step below is the same as without the expert.
    const Vec6 label = labeller_->command(ctx);
    if (!label.allFinite())
      throw NumericalError("the labelling expert (dataset.label_with) returned a non-finite Delta X");
    labeller_->executed(delta);
    sample_.output = label;
    sample_.relabelled = true;
    sample_.executed = delta;
  }
  controller_->executed(delta);

  const Pose cmd = robot_->commanded_pose().moved_by(delta);
  robot_->command(cmd, t);
  robot_->advance(dt);
  const Pose actual = robot_->actual_pose();
  if (command_first) sim_->prepare(state_, actual, Simulator::FinishAt::kBaseEndOnly);
  const StepReport rep = sim_->finish(state_, actual, state_);
  ++step_;
  t_ = step_ * dt;
  if (end_reached_at_ < 0.0 && c.trajectory.target_speed * t_ >= path_.length() - 1e-12) end_reached_at_ = t_;
  const double tip_depth = depth();
  Advance& adv = advances_[static_cast<std::size_t>(step_ % (stall_window_ + 1))];
  if (state_.punctured) {
    base_reach_ = std::max(base_reach_, (actual.p - entry_reference(t_)).dot(actual.R.col(0)));
    adv = {tip_depth, base_reach_, virtual_target_abscissa(t_, c.trajectory.target_speed, path_.length()) - tip_depth};
    behind_steps_ = adv.lag > 0.0 ? behind_steps_ + 1 : 0;
  } else {
    adv = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
    base_reach_ = -std::numeric_limits<double>::infinity();
    behind_steps_ = 0;
  }

  StepSample s;
  s.step = step_ - 1;
  s.t = t_;
  s.tip = state_.needle.tip();
  if (!finite(s.tip)) throw NumericalError("needle tip is not finite");
  const Objectives o = objectives();
  if (!o.vector().allFinite()) throw NumericalError("objectives are not finite");
  s.target = virtual_target();
  s.tip_error = o.e_p.norm();
  s.theta1 = o.theta1;
  s.theta2 = o.theta2;
  s.rcm_error = o.e_rcm.norm();
  s.depth = tip_depth;
  s.cmd_pose = robot_->commanded_pose().to_vector();
  s.eef_pose = actual.to_vector();
  s.delta_x = delta;
  s.base_force = rep.base_force;
  s.joints = robot_->joints();
  s.mm_ms = rep.mm_ms;
  s.inv_ms = inv_ms;
  s.fe_ms = rep.fe_ms;
  s.n_constraints = rep.n_constraints;
  s.solver_iterations = rep.solver_iterations;
  s.solver_residual = rep.solver_residual;
  s.pcg_iterations = rep.pcg_iterations;
  if (guard) {
    s.guard_score = guard->score;
    s.handed_over = guard->handed_over ? 1 : 0;
    handed_over_steps_ = std::max(handed_over_steps_, 0) + s.handed_over;
  }
  return s;
}

namespace {

class InsertionTrialProgram final : public TrialProgram {
 public:
  InsertionTrialProgram(const TrialConfig& config, const std::string& base_dir) : model_(config, base_dir) {}

  TrialResult run(int trial_index, std::uint64_t seed, const StopFlag& stop) const override {
    Stopwatch wall;
    TrialResult r;
    r.status = TrialStatus::kRunning;
    const RecordConfig& rec = model_.config().record;
    const DatasetConfig& data = model_.config().dataset;
    std::optional<InsertionRun> run;
    try {
      run.emplace(model_, trial_index, seed);
    } catch (const InputError& e) {
      r.status = TrialStatus::kFailed;
      r.reason = e.what();
      r.wall_s = wall.elapsed_ms() / 1000.0;
      return r;
    }
    r.target = run->rest_path().end();
    StepSample last;
    bool last_kept = true;
    try {
      while (!run->finished()) {
        if (stop.load(std::memory_order_relaxed)) {
          r.status = TrialStatus::kInterrupted;
          r.reason = "stop requested";
          break;
        }
        last = run->step();
        if (std::string why; run->stalled(&why)) {
          r.status = TrialStatus::kFailed;
          r.reason = why;
        }
        if (data.record && last.step % data.every == 0) r.samples.push_back(run->last_sample());
        last_kept = (last.step % rec.every == 0);
        if (last_kept) r.steps.push_back(last);
        if (rec.shape_every > 0 && last.step % rec.shape_every == 0) r.shapes.push_back(run->shape());
        if (r.status == TrialStatus::kFailed) break;
      }
      if (r.status == TrialStatus::kRunning) r.status = TrialStatus::kDone;
    } catch (const NumericalError& e) {
      r.status = TrialStatus::kDiverged;
      r.reason = std::string("step ") + std::to_string(run->steps_done()) + ": " + e.what();
    }
    if (!last_kept) r.steps.push_back(last);  // the last step is always kept
    if (run->steps_done() > 0 && rec.shape_every > 0 && (r.shapes.empty() || r.shapes.back().step != last.step))
      r.shapes.push_back(run->shape());
    r.n_steps = run->steps_done();
    r.handed_over_steps = run->handed_over_steps();
    r.wall_s = wall.elapsed_ms() / 1000.0;
    return r;
  }

 private:
  InsertionModel model_;
};

}  // namespace

std::unique_ptr<TrialProgram> make_trial_program(const TrialConfig& config, const std::string& base_dir) {
  return std::make_unique<InsertionTrialProgram>(config, base_dir);
}

}  // namespace needlesteer::control
