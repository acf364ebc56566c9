#pragma once
#include "core/layers.hpp"
// Time stepping, linear solvers and the constraint solver (paper II, docs/model.md#time-step).
// Owned by the sim layer: add fields here (with visit_fields entries) as the solver grows.
#include <string>

#include "core/config.hpp"

namespace needlesteer::sim {

/// simulation.free_motion (the order is its names): auto picks pcg or factorized by mesh size.
enum class FreeMotion { kAuto, kPcg, kFactorized };
/// simulation.background_refactor (the order is its names): auto turns it on by mesh size.
enum class BackgroundRefactor { kAuto, kOn, kOff };

struct SimConfig {
  double dt = 0.02;                    // s (50 Hz, paper IV.B; "0.02 ms" in the paper is a typo)
  int newton_iterations = 1;           // linearized implicit Euler = 1
  Vec3 gravity{0.0, 0.0, 0.0};         // m/s^2
  std::string linear_solver = "auto";  // auto | eigen-ldlt | cholmod-simplicial | cholmod-supernodal
  int gs_max_iterations = 1000;        // projected Gauss-Seidel cap (SOFA default)
  double gs_tolerance = 1e-8;          // PGS convergence on the largest force change (N)
  // Tissue factorization reuse (fem/tissue_system.hpp, TissueSolverOptions).
  int refactor_every = 50;                    // steps between tissue refactorizations (1: exact)
  double refactor_rotation_threshold = 0.05;  // rad: refactor when an element rotated more since
  double pcg_tolerance = 1e-10;               // relative residual of the free-motion PCG
  int pcg_max_iterations = 100;
  FreeMotion free_motion = FreeMotion::kAuto;                          // fem/tissue_system.hpp
  BackgroundRefactor background_refactor = BackgroundRefactor::kAuto;  // fem/tissue_system.hpp
  int refactor_lag = 40;  // steps from a background refactorization's start to its switch-in

  void visit_fields(ConfigVisitor& v) {
    v.quantity("dt", dt, Dimension::kTime, Bounds::positive(), {"time step = control period", "paper IV.B: 50 Hz"});
    v.integer("newton_iterations", newton_iterations, Bounds::at_least(1),
              {"Newton iterations per step (1: SOFA's linearized implicit Euler)", "SOFA EulerImplicitSolver"});
    v.vector3("gravity", gravity, Dimension::kAcceleration,
              {"gravity (off by default: the tissue starts at rest, undeformed)"});
    v.choice("linear_solver", linear_solver, {"auto", "eigen-ldlt", "cholmod-simplicial", "cholmod-supernodal"},
             {"sparse direct solver of the tissue systems (auto: chosen by size, see bench/)"});
    v.integer("gs_max_iterations", gs_max_iterations, Bounds::at_least(1),
              {"projected Gauss-Seidel iteration cap", "SOFA GenericConstraintSolver: 1000"});
    v.quantity("gs_tolerance", gs_tolerance, Dimension::kDimensionless, Bounds::positive(),
               {"projected Gauss-Seidel tolerance on the largest relative force change"});
    v.integer("refactor_every", refactor_every, Bounds::at_least(1),
              {"tissue system: steps between numeric refactorizations (1: exact, every step); in between, "
               "free motion is solved by PCG preconditioned with the last factorization",
               "chosen: 50, factorization reuse as in Zeng 2022 (docs/references.md#sofa); timings: "
               "docs/results/2026-12-15-benchmarks.md"});
    v.quantity(
        "refactor_rotation_threshold", refactor_rotation_threshold, Dimension::kAngle, Bounds::positive(),
        {"tissue system: also refactor when an element has rotated by more than this since the last factorization"});
    v.quantity("pcg_tolerance", pcg_tolerance, Dimension::kDimensionless, Bounds::positive(),
               {"tissue free motion: PCG relative residual tolerance"});
    v.integer("pcg_max_iterations", pcg_max_iterations, Bounds::at_least(1),
              {"tissue free motion: PCG iteration cap (not converging: the trial diverges)"});
    enum_choice(v, "free_motion", free_motion, {"auto", "pcg", "factorized"},
                {"tissue free motion between refactorizations: pcg solves the current system to pcg_tolerance "
                 "(preconditioned by the last factorization); factorized takes the last factorization's solve (one "
                 "solve a step, the system assembled only to refactorize: a frozen-tangent implicit Euler step, exact "
                 "forces, so the same equilibria); auto: pcg below 2000 free tissue nodes, factorized from there",
                 "chosen: auto (the factorized solve keeps large meshes inside the period: "
                 "docs/results/2026-12-18-mesh-size.md; the shipped studies' meshes are below 2000 free nodes, so "
                 "their results are the pcg ones)"});
    enum_choice(v, "background_refactor", background_refactor, {"auto", "on", "off"},
                {"tissue refactorization on another thread: the factorization due at step k is made while the "
                 "steps go on and is switched in at step k + refactor_lag (a fixed step: the results do not depend "
                 "on the thread's timing); off: made in the step that needs it. auto: on from 2000 free tissue "
                 "nodes (where one factorization costs several steps), and off with refactor_every 1",
                 "chosen: auto (timings: docs/results/2026-12-25-background-refactorization.md; the shipped "
                 "studies' meshes are below 2000 free nodes, so their results are unchanged)"});
    v.integer("refactor_lag", refactor_lag, Bounds::at_least(1),
              {"steps from the start of a background refactorization to the step that switches it in (the "
               "step waits for it there if it is not done)",
               "chosen: 40 (the background thread yields to the steps: a 14.4k-tet factorization then ends in "
               "about 30 of their steps where they share one core)"});
  }
};

}  // namespace needlesteer::sim
