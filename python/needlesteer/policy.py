"""Learned policies in Python (docs/python.md): the .nsmodel file (schema/model_format.md) read
with NumPy, and what the fcn / rfcn controllers do with a network's output
(src/control/learned_controller.cpp), so a network trained in Python steers the environment as
the C++ controller would.

    from needlesteer.policy import NumpyPolicy
    policy = NumpyPolicy("models/gel_fcn.nsmodel", env.trial.step_limits)
    obs, info = env.reset(seed=0)            # env built with layout=policy.layout
    obs, *_ = env.step(policy(obs))
"""
import json
import struct

import numpy as np

LAYOUT_OF_SIZE = {14: "paper", 21: "needle-frame", 24: "needle-frame-ref"}


def load_nsmodel(path):
    """(header, tensors): the JSON header and every tensor as a NumPy array (float32 weights, float64 scalers)."""
    raw = open(path, "rb").read()
    if raw[:8] != b"NSMODEL\0":
        raise ValueError(f"{path}: not a needlesteer model file (magic)")
    _, hlen = struct.unpack_from("<II", raw, 8)
    header = json.loads(raw[16:16 + hlen])
    payload = raw[16 + hlen:]
    tensors = {}
    for t in header["tensors"]:
        dt = np.float32 if t["dtype"] == "float32" else np.float64
        tensors[t["name"]] = np.frombuffer(payload, dt, int(np.prod(t["shape"])), t["offset"]).reshape(t["shape"])
    return header, tensors


def so3_exp(w):
    """Rotation matrix of a rotation vector (core/pose.cpp's so3_exp)."""
    w = np.asarray(w, dtype=np.float64)
    th2 = float(w @ w)
    W = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if th2 < 1e-16:
        return np.eye(3) + W + 0.5 * W @ W
    th = np.sqrt(th2)
    return np.eye(3) + (np.sin(th) / th) * W + ((1.0 - np.cos(th)) / th2) * (W @ W)


def to_world(layout, obs, delta_layout):
    """A network's Delta X in `layout`'s frame -> world (nn/input_layout.cpp output_from_layout)."""
    d = np.asarray(delta_layout, dtype=np.float64)
    if layout == "paper":
        return d.copy()
    R = so3_exp(obs[3:6])
    return np.concatenate([R @ d[:3], R @ d[3:]])


def to_layout(layout, obs, delta_world):
    """World Delta X -> `layout`'s output frame (nn/input_layout.cpp output_to_layout): a label's row."""
    d = np.asarray(delta_world, dtype=np.float64)
    if layout == "paper":
        return d.copy()
    Rt = so3_exp(obs[3:6]).T
    return np.concatenate([Rt @ d[:3], Rt @ d[3:]])


def finish_command(obs, delta_world, step_limits):
    """What the learned controllers send: the roll about the needle axis removed, then each part
    clamped to the robot's step (control/controller.cpp limit_increment). obs: any layout (its
    first 6 are the EEF pose); step_limits: Trial.step_limits (m, rad per step)."""
    d = np.array(delta_world, dtype=np.float64)
    axis = so3_exp(obs[3:6])[:, 0]
    d[3:] -= (d[3:] @ axis) * axis
    max_lin, max_ang = step_limits
    lin, ang = np.linalg.norm(d[:3]), np.linalg.norm(d[3:])
    if lin > max_lin:
        d[:3] *= max_lin / lin
    if ang > max_ang:
        d[3:] *= max_ang / ang
    return d


class NumpyPolicy:
    """An .nsmodel network evaluated with NumPy (float32, as the C++ forward pass): obs -> Delta X (world)."""

    def __init__(self, path, step_limits):
        self.header, self.tensors = load_nsmodel(path)
        arch = self.header["architecture"]
        self.kind = arch["kind"]
        self.layout = LAYOUT_OF_SIZE[arch["input_size"]]
        self.step_limits = step_limits
        t = self.tensors
        if self.kind == "fcn":
            self.layers = [(t[f"hidden.{k}.weight"], t[f"hidden.{k}.bias"]) for k in range(len(arch["hidden"]))]
        else:
            self.layers = [(t["inp.weight"], t["inp.bias"])]
            self.blocks = [((t[f"blocks.{k}.fc1.weight"], t[f"blocks.{k}.fc1.bias"]),
                            (t[f"blocks.{k}.fc2.weight"], t[f"blocks.{k}.fc2.bias"])) for k in range(arch["blocks"])]

    def network(self, z):
        """The network on standardized float32 inputs."""
        x = np.asarray(z, dtype=np.float32)
        for w, b in self.layers:
            x = np.maximum(w @ x + b, 0)
        if self.kind == "rfcn":
            for (w1, b1), (w2, b2) in self.blocks:
                x = np.maximum(x + (w2 @ np.maximum(w1 @ x + b1, 0) + b2), 0)
        return self.tensors["out.weight"] @ x + self.tensors["out.bias"]

    def __call__(self, obs):
        t = self.tensors
        z = (np.asarray(obs, dtype=np.float64) - t["input_mean"]) / t["input_scale"]
        y = self.network(z).astype(np.float64)
        delta = t["output_mean"] + t["output_scale"] * y
        return finish_command(obs, to_world(self.layout, obs, delta), self.step_limits)
