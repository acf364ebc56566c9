#pragma once
#include "core/layers.hpp"
// Everything one trial of one variant needs: the resolved study minus study-level settings.
// The YAML layout of a study mirrors this struct (study/ adds `study:` and `variants:`).
#include "control/controller_config.hpp"
#include "core/config.hpp"
#include "core/parameter_draw.hpp"
#include "fem/needle_config.hpp"
#include "robot/robot_config.hpp"
#include "scene/scene_config.hpp"
#include "sim/insertion_config.hpp"
#include "sim/sim_config.hpp"

namespace needlesteer::control {

struct TrialConfig {
  TissueConfig tissue;
  NeedleConfig needle;
  NeedleStartConfig start;
  TrajectoryConfig trajectory;
  TargetConfig targets;
  SimConfig simulation;
  InsertionConfig insertion;
  RobotConfig robot;
  ControllerConfig controller;
  RunConfig run;
  RecordConfig record;
  DatasetConfig dataset;
  /// Keys drawn per trial (`{uniform: [a, b]}` where a number stands): the fields above hold a
  /// placeholder for them until the runner draws a trial's values (study/drawn_program.hpp).
  ParameterDraws draws;

  void visit_fields(ConfigVisitor& v) {
    v.parameter_draws(draws);
    visit_section(v, "tissue", tissue, {"the tissue body"});
    visit_section(v, "needle", needle, {"the needle (beam FEM)"});
    visit_section(v, "start", start, {"where and how the needle starts"});
    visit_section(v, "trajectory", trajectory, {"the trajectory the tip follows"});
    visit_section(v, "targets", targets, {"how trial targets are sampled"});
    visit_section(v, "simulation", simulation, {"time stepping and solvers"});
    visit_section(v, "insertion", insertion, {"needle-tissue coupling"});
    visit_section(v, "robot", robot, {"the robot holding the needle"});
    visit_section(v, "controller", controller, {"the steering controller"});
    visit_section(v, "run", run, {"when a trial ends"});
    visit_section(v, "record", record, {"what is stored per step"});
    visit_section(v, "dataset", dataset, {"learning samples for `needlesteer train` (a dataset study)"});
  }
};

}  // namespace needlesteer::control
