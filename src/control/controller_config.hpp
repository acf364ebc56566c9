#pragma once
#include "core/layers.hpp"
// Controllers (docs/model.md#controllers). Owned by the control layer.
#include <string>

#include "core/config.hpp"

namespace needlesteer::control {

/// Weights of the objective vector T (eq. 12): E = diag(w) T. T mixes metres and radians, so the
/// angle weights say how many metres one radian is worth.
struct ObjectiveWeights {
  double position = 1.0;     // on e_p (m)
  double theta1 = 2e-2;      // on theta_1 (rad): 1 rad counts like 20 mm of tip error
  double theta2 = 5e-3;      // on theta_2 (rad)
  double rcm = 0.1;          // on e_rcm (m): a soft entry point (the steering pushes the tissue there)
  double rcm_radius = 1e-3;  // m: the RCM weight doubles at this entry push (0: a constant weight)

  void visit_fields(ConfigVisitor& v) {
    v.quantity("position", position, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of the tip-to-target error e_p (eq. 6)"});
    v.quantity("theta1", theta1, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of theta_1, metres per radian (tip direction vs trajectory tangent, eq. 7)",
                "chosen: 1 rad ~ 20 mm (smaller weights leave the tip misaligned, larger ones steer the base off at "
                "depth: docs/results/2026-12-15-controller-choices.md)"});
    v.quantity(
        "theta2", theta2, Dimension::kDimensionless, Bounds::non_negative(),
        {"weight of theta_2, metres per radian (base direction vs entry-point vector, eq. 7)", "chosen: 1 rad ~ 5 mm"});
    v.quantity("rcm", rcm, Dimension::kDimensionless, Bounds::non_negative(),
               {"weight of the remote-centre-of-motion error e_rcm",
                "chosen: 0.1 (base motion steers the tip mostly by pushing the tissue at the entry, which a stiff "
                "RCM forbids, and a lower weight lets the entry push grow: "
                "docs/results/2026-12-15-controller-choices.md)"});
    v.quantity("rcm_radius", rcm_radius, Dimension::kLength, Bounds::non_negative(),
               {"entry-point push at which the RCM weight has doubled: the controllers minimize "
                "rcm (1 + |e_rcm|^2 / rcm_radius^2) e_rcm, a soft entry point that stiffens as it is pushed; 0: the "
                "constant weight rcm",
                "chosen: 1 mm (without it iso-constraint swings the base on targets near the clamped face; a "
                "smaller radius holds back the push curved paths need: "
                "docs/results/2026-12-15-controller-choices.md)"});
  }
};

/// How a step meets the robot's speed limits (the order is solve.limit's names).
enum class StepLimit { kTrustRegion, kScale };

/// Damped least squares of the inverse controllers: Delta X = argmin ||E + J Delta X||^2 +
/// mu^2 (|dp|^2 + rotation_length^2 |dr|^2), then scaled by `gain`. limit "trust-region": mu is
/// the smallest value >= damping whose step fits the robot's speed limits over one period;
/// "scale": mu = damping and a step over the limits is scaled down (direction kept).
struct InverseSolveConfig {
  double damping = 1e-2;          // -: relative to the unit-weighted objective rows (m per m)
  double rotation_length = 0.05;  // m per rad in the damping term
  double gain = 1.0;              // -: fraction of the least-squares step commanded
  StepLimit limit = StepLimit::kTrustRegion;

  void visit_fields(ConfigVisitor& v) {
    v.quantity("damping", damping, Dimension::kDimensionless, Bounds::non_negative(),
               {"Tikhonov damping of the least-squares step (J^T J + mu^2 S) dX = -J^T E; the least mu with limit: "
                "trust-region",
                "chosen: 0.01 (the trust region does the limiting, so the value matters little: "
                "docs/results/2026-12-15-controller-choices.md)"});
    v.quantity("rotation_length", rotation_length, Dimension::kLength, Bounds::positive(),
               {"metres per radian of EEF rotation in the damping term (S = diag(1, 1, 1, l^2, l^2, l^2))",
                "chosen: 5 cm, about the needle length outside the tissue"});
    v.quantity("gain", gain, Dimension::kDimensionless, Bounds{0.0, 1.0, true, false},
               {"fraction of the least-squares step sent to the robot", "chosen: 1 (the full Gauss-Newton step)"});
    enum_choice(v, "limit", limit, {"trust-region", "scale"},
                {"how the step meets the speed limits: trust-region raises the damping until the step fits "
                 "(the best step of the allowed size), scale shrinks the damped step",
                 "chosen: trust-region (scale with a small damping spends the step on the lateral tip error that one "
                 "period barely moves, and the insertion runs away)"});
  }
};

/// iso-constraint's operating point (the order is linearize_at's names).
enum class LinearizeAt { kPreviousStep, kCurrentPose };

/// Which constraint set the 12 probes finish with (the order is IsoConstraintConfig's names).
enum class ProbeSet {
  kHeld,    // one solved evaluation at X, the 12 with its set held: J is the derivative of that branch
  kSolved,  // each probe solved: probes that straddle a stick/slip switch give the secant across its kink
};

/// iso-constraint (Ha 2024, the paper's ref. [20]): J by central differences over 12 perturbed
/// finishes of the prepared step (eq. 10).
struct IsoConstraintConfig {
  double translation_step = 1e-4;  // m: +-delta along each world axis of the EEF position
  double rotation_step = 1e-3;     // rad: +-delta about each world axis of the EEF orientation
  LinearizeAt linearize_at = LinearizeAt::kPreviousStep;
  ProbeSet probe_set = ProbeSet::kSolved;
  double step_filter = 1.0;  // -: Delta X = p + f (Delta X_ls - p), p the previous increment
  InverseSolveConfig solve;

  void visit_fields(ConfigVisitor& v) {
    v.quantity("translation_step", translation_step, Dimension::kLength, Bounds::positive(),
               {"central-difference perturbation of the EEF position (eq. 10)",
                "chosen: 0.1 mm, above the PGS tolerance's noise and below one step's motion scale"});
    v.quantity("rotation_step", rotation_step, Dimension::kAngle, Bounds::positive(),
               {"central-difference perturbation of the EEF orientation (eq. 10)",
                "chosen: 1 mrad (0.1 mm at a 10 cm lever arm)"});
    enum_choice(v, "linearize_at", linearize_at, {"previous-step", "current-pose"},
                {"operating point of the central differences: previous-step, the base moved by the last commanded "
                 "increment (the motion the robot is making); current-pose, the base held where it is (eq. 10 as "
                 "written)",
                 "chosen: previous-step (held, the needle stops in the tissue and the probes straddle the shaft "
                 "friction's stick-slip kink: docs/results/2026-12-15-controller-choices.md)"});
    enum_choice(v, "probe_set", probe_set, {"held", "solved"},
                {"constraint set of the 12 probes: held, one solved step at the operating point and the 12 with its "
                 "stick/slip and contact set held (J is the derivative of that branch); solved, each probe's "
                 "constraint problem solved on its own",
                 "chosen: solved (held, the derivative of one branch at the kink the insertion runs along is a worse "
                 "model of a whole step than the probes' secant across it: gel_straight 0.037 against 0.015 mm, "
                 "docs/results/2026-12-24-iso-round-off.md)"});
    v.quantity("step_filter", step_filter, Dimension::kDimensionless, Bounds{0.0, 1.0, true, false},
               {"fraction of the least-squares step's change from the previous increment that is commanded: Delta X = "
                "p + f (Delta X_ls - p), p the previous increment (a first-order filter on the increments: a steady "
                "insertion speed passes unscaled, unlike solve.gain); 1 commands the least-squares step",
                "chosen: 1, the least-squares step as published (the gel studies set 0.5: without it the commands "
                "oscillate from one period to the next and round-off moves the trials; in the liver's wall 0.5 stalls: "
                "docs/results/2026-12-24-iso-round-off.md)"});
    visit_section(v, "solve", solve, {"damped least squares of the step"});
  }
};

/// obj-constraint (Baksic 2020, the paper's ref. [19]): the objectives as linearized rows of the
/// step's constraint problem with the EEF increment as unknowns; one solve, no finite differences.
struct ObjConstraintConfig {
  InverseSolveConfig solve;

  void visit_fields(ConfigVisitor& v) { visit_section(v, "solve", solve, {"damped least squares of the step"}); }
};

/// The controller's own model of the world (the paper's inverse simulation, which is another
/// program than the direct one): factors on the world's tissue and insertion parameters. Its state
/// is the world's, copied at the start of every control step (the registration the paper
/// assumes); iso-constraint's probes and obj-constraint's linearization run on it. All 1: the
/// controller uses the world's own model (no second simulation).
struct InternalModelConfig {
  double young_modulus_scale = 1.0;
  double poisson_ratio_scale = 1.0;
  double density_scale = 1.0;
  double friction_scale = 1.0;
  double puncture_force_scale = 1.0;
  double cutting_force_scale = 1.0;

  bool matches_world() const {
    return young_modulus_scale == 1.0 && poisson_ratio_scale == 1.0 && density_scale == 1.0 && friction_scale == 1.0 &&
           puncture_force_scale == 1.0 && cutting_force_scale == 1.0;
  }

  void visit_fields(ConfigVisitor& v) {
    v.quantity("young_modulus_scale", young_modulus_scale, Dimension::kDimensionless, Bounds::positive(),
               {"the controller's Young's modulus of every tissue body (tissue.material, tissue.skin.material) over "
                "the world's",
                "1: the world's"});
    v.quantity("poisson_ratio_scale", poisson_ratio_scale, Dimension::kDimensionless, Bounds::positive(),
               {"the controller's Poisson ratio of every body over the world's (the product must stay in (-1, 0.5))",
                "1: the world's"});
    v.quantity("density_scale", density_scale, Dimension::kDimensionless, Bounds::positive(),
               {"the controller's tissue density over the world's", "1: the world's"});
    v.quantity("friction_scale", friction_scale, Dimension::kDimensionless, Bounds::non_negative(),
               {"the controller's shaft friction over the world's: insertion.friction_coefficient, viscous_friction "
                "and shaft_grip, all three",
                "1: the world's"});
    v.quantity("puncture_force_scale", puncture_force_scale, Dimension::kDimensionless, Bounds::non_negative(),
               {"the controller's insertion.puncture_force over the world's", "1: the world's"});
    v.quantity("cutting_force_scale", cutting_force_scale, Dimension::kDimensionless, Bounds::non_negative(),
               {"the controller's insertion.cutting_force over the world's", "1: the world's"});
  }
};

/// fcn / rfcn with an out-of-distribution guard (nn/input_guard.hpp, in the model file): when
/// the score of the network's input rises above 1 the fallback commands, for at least
/// hold_steps, until the score is below release again.
struct GuardConfig {
  bool enabled = false;
  std::string fallback = "obj-constraint";  // obj-constraint | iso-constraint
  double release = 0.8;                     // the score the network gets its steps back under
  int hold_steps = 25;                      // control steps the fallback keeps at least

  void visit_fields(ConfigVisitor& v) {
    v.flag("enabled", enabled,
           {"fcn / rfcn: score every step's network input against the model file's guard (its training data) and "
            "hand the step to the fallback above 1; the model file must hold a guard (needlesteer train writes one)",
            "chosen: off (the paper's controllers); the *-guarded variants: on"});
    v.choice("fallback", fallback, {"obj-constraint", "iso-constraint"},
             {"the controller that commands while the network's input is outside what it knows (with "
              "controller.obj / controller.iso and the weights)",
              "chosen: obj-constraint (its step is the cheaper of the two)"});
    v.quantity("release", release, Dimension::kDimensionless, Bounds{0.0, 1.0, true, false},
               {"hysteresis: the network commands again once the score is below this (and hold_steps have passed)",
                "chosen: 0.8"});
    v.integer("hold_steps", hold_steps, Bounds::at_least(1),
              {"the fewest control steps the fallback commands once it took over (no hand-over every other step)",
               "chosen: 25 (0.5 s at 50 Hz)"});
  }
};

struct ControllerConfig {
  std::string kind = "open-loop";  // open-loop | obj-constraint | iso-constraint | fcn | rfcn
  ObjectiveWeights weights;
  double look_ahead = 20e-3;  // m: theta_1 aims at the path this far beyond the tip (0: the tangent)
  IsoConstraintConfig iso;
  ObjConstraintConfig obj;
  std::string model;                   // fcn / rfcn: the .nsmodel file, relative to the study file's folder
  GuardConfig guard;                   // fcn / rfcn: the out-of-distribution guard and its fallback
  InternalModelConfig internal_model;  // iso / obj: the controller's model of the world

  void visit_fields(ConfigVisitor& v) {
    v.choice("kind", kind, {"open-loop", "obj-constraint", "iso-constraint", "fcn", "rfcn"},
             {"controller: open-loop pushes the base along the initial needle axis at the target speed; "
              "obj-constraint linearizes the objectives in the constraint problem (ref. [19]); "
              "iso-constraint differentiates 12 perturbed steps (ref. [20], eq. 10); "
              "fcn / rfcn: the learned inverse model of controller.model (the paper's method, III.B)"});
    visit_section(v, "weights", weights, {"weights of the objective vector T (eq. 12)"});
    v.quantity("look_ahead", look_ahead, Dimension::kLength, Bounds::non_negative(),
               {"the controllers' theta_1 compares the tip direction with the direction from the tip to the "
                "trajectory point look_ahead beyond the tip's closest path point (pure pursuit) instead of the tangent "
                "there; 0: the paper's tangent (eq. 7). The stored theta_1 is always the paper's",
                "chosen: 20 mm (the tip cuts along its own axis, so one period's Jacobian barely sees a lateral tip "
                "offset; with the tangent alone an offset made at the puncture is never removed: "
                "docs/results/2026-12-15-controller-choices.md)"});
    visit_section(v, "iso", iso, {"iso-constraint settings (kind: iso-constraint)"});
    visit_section(v, "obj", obj, {"obj-constraint settings (kind: obj-constraint)"});
    v.text("model", model,
           {"fcn / rfcn: the trained model file (.nsmodel, made by `needlesteer train`; schema/model_format.md), "
            "relative to the study file's folder; its architecture must be kind's"});
    visit_section(v, "guard", guard,
                  {"fcn / rfcn: the out-of-distribution guard of the network's input and the controller that takes "
                   "over above it"});
    visit_section(v, "internal_model", internal_model,
                  {"iso-constraint / obj-constraint (also as dataset.label_with): the controller's own model of the "
                   "tissue and the insertion as factors on the world's values; its state is synchronized from the "
                   "world's at every control step and its probes / linearization run on it (a surgeon's model never "
                   "matches the patient). A learned controller's model is its training data: vary the world instead "
                   "(studies/mismatch_gel.yaml)"});
  }
};

/// When a trial ends (docs/model.md#scenarios). A trial is done when the tip has been inserted
/// trajectory.length along the path, or when the virtual target has reached the end of the
/// trajectory and `settle_time` has passed since (a controller that lags still ends), or after
/// `max_steps` control steps (0: automatic, twice the steps the target needs plus the settle time).
struct RunConfig {
  double settle_time = 1.0;  // s after the virtual target reached the end of the trajectory
  int max_steps = 0;         // step cap (0: automatic)

  void visit_fields(ConfigVisitor& v) {
    v.quantity("settle_time", settle_time, Dimension::kTime, Bounds::non_negative(),
               {"time the controller gets after the virtual target reached the trajectory's end", "chosen: 1 s"});
    v.integer("max_steps", max_steps, Bounds::at_least(0),
              {"control step cap (0: automatic, twice (length / target_speed + settle_time) / dt)"});
  }
};

/// Learning samples (paper III.A): a dataset study records, at every `every`-th control step,
/// the controller's input (EEF pose, T) and its Delta X into the `sample` table.
struct DatasetConfig {
  bool record = false;
  int every = 1;
  std::string label_with = "self";  // self | iso-constraint | obj-constraint

  void visit_fields(ConfigVisitor& v) {
    v.flag("record", record,
           {"store a learning sample (EEF pose, T, the controller's Delta X; eq. 11-13) per control step in the "
            "sample table, for `needlesteer train`"});
    v.integer("every", every, Bounds::at_least(1),
              {"store the sample of every N-th control step (N > 1 thins a dataset; consecutive steps are close)",
               "chosen: 1 (the training file can thin or subsample: data.every, data.max_samples)"});
    v.choice("label_with", label_with, {"self", "iso-constraint", "obj-constraint"},
             {"who labels the samples: self, the study's controller (its commands are the labels: behaviour "
              "cloning); iso-constraint / obj-constraint, that expert is asked at every step what it would command "
              "in the state the study's controller reached, and its answer is the label while the study's "
              "controller (e.g. a learned fcn) drives (expert relabelling, DAgger); the sample table keeps the "
              "executed command beside the label (exec_dx..exec_drz). The expert uses controller.weights, "
              "controller.look_ahead and its own section (controller.iso / controller.obj)",
              "chosen: self (the paper's dataset: the expert drives and labels)"});
  }
};

struct RecordConfig {
  int every = 1;         // record every N-th control step (the last step is always kept)
  int shape_every = 50;  // needle shape every N-th step (0: never)

  void visit_fields(ConfigVisitor& v) {
    v.integer("every", every, Bounds::at_least(1),
              {"store every N-th step of the time series (the last is always stored)"});
    v.integer("shape_every", shape_every, Bounds::at_least(0), {"store the needle shape every N-th step (0: never)"});
  }
};

}  // namespace needlesteer::control
