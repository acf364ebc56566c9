#pragma once
#include "test_namespaces.hpp"
// Objective probes for the inverse-controller tests: a rigid straight needle (analytic) and a
// real prepared simulator step (the small gel box of tests/sim).
#include <algorithm>
#include <memory>

#include "control/controller.hpp"
#include "control/insertion_trial.hpp"
#include "control/objectives.hpp"
#include "sim/sim_fixture.hpp"

namespace needlesteer::test {

/// A controller setup with dt 20 ms and the given speed limits (m/s, rad/s).
inline ControllerSetup setup_with(double max_lin, double max_ang) {
  ControllerSetup s;
  s.dt = 0.02;
  s.robot.max_linear_speed = max_lin;
  s.robot.max_angular_speed = max_ang;
  return s;
}

/// How much of the one-period reach a step uses: max(|dp| / (v dt), |dr| / (w dt)).
inline double reach(const Vec6& d, const ControllerSetup& s) {
  return std::max(d.head<3>().norm() / (s.robot.max_linear_speed * s.dt),
                  d.tail<3>().norm() / (s.robot.max_angular_speed * s.dt));
}

/// A rigid needle of length L held at the EEF pose, axis R e_x: T in closed form.
struct RigidNeedleProbe final : ObjectiveProbe {
  double length = 0.1;  // m
  ObjectiveReferences ref;

  Objectives evaluate(const Pose& eef) const override {
    const Vec3 axis = eef.R.col(0);
    const Vec3 nodes[2] = {eef.p, eef.p + length * axis};
    ObjectiveInputs in;
    in.target = ref.target;
    in.target_tangent = ref.target_tangent;
    in.needle = nodes;
    in.tip_direction = axis;
    in.base_direction = axis;
    in.entry_point = ref.entry_point;
    return compute_objectives(in);
  }
};

/// The small gel of tests/sim with the needle inserted `depth` along +x, its step prepared with
/// the base advancing; evaluate() finishes that step with another base pose (a copy, like the trial).
struct PreparedGelStep final : ObjectiveProbe {
  SmallInsertion setup;
  std::shared_ptr<const SimModel> model;
  std::unique_ptr<Simulator> sim;
  SimState state;
  Pose base;
  ObjectiveReferences ref;
  mutable SimState scratch;

  /// Inserts at 1 cm/s until the tip is `depth` inside the gel, then prepares the next step with
  /// the base still advancing (the shaft slides: the friction law is smooth there).
  explicit PreparedGelStep(double depth = 0.015) : model(setup.model()) {
    sim = std::make_unique<Simulator>(model);
    const double dt = setup.sim.dt, v = 0.01;
    state = sim->initial_state(setup.base_for_tip(-1e-3));
    int k = 1;
    for (; k < 2000 && state.needle.tip().x() < depth; ++k) sim->step(state, setup.base_for_tip(-1e-3 + v * dt * k));
    base = setup.base_for_tip(-1e-3 + v * dt * k);
    // References: a target ahead and off-axis, the x-axis as tangent, the entry point at x = 0.
    ref.target = Vec3(depth + 0.005, 0.002, -0.001);
    ref.target_tangent = Vec3(1.0, 0.1, 0.0);
    ref.entry_point = Vec3(0.0, 0.0005, 0.0);
    sim->prepare(state, base);
  }

  Objectives evaluate(const Pose& eef) const override {
    sim->finish(state, eef, scratch);
    return objectives_of(scratch);
  }
  Objectives evaluate_held(const Pose& eef) const override {
    sim->finish(state, eef, scratch, Simulator::ConstraintSet::kHoldSet);
    return objectives_of(scratch);
  }

  /// T of `s` against these references, as the trial computes it.
  Objectives objectives_of(const SimState& s) const { return InsertionRun::objectives_against(s, ref); }

  /// The controller's view of this prepared step.
  ControlContext context(const ObjectiveWeights& w) const {
    ControlContext ctx;
    ctx.step = state.step;
    ctx.t = state.t;
    ctx.dt = setup.sim.dt;
    ctx.eef = base;
    ctx.cmd = base;
    ctx.objectives = objectives_of(state);
    ctx.weighted = weighted_objectives(ctx.objectives, w);
    ctx.probe = this;
    ctx.sim = sim.get();
    ctx.state = &state;
    ctx.next = ref;
    return ctx;
  }
};

}  // namespace needlesteer::test
