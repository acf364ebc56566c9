#pragma once
#include "core/layers.hpp"
// Which robot moves the needle base and how (docs/model.md#robot, docs/references.md#ur3e).
// Owned by the robot layer.
#include <string>

#include "core/config.hpp"

namespace needlesteer::robot {

/// The UR3e arm and its FZI-style Cartesian motion controller (docs/references.md#fzi-cartesian_controllers).
struct Ur3eConfig {
  // Controller (FZI cartesian_motion_controller).
  double controller_rate = 500.0;  // Hz: the driver / controller update rate
  int iterations = 10;             // internal forward-dynamics iterations per controller update
  double internal_period = 0.02;   // s: fixed internal simulation period of the virtual model
  double error_scale = 1.0;        // scales the PD wrench
  double p_translation = 1.0;      // N/m on the position error
  double p_rotation = 0.5;         // N m/rad on the rotation error
  double d_translation = 0.0;      // N s/m on the position error rate
  double d_rotation = 0.0;         // N m s/rad on the rotation error rate
  double damping = 0.9;            // virtual joint velocity kept per internal iteration
  double link_mass = 0.1;          // kg: virtual mass of each moving link but the last
  double eef_mass = 1.0;           // kg: virtual mass of the last link
  double eef_inertia = 1.0;        // kg m^2: virtual inertia (diagonal) of the last link
  // Arm and communication.
  double latency = 0.02;             // s: command delay (ROS 2 + controller)
  double repeatability = 3e-5;       // m: pose noise bound (UR3e +-0.03 mm); 0 disables
  double joint_speed_scale = 1.0;    // fraction of the UR3e joint speed limits the arm may use
  double min_singular_value = 1e-3;  // smallest singular value of the EEF Jacobian (m) allowed
  // Registration: robot base pose in the simulation frame, and the tool (flange -> EEF).
  std::string mounting = "auto";      // auto | fixed
  Vec3 base_position{0.0, 0.0, 0.0};  // m, sim frame (mounting: fixed)
  Vec3 base_rotation{0.0, 0.0, 0.0};  // rad, rotation vector sim <- base (mounting: fixed)
  Vec3 tool_position{0.0, 0.0, 0.0};  // m, EEF origin in the flange frame
  Vec3 tool_rotation{0.0, 0.0, 0.0};  // rad, rotation vector flange <- EEF

  void visit_fields(ConfigVisitor& v) {
    v.quantity("controller_rate", controller_rate, Dimension::kFrequency, Bounds::positive(),
               {"Cartesian motion controller update rate", "docs/references.md: UR driver 500 Hz"});
    v.integer("iterations", iterations, Bounds::at_least(1),
              {"internal forward-dynamics iterations per controller update", "docs/references.md: FZI default 10"});
    v.quantity("internal_period", internal_period, Dimension::kTime, Bounds::positive(),
               {"fixed internal period of the virtual model", "docs/references.md: FZI 0.02 s"});
    v.quantity("error_scale", error_scale, Dimension::kDimensionless, Bounds::positive(),
               {"scale of the PD wrench", "docs/references.md: FZI default 1"});
    v.quantity("p_translation", p_translation, Dimension::kStiffness, Bounds::non_negative(),
               {"proportional gain on the position error (N/m)", "docs/references.md: FZI UR config 1.0"});
    v.quantity("p_rotation", p_rotation, Dimension::kDimensionless, Bounds::non_negative(),
               {"proportional gain on the rotation error (N m/rad)", "docs/references.md: FZI UR config 0.5"});
    v.quantity("d_translation", d_translation, Dimension::kDamping, Bounds::non_negative(),
               {"derivative gain on the position error (N s/m)", "FZI default 0"});
    v.quantity("d_rotation", d_rotation, Dimension::kDimensionless, Bounds::non_negative(),
               {"derivative gain on the rotation error (N m s/rad)", "FZI default 0"});
    v.quantity("damping", damping, Dimension::kDimensionless, Bounds::closed(0.0, 1.0),
               {"fraction of the virtual joint velocity kept per internal iteration", "docs/references.md: FZI 0.9"});
    v.quantity("link_mass", link_mass, Dimension::kMass, Bounds::positive(),
               {"virtual mass of each moving link but the last", "docs/references.md: FZI 0.1 kg"});
    v.quantity("eef_mass", eef_mass, Dimension::kMass, Bounds::positive(),
               {"virtual mass of the last link", "docs/references.md: FZI 1 kg"});
    v.quantity("eef_inertia", eef_inertia, Dimension::kDimensionless, Bounds::positive(),
               {"virtual inertia of the last link, diagonal (kg m^2)", "docs/references.md: FZI I = diag(1,1,1)"});
    v.quantity("latency", latency, Dimension::kTime, Bounds::non_negative(),
               {"command latency (delay line, ROS 2 + controller)", "issue 4: 10-100 ms"});
    v.quantity("repeatability", repeatability, Dimension::kLength, Bounds::non_negative(),
               {"bound of the EEF position noise (normal, sigma = bound / 3, clipped to the bound, per control step)",
                "docs/references.md: UR3e +-0.03 mm"});
    v.quantity(
        "joint_speed_scale", joint_speed_scale, Dimension::kDimensionless, Bounds{0.0, 1.0, true, false},
        {"fraction of the UR3e joint speed limits (180 deg/s joints 1-3, 360 deg/s joints 4-6)", "docs/references.md"});
    v.quantity("min_singular_value", min_singular_value, Dimension::kLength, Bounds::non_negative(),
               {"a configuration whose EEF Jacobian has a smaller singular value is singular (the trial diverges)"});
    v.choice("mounting", mounting, {"auto", "fixed"},
             {"auto: the base is placed so that the initial EEF pose is reached at the home joints "
              "(0, -90, 90, -90, -90, 0) deg; fixed: base_position / base_rotation"});
    v.vector3("base_position", base_position, Dimension::kLength,
              {"robot base origin in the simulation frame (mounting: fixed)"});
    v.vector3("base_rotation", base_rotation, Dimension::kAngle,
              {"robot base orientation in the simulation frame, rotation vector (mounting: fixed)"});
    v.vector3("tool_position", tool_position, Dimension::kLength, {"EEF (needle base) origin in the flange frame"});
    v.vector3("tool_rotation", tool_rotation, Dimension::kAngle,
              {"EEF orientation in the flange frame, rotation vector"});
  }
};

struct RobotConfig {
  std::string kind = "ideal";      // ideal | ur3e
  double max_linear_speed = 5e-3;  // m/s (docs/references.md: the paper's 0.05 cm/s cannot follow 2 mm/s)
  double max_angular_speed = 0.2;  // rad/s (paper IV.B)
  Ur3eConfig ur3e;

  void visit_fields(ConfigVisitor& v) {
    v.choice("kind", kind, {"ideal", "ur3e"},
             {"robot model: ideal (reaches the command within speed limits) or UR3e dynamics"});
    v.quantity("max_linear_speed", max_linear_speed, Dimension::kVelocity, Bounds::positive(),
               {"EEF translation speed limit towards the command (both kinds)",
                "docs/references.md: 5 mm/s so a 2 mm/s target can be followed"});
    v.quantity("max_angular_speed", max_angular_speed, Dimension::kAngularVelocity, Bounds::positive(),
               {"EEF rotation speed limit towards the command (both kinds)", "paper IV.B: 0.2 rad/s"});
    visit_section(v, "ur3e", ur3e,
                  {"UR3e arm, Cartesian motion controller, latency, noise, registration (kind: ur3e)"});
  }
};

}  // namespace needlesteer::robot
