// Robot tracking and cost (issue 4). Prints, before the timings, the tracking lag and error of
// the UR3e (default settings unless stated) for a 2 mm/s insertion and a 12 mm / 4 s
// respiration-like motion (Lujan cos^2, peak-to-peak 12 mm), then times one 50 Hz robot update.
//   build/<dir>/bench/robot_tracking_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "robot/robot.hpp"
#include "robot/tracking.hpp"
#include "robot/ur3e_kinematics.hpp"

namespace needlesteer::control {
namespace {

constexpr double kDt = 0.02;                                                // 50 Hz
const Pose kStart{Vec3(0.0, 0.0, 0.0), so3_exp(Vec3(0.0, M_PI / 2, 0.0))};  // needle along +x

Pose insertion(double t) {  // 2 mm/s along the needle axis
  Pose p = kStart;
  p.p += kStart.R.col(2) * 2e-3 * std::max(t, 0.0);
  return p;
}

Pose respiration(double t) {  // Lujan: z(t) = -b cos^2(pi t / tau), b = 12 mm, tau = 4 s
  Pose p = kStart;
  const double c = std::cos(M_PI * std::max(t, 0.0) / 4.0);
  p.p.z() += 12e-3 * (1.0 - c * c);
  return p;
}

RobotConfig ur3e(double latency, double max_linear_speed = 5e-3) {
  RobotConfig c;
  c.kind = "ur3e";
  c.ur3e.latency = latency;
  c.max_linear_speed = max_linear_speed;
  return c;
}

void print_row(const char* name, const RobotConfig& c, const PoseReference& ref, double duration, double settle) {
  auto robot = make_robot(c);
  const TrackingStats s = track_reference(*robot, ref, duration, kDt, settle);
  std::printf("| %-44s | %6.0f | %7.3f | %7.3f | %7.3f |\n", name, s.lag * 1e3, s.rms_error * 1e3, s.max_error * 1e3,
              s.rms_after_lag * 1e3);
}

void print_tracking_table() {
  std::printf("Tracking at 50 Hz (errors over the steady part; UR3e noise +-0.03 mm on, seed 1)\n");
  std::printf("| %-44s | lag ms | rms mm  | max mm  | rms-lag |\n", "robot / motion");
  std::printf("|---|---|---|---|---|\n");
  RobotConfig ideal;
  print_row("ideal, insertion 2 mm/s", ideal, insertion, 50.0, 5.0);
  print_row("ideal, respiration 12 mm/4 s", ideal, respiration, 16.0, 4.0);
  print_row("ur3e defaults (20 ms), insertion 2 mm/s", ur3e(0.02), insertion, 50.0, 5.0);
  print_row("ur3e defaults (20 ms), respiration 12 mm/4 s", ur3e(0.02), respiration, 16.0, 4.0);
  for (const double latency : {0.0, 0.02, 0.05, 0.1}) {
    char name[96];
    std::snprintf(name, sizeof name, "ur3e %3.0f ms, 20 mm/s limit, respiration", latency * 1e3);
    print_row(name, ur3e(latency, 20e-3), respiration, 16.0, 4.0);
  }
  for (const double latency : {0.0, 0.1}) {
    char name[96];
    std::snprintf(name, sizeof name, "ur3e %3.0f ms, insertion 2 mm/s", latency * 1e3);
    print_row(name, ur3e(latency), insertion, 50.0, 5.0);
  }
  std::printf("(lag: time shift that best aligns the actual with the reference; rms-lag: rms left after it)\n\n");
}

void robot_update(benchmark::State& state, const RobotConfig& c) {
  auto robot = make_robot(c);
  robot->reset(kStart, 1);
  int k = 0;
  for (auto _ : state) {
    const double t = k * kDt;
    robot->command(insertion(t), t);
    robot->advance(kDt);
    benchmark::DoNotOptimize(robot->actual_pose());
    if (++k == 2500) {  // 50 s = one 10 cm insertion; start over
      state.PauseTiming();
      robot->reset(kStart, 1);
      k = 0;
      state.ResumeTiming();
    }
  }
}

void BM_IdealUpdate50Hz(benchmark::State& state) { robot_update(state, RobotConfig{}); }
void BM_Ur3eUpdate50Hz(benchmark::State& state) { robot_update(state, ur3e(0.02)); }

void BM_Ur3eIkNearest(benchmark::State& state) {
  const Vec6 q = ur3e::home_joints();
  const Pose x = ur3e_flange_pose(q);
  for (auto _ : state) benchmark::DoNotOptimize(ur3e_ik_nearest(x, q));
}

BENCHMARK(BM_IdealUpdate50Hz);
BENCHMARK(BM_Ur3eUpdate50Hz)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Ur3eIkNearest);

}  // namespace
}  // namespace needlesteer::control

int main(int argc, char** argv) {
  needlesteer::control::print_tracking_table();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
