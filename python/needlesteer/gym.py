"""needlesteer.gym: a Gymnasium-style environment over one variant of a study (docs/python.md).

    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv("studies/gel_straight.yaml", variant="iso-constraint")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Observation: the learned controllers' input row in `layout` (paper: 14 float64, the EEF pose and
T of eq. 11-12; needle-frame: 21; needle-frame-ref: 24), what an fcn / rfcn would be given.
Action: Delta X (6 float64: dx, dy, dz m, rx, ry, rz rad, world frame), added to the previous
command and sent to the variant's robot, which moves at most robot.max_linear_speed x dt and
max_angular_speed x dt per step (the action space's bounds are these, per component). step(None)
lets the variant's own controller command (an extension: the expert drives).
Reward per step, in mm: -(tip_error + rcm_weight x rcm_error) / 1 mm, the tip's distance to the
virtual target and the push on the entry point (e_rcm); a trial that diverges or fails also gets
-divergence_penalty. terminated: the trial ended (inserted the trajectory length, or the target
waited at its end for run.settle_time), diverged or failed (a stalled insertion: the base pushes
on and the tip does not advance); truncated: the step cap.
reset(seed, options): options={"trial": i} picks trial i of the study; otherwise the trial index
is drawn from the seeded generator among the study's trials, so a seed gives the same episode.

With gymnasium installed the class is a gymnasium.Env, its spaces gymnasium.spaces.Box, and
needlesteer/GelStraight-v0, GelCurved-v0, GelMoving-v0 and LiverRespiration-v0 are registered.
"""
import os

import numpy as np

from . import _needlesteer

try:
    import gymnasium
    from gymnasium.spaces import Box
    _Base = gymnasium.Env
except ImportError:  # gymnasium is not a Debian package: the same interface without it
    gymnasium = None
    from .spaces import Box
    _Base = object

# Gymnasium ids -> study files (studies/), variant
REGISTERED = {
    "GelStraight-v0": "gel_straight.yaml",
    "GelCurved-v0": "gel_curved.yaml",
    "GelMoving-v0": "gel_moving.yaml",
    "LiverRespiration-v0": "liver_respiration.yaml",
}


def studies_dir():
    """The ready studies: $NEEDLESTEER_STUDIES, else the source tree's studies/ this module was built from."""
    return os.environ.get("NEEDLESTEER_STUDIES", os.path.join(_needlesteer.source_dir, "studies"))


class NeedleSteerEnv(_Base):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, study, variant=None, layout="paper", set=(), trials=None, render_mode=None, rcm_weight=0.1,
                 divergence_penalty=100.0, view="xz", width=640, height=400):
        if isinstance(study, _needlesteer.Study):
            self.study = study
        else:
            self.study = _needlesteer.load_study(os.fspath(study), set=list(set), trials=trials)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.variant = self.study.variants[0] if variant is None else variant
        self.layout = layout
        self.rcm_weight = float(rcm_weight)
        self.divergence_penalty = float(divergence_penalty)
        self.view, self.width, self.height = view, int(width), int(height)
        self._trial = self.study.trial(self.variant, 0)  # checks the variant; builds its model once
        n_obs = len(_needlesteer.layout_inputs(layout))
        self.observation_space = Box(low=-np.inf, high=np.inf, shape=(n_obs,), dtype=np.float64)
        lin, ang = self._trial.step_limits
        limit = np.array([lin, lin, lin, ang, ang, ang])
        self.action_space = Box(low=-limit, high=limit, shape=(6,), dtype=np.float64)
        self._rng = None
        self._obs = None

    # -- the Gymnasium API ------------------------------------------------------------------
    def reset(self, seed=None, options=None):
        if gymnasium is not None:
            super().reset(seed=seed)
            rng = self.np_random
        else:
            if seed is not None or self._rng is None:
                self._rng = np.random.default_rng(seed)
            rng = self._rng
        options = options or {}
        if "trial" in options:
            index = int(options["trial"])
        else:
            index = int(rng.integers(self.study.trials))
        if self._trial is not None and self._trial.index == index:
            self._trial.reset()
        else:
            self._trial = self.study.trial(self.variant, index)
        if self._trial.status == "failed":
            raise _needlesteer.InputError(self._trial.reason)
        self._obs = self._trial.observation(self.layout)
        return self._obs.copy(), self._info()

    def step(self, action):
        if self._trial is None or self._obs is None:
            raise _needlesteer.TrialEnded("call reset() before step()")
        t = self._trial
        t.step(None if action is None else np.asarray(action, dtype=np.float64))
        failed = t.status in ("diverged", "failed")
        if not failed:
            self._obs = t.observation(self.layout)
            reward = -1e3 * (t.tip_error + self.rcm_weight * t.rcm_error)
        else:  # the state is not finite: the last observation stays
            reward = -self.divergence_penalty
        truncated = t.status == "done" and t.end_reason == "step cap reached"
        terminated = failed or (t.status == "done" and not truncated)
        return self._obs.copy(), float(reward), bool(terminated), bool(truncated), self._info()

    def render(self):
        if self._trial is None:
            return None
        return self._trial.render(self.view, self.width, self.height)

    def close(self):
        self._trial = None
        self._obs = None

    # -- beyond the API --------------------------------------------------------------------
    @property
    def trial(self):
        """The needlesteer.Trial being run (its state: tip, needle_nodes, tissue_nodes, sample, ...)."""
        return self._trial

    def _info(self):
        t = self._trial
        info = {"trial": t.index, "step": t.steps, "t": t.t, "status": t.status}
        if t.status not in ("diverged", "failed"):
            info.update(tip_error=t.tip_error, rcm_error=t.rcm_error, depth=t.depth)
        if t.reason:
            info["reason"] = t.reason
        if t.end_reason:
            info["end_reason"] = t.end_reason
        return info


def register():
    """Registers needlesteer/<name> for the ready studies (gymnasium only; called on import)."""
    if gymnasium is None:
        return []
    ids = []
    for name, file in REGISTERED.items():
        path = os.path.join(studies_dir(), file)
        env_id = "needlesteer/" + name
        if os.path.exists(path) and env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="needlesteer.gym:NeedleSteerEnv", kwargs={"study": path})
            ids.append(env_id)
    return ids


register()
