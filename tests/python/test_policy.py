"""The shipped gel FCN evaluated in Python (NumPy always; PyTorch, with schema/model_format.md's
loader, where torch is installed) and driving env.step gives the fcn variant's own trial within
1e-9 m at every step."""
import os

import numpy as np
import pytest

from conftest import ROOT, study_path

GEL = study_path("gel_straight.yaml")
SET = ["trajectory.length=6 mm", "run.settle_time=0.1 s"]
MODEL = os.path.join(ROOT, "models", "gel_fcn.nsmodel")


def own_errors(ns):
    return ns.load_study(GEL, set=SET, trials=1).trial("fcn", 0).run()


def drive(policy_fn, layout):
    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv(GEL, variant="fcn", layout=layout, set=SET, trials=1)
    obs, _ = env.reset(options={"trial": 0})
    errors = []
    while True:
        obs, _, terminated, truncated, info = env.step(policy_fn(obs))
        errors.append(info["tip_error"])
        if terminated or truncated:
            return errors, env


def test_numpy_fcn_drives_the_env_like_the_fcn_controller(ns):
    from needlesteer.policy import NumpyPolicy
    from needlesteer.gym import NeedleSteerEnv
    limits = NeedleSteerEnv(GEL, variant="fcn", set=SET, trials=1).trial.step_limits
    policy = NumpyPolicy(MODEL, limits)
    errors, env = drive(policy, policy.layout)
    own = own_errors(ns)
    assert len(errors) == len(own) and env.trial.status == "done"
    assert np.max(np.abs(np.array(errors) - own)) < 1e-9


def test_torch_fcn_drives_the_env_like_the_fcn_controller(ns):
    torch = pytest.importorskip("torch")
    from needlesteer.policy import LAYOUT_OF_SIZE, finish_command, load_nsmodel, to_world
    from needlesteer.gym import NeedleSteerEnv
    header, t = load_nsmodel(MODEL)
    a = header["architecture"]
    sizes = [a["input_size"]] + list(a["hidden"])
    net = torch.nn.ModuleDict({
        "hidden": torch.nn.ModuleList(torch.nn.Linear(i, o) for i, o in zip(sizes[:-1], sizes[1:])),
        "out": torch.nn.Linear(sizes[-1], 6)})
    net.load_state_dict({k: torch.tensor(v.copy()) for k, v in t.items() if not k.startswith(("input_", "output_"))})
    layout = LAYOUT_OF_SIZE[a["input_size"]]
    limits = NeedleSteerEnv(GEL, variant="fcn", set=SET, trials=1).trial.step_limits

    def policy(obs):
        x = torch.tensor((obs - t["input_mean"]) / t["input_scale"], dtype=torch.float32)
        with torch.no_grad():
            for layer in net["hidden"]:
                x = torch.relu(layer(x))
            y = net["out"](x).double().numpy()
        return finish_command(obs, to_world(layout, obs, t["output_mean"] + t["output_scale"] * y), limits)

    errors, _ = drive(policy, layout)
    own = own_errors(ns)
    assert len(errors) == len(own)
    assert np.max(np.abs(np.array(errors) - own)) < 1e-9
