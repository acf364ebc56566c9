#!/usr/bin/env python3
"""Environment steps per second on one core (docs/python.md#throughput), the bench row of issue 31.

    PYTHONPATH=build/release/python taskset -c 0 python3 python/bench/env_throughput.py

Rows, on the default gel (studies/gel_straight.yaml, full-length trajectories):
  own controller  env.step(None): the fcn variant's own controller (the shipped gel FCN) commands;
  external action env.step(a): a fixed Delta X from Python, the trajectory's target speed along
                  the initial needle axis (what open-loop commands), the step prepared after the
                  command (no controller, no base-response columns);
  C++ loop        trial.run(): the same fcn trial stepped by a C++ loop (no Python per step).
Each row steps episodes (reset at their end) for --seconds and prints steps/s and us/step.
"""
import argparse
import os
import sys
import time

import numpy as np

import needlesteer
from needlesteer.gym import NeedleSteerEnv
from needlesteer.policy import so3_exp


def timed(fn, seconds):
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        steps += fn()
    return steps, time.perf_counter() - start


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--study", default=os.path.join(needlesteer.source_dir, "studies", "gel_straight.yaml"))
    p.add_argument("--variant", default="fcn")
    p.add_argument("--seconds", type=float, default=5.0)
    args = p.parse_args()
    env = NeedleSteerEnv(args.study, variant=args.variant)
    env.reset(options={"trial": 0})
    speed = float(env.study.variant_yaml(args.variant).split("target_speed:")[1].split()[0])  # m/s
    axis = so3_exp(env.trial.eef_pose[3:])[:, 0]
    action = np.concatenate([speed * env.trial.dt * axis, np.zeros(3)])

    def episode(act):
        def run():
            env.reset(seed=None)
            n = 0
            while True:
                n += 1
                _, _, terminated, truncated, _ = env.step(act)
                if terminated or truncated:
                    return n
        return run

    def cxx_loop():
        t = env.study.trial(args.variant, 0)
        return len(t.run())

    rows = [("own controller  env.step(None)", episode(None)), ("external action env.step(a)", episode(action)),
            ("C++ loop        trial.run()", cxx_loop)]
    print(f"# {args.study} variant {args.variant}, {os.cpu_count()} cpus visible, affinity "
          f"{sorted(os.sched_getaffinity(0))}", file=sys.stderr)
    for name, fn in rows:
        fn()  # warm up (the model is built once per variant)
        steps, secs = timed(fn, args.seconds)
        print(f"{name:34s} {steps / secs:8.0f} steps/s  {1e6 * secs / steps:7.1f} us/step  ({steps} steps)")


if __name__ == "__main__":
    main()
