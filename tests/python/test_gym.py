"""The Gymnasium API contract of needlesteer.gym.NeedleSteerEnv, written from Gymnasium's
documentation (Env.reset, Env.step, Env.render, spaces.Box): the spaces' shape, dtype, bounds,
sample() and contains(); reset -> (obs, info), step -> (obs, reward, terminated, truncated, info)
with their types; the same seed gives the same episode; contains(obs) holds; and gymnasium's
own env checker where gymnasium is installed."""
import numpy as np
import pytest

from conftest import study_path

GEL = study_path("gel_straight.yaml")
SHORT = ["trajectory.length=6 mm", "run.settle_time=0.1 s"]


@pytest.fixture(scope="module")
def env():
    from needlesteer.gym import NeedleSteerEnv
    return NeedleSteerEnv(GEL, variant="iso-constraint", set=SHORT, trials=5)


def test_spaces(env):
    obs_space, act_space = env.observation_space, env.action_space
    assert obs_space.shape == (14,) and obs_space.dtype == np.float64
    assert act_space.shape == (6,) and act_space.dtype == np.float64
    assert act_space.low.shape == (6,) and act_space.high.shape == (6,)
    assert np.all(np.isfinite(act_space.low)) and np.all(act_space.low < 0) and np.all(act_space.high == -act_space.low)
    assert np.allclose(act_space.high, [5e-3 * 0.02] * 3 + [0.2 * 0.02] * 3)  # gel_straight's robot limits x dt
    for _ in range(20):
        a = act_space.sample()
        assert a.shape == (6,) and a.dtype == np.float64 and act_space.contains(a)
    assert not act_space.contains(act_space.high * 2)
    assert not act_space.contains(np.zeros(5))
    assert obs_space.contains(obs_space.sample())


def test_reset_and_step_types(env):
    obs, info = env.reset(seed=42)
    assert isinstance(obs, np.ndarray) and obs.shape == (14,) and obs.dtype == np.float64
    assert isinstance(info, dict) and env.observation_space.contains(obs)
    out = env.step(env.action_space.sample())
    assert isinstance(out, tuple) and len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert isinstance(obs, np.ndarray) and env.observation_space.contains(obs)
    assert isinstance(reward, float) and reward <= 0
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert isinstance(info, dict) and info["step"] == 1
    # The reward is documented: -(tip error + 0.1 rcm error) in mm.
    assert reward == pytest.approx(-1e3 * (info["tip_error"] + 0.1 * info["rcm_error"]))


def episode(env, seed, steps, actions_seed):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(actions_seed)
    out = [obs]
    for _ in range(steps):
        a = rng.uniform(env.action_space.low, env.action_space.high)
        obs, reward, terminated, truncated, info = env.step(a)
        out += [obs, reward]
        if terminated or truncated:
            break
    return env.trial.index, out


def test_same_seed_same_episode(env):
    from needlesteer.gym import NeedleSteerEnv
    a = episode(env, 7, 15, 0)
    b = episode(env, 7, 15, 0)
    other = NeedleSteerEnv(GEL, variant="iso-constraint", set=SHORT, trials=5)
    c = episode(other, 7, 15, 0)
    assert a[0] == b[0] == c[0]
    for x, y, z in zip(a[1], b[1], c[1]):
        assert np.array_equal(x, y) and np.array_equal(x, z)
    trials = {episode(env, s, 0, 0)[0] for s in range(12)}
    assert len(trials) > 1  # seeds draw different trials


def test_options_pick_the_trial(env):
    env.reset(options={"trial": 3})
    assert env.trial.index == 3


def test_termination(env):
    """The own controller (step(None)) inserts the short trajectory: terminated, not truncated."""
    env.reset(options={"trial": 0})
    for _ in range(env.trial.max_steps + 1):
        obs, reward, terminated, truncated, info = env.step(None)
        if terminated or truncated:
            break
    assert terminated and not truncated and info["status"] == "done"
    assert env.observation_space.contains(obs)


def test_truncation_at_the_step_cap():
    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv(GEL, variant="iso-constraint", set=SHORT + ["run.max_steps=5"], trials=2)
    env.reset(seed=0)
    flags = [env.step(np.zeros(6))[2:4] for _ in range(5)]
    assert flags[-1] == (False, True) and all(f == (False, False) for f in flags[:-1])


def test_render(env):
    env.reset(seed=1)
    env.step(np.zeros(6))
    img = env.render()
    assert isinstance(img, np.ndarray) and img.dtype == np.uint8 and img.shape == (400, 640, 3)
    assert img.min() < 100 and img.max() == 255  # something drawn on white


def test_other_layouts():
    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv(GEL, variant="fcn", layout="needle-frame-ref", set=SHORT, trials=2)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (24,) and env.observation_space.shape == (24,)


def test_gymnasium_env_checker():
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env
    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv(GEL, variant="iso-constraint", set=SHORT, trials=3)
    assert isinstance(env.action_space, gymnasium.spaces.Box)
    check_env(env, skip_render_check=False)
    assert "needlesteer/GelStraight-v0" in gymnasium.registry
