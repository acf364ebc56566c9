#!/usr/bin/env python3
"""Behaviour cloning in PyTorch from needlesteer.dataset, the policy driving the environment, and
the network brought back to the C++ side with `needlesteer train --import` (docs/python.md).

    needlesteer study studies/dataset_gel.yaml                       # the expert's insertions
    PYTHONPATH=build/release/python python3 examples/behaviour_cloning.py --epochs 5
    build/release/needlesteer train studies/train_gel_fcn.yaml --import results/bc_python.pt

The rows, split and scalers are the training file's (studies/train_gel_fcn.yaml: its data:
section, train.seed and network.layout), so the network trains on exactly what
`needlesteer train` would; the architecture is the file's network (FCN 256 x 3 by default).
Needs PyTorch (Debian: python3-torch); the tests of the module do not.
"""
import argparse
import os
import time

import numpy as np
import torch
import torch.nn as nn

import needlesteer
from needlesteer.gym import NeedleSteerEnv
from needlesteer.policy import finish_command, to_world

ROOT = needlesteer.source_dir


class FCN(nn.Module):
    """schema/model_format.md's FCN; the scalers ride along as float64 buffers (train --import reads them)."""

    def __init__(self, hidden, n_in, scalers):
        super().__init__()
        sizes = (n_in,) + tuple(hidden)
        self.hidden = nn.ModuleList(nn.Linear(a, b) for a, b in zip(sizes[:-1], sizes[1:]))
        self.out = nn.Linear(sizes[-1], 6)
        for name, value in scalers.items():
            self.register_buffer(name, torch.tensor(value, dtype=torch.float64))

    def forward(self, x):
        for layer in self.hidden:
            x = torch.relu(layer(x))
        return self.out(x)


def train(net, data, validation, epochs, batch, lr, seed):
    torch.manual_seed(seed)
    x, y = torch.from_numpy(data.scaled_inputs), torch.from_numpy(data.scaled_labels)
    xv, yv = torch.from_numpy(validation.scaled_inputs), torch.from_numpy(validation.scaled_labels)
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    for epoch in range(epochs):
        order = torch.randperm(len(x))
        for i in range(0, len(x), batch):
            idx = order[i:i + batch]
            opt.zero_grad()
            loss = nn.functional.mse_loss(net(x[idx]), y[idx])
            loss.backward()
            opt.step()
        with torch.no_grad():
            rmse = nn.functional.mse_loss(net(xv), yv).sqrt().item()
        print(f"epoch {epoch + 1}: validation RMSE (standardized) {rmse:.4f}")


def make_policy(net, data, layout, step_limits):
    """obs -> Delta X (world), as the fcn controller does with the network's output."""
    def policy(obs):
        z = torch.tensor((obs - data.input_mean) / data.input_scale, dtype=torch.float32)
        with torch.no_grad():
            y = net(z).double().numpy()
        return finish_command(obs, to_world(layout, obs, data.output_mean + data.output_scale * y), step_limits)
    return policy


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", default=os.path.join(ROOT, "studies", "train_gel_fcn.yaml"), help="training file")
    p.add_argument("--set", action="append", default=[], help="training-file override (key=value)")
    p.add_argument("--hidden", type=int, nargs="+", default=[256, 256, 256])
    p.add_argument("--epochs", type=int, default=5)
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--study", default=os.path.join(ROOT, "studies", "gel_straight.yaml"), help="evaluation study")
    p.add_argument("--trials", type=int, default=3, help="evaluation episodes")
    p.add_argument("--out", default=os.path.join(ROOT, "results", "bc_python.pt"))
    args = p.parse_args()
    torch.set_num_threads(max(1, os.cpu_count() or 1))  # load_study pins OMP to 1 thread for the simulator

    data = needlesteer.dataset(train=args.train, set=args.set, split="train")
    validation = needlesteer.dataset(train=args.train, set=args.set, split="validation")
    print(f"{len(data)} training rows, {len(validation)} validation rows, layout {data.layout}")
    scalers = {k: getattr(data, k) for k in ("input_mean", "input_scale", "output_mean", "output_scale")}
    net = FCN(args.hidden, data.inputs.shape[1], scalers)
    train(net, data, validation, args.epochs, args.batch, args.lr, seed=data.seed)

    env = NeedleSteerEnv(args.study, variant="fcn", layout=data.layout)
    policy = make_policy(net.eval(), data, data.layout, env.trial.step_limits)
    for episode in range(args.trials):
        obs, info = env.reset(options={"trial": episode})
        start, done = time.perf_counter(), False
        while not done:
            obs, reward, terminated, truncated, info = env.step(policy(obs))
            done = terminated or truncated
        print(f"trial {episode}: {info['status']} after {info['step']} steps, end tip error "
              f"{1e3 * info.get('tip_error', float('nan')):.3f} mm ({time.perf_counter() - start:.1f} s)")

    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    torch.jit.script(net).save(args.out)
    print(f"saved {args.out}: needlesteer train {os.path.relpath(args.train)} --import {os.path.relpath(args.out)}")


if __name__ == "__main__":
    main()
