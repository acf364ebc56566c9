#!/usr/bin/env python3
"""A DAgger loop written in Python (docs/python.md): the network drives, an inverse-FE expert
labels the states it reaches, the labels join the dataset, the network trains again.
studies/dagger.sh does the same with the CLI (study rounds with dataset.label_with, `train`).

    needlesteer study studies/dataset_gel.yaml                       # the expert's insertions
    PYTHONPATH=build/release/python python3 examples/dagger.py --rounds 3 --trials 10

Round 0 is behaviour cloning on the training file's rows (examples/behaviour_cloning.py). In
each round the network steers `--trials` trials of the study's fcn variant through
needlesteer.gym (its commands are env.step's actions) while dataset.label_with asks the expert,
in the state the network reached, what it would command: trial.sample["label"] after each step.
Those rows (the observation before the step, the expert's Delta X in the layout's frame) are
added, standardized with the training split's scalers, and the network trains on the aggregate.
Needs PyTorch (Debian: python3-torch).
"""
import argparse
import os

import numpy as np
import torch

import needlesteer
from behaviour_cloning import FCN, make_policy, train
from needlesteer.gym import NeedleSteerEnv
from needlesteer.policy import to_layout

ROOT = needlesteer.source_dir


class Rows:
    """Standardized float32 rows with the scalers of the training split (Dataset's attributes)."""

    def __init__(self, data, x, y):
        self.input_mean, self.input_scale = data.input_mean, data.input_scale
        self.output_mean, self.output_scale = data.output_mean, data.output_scale
        self.scaled_inputs = ((x - self.input_mean) / self.input_scale).astype(np.float32)
        self.scaled_labels = ((y - self.output_mean) / self.output_scale).astype(np.float32)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", default=os.path.join(ROOT, "studies", "train_gel_fcn.yaml"))
    p.add_argument("--set", action="append", default=[], help="training-file override (key=value)")
    p.add_argument("--study", default=os.path.join(ROOT, "studies", "gel_curved.yaml"))
    p.add_argument("--study-set", action="append", default=[], help="study override (key=value)")
    p.add_argument("--expert", default="obj-constraint", choices=["obj-constraint", "iso-constraint"])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--trials", type=int, default=10, help="trials steered per round")
    p.add_argument("--epochs", type=int, default=3)
    p.add_argument("--hidden", type=int, nargs="+", default=[256, 256, 256])
    p.add_argument("--out", default=os.path.join(ROOT, "results", "dagger_python.pt"))
    args = p.parse_args()
    torch.set_num_threads(max(1, os.cpu_count() or 1))

    data = needlesteer.dataset(train=args.train, set=args.set, split="train")
    validation = needlesteer.dataset(train=args.train, set=args.set, split="validation")
    layout = data.layout
    scalers = {k: getattr(data, k) for k in ("input_mean", "input_scale", "output_mean", "output_scale")}
    net = FCN(args.hidden, data.inputs.shape[1], scalers)
    print(f"round 0: behaviour cloning on {len(data)} rows")
    train(net, data, validation, args.epochs, 256, 1e-3, seed=data.seed)
    xs, ys = [data.inputs], [data.labels]

    env = NeedleSteerEnv(args.study, variant="fcn", layout=layout,
                         set=args.study_set + ["dataset.record=true", f"dataset.label_with={args.expert}"])
    for r in range(1, args.rounds + 1):
        policy = make_policy(net.eval(), data, layout, env.trial.step_limits)
        new_x, new_y, ends = [], [], []
        for i in range(args.trials):
            obs, info = env.reset(options={"trial": (r * args.trials + i) % env.study.trials})
            done = False
            while not done:
                before = obs
                obs, _, terminated, truncated, info = env.step(policy(obs))
                done = terminated or truncated
                if info["status"] in ("diverged", "failed"):
                    break
                new_x.append(before)
                new_y.append(to_layout(layout, before, env.trial.sample["label"]))  # the expert's Delta X
            ends.append(info.get("tip_error", np.nan))
        xs.append(np.array(new_x))
        ys.append(np.array(new_y))
        print(f"round {r}: the network ended {1e3 * np.nanmean(ends):.3f} mm from its targets on average; "
              f"+{len(new_x)} expert labels, {sum(len(x) for x in xs)} rows in all")
        train(net.train(), Rows(data, np.concatenate(xs), np.concatenate(ys)), validation, args.epochs, 256, 1e-3,
              seed=data.seed + r)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    torch.jit.script(net).save(args.out)
    print(f"saved {args.out}: needlesteer train {os.path.relpath(args.train)} --import {os.path.relpath(args.out)}")


if __name__ == "__main__":
    main()
