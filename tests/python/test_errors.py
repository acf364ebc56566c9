"""Bad input from Python is a Python exception carrying the CLI's message, never a crash: an
unknown key (in a file or a --set item), an unknown variant, an action of the wrong shape, NaN in
an action, a step after the end, a file that is not a results database."""
import numpy as np
import pytest

from conftest import ROOT, cli_error, study_path

SMOKE = study_path("smoke.yaml")


def test_unknown_set_key_is_the_cli_message(ns):
    item = "tissue.material.youngs_modulus=8 kPa"
    message, code = cli_error("validate", SMOKE, "--set", item)
    assert code == 3
    with pytest.raises(ns.InputError) as e:
        ns.load_study(SMOKE, set=[item])
    assert str(e.value) == message
    assert isinstance(e.value, ValueError)


def test_unknown_key_in_a_file_names_line_and_column(ns, tmp_path):
    text = open(SMOKE).read().replace("  kind: open-loop", "  kind: open-loop\n  gain: 3")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    message, _ = cli_error("validate", str(bad))
    with pytest.raises(ns.InputError) as e:
        ns.load_study(str(bad))
    assert str(e.value) == message and f"{bad}:" in message


def test_unknown_variant_is_the_cli_message(ns, tmp_path):
    message, _ = cli_error("study", SMOKE, "--variant", "nope", "--db", str(tmp_path / "x.sqlite"))
    study = ns.load_study(SMOKE)
    with pytest.raises(ns.InputError) as e:
        study.trial("nope", 0)
    assert str(e.value) == message


def test_bad_trials_is_the_cli_message(ns):
    message, _ = cli_error("validate", SMOKE, "--trials", "0")
    with pytest.raises(ns.InputError) as e:
        ns.load_study(SMOKE, trials=0)
    assert str(e.value) == message


@pytest.mark.parametrize("action", [np.zeros(5), np.zeros((2, 3)), [0.0] * 7, "abc", 3.0])
def test_action_of_the_wrong_shape(ns, action):
    trial = ns.load_study(SMOKE).trial()
    with pytest.raises(ns.InputError, match="delta_x"):
        trial.step(action)
    assert trial.steps == 0 and trial.status == "running"


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action(ns, bad):
    trial = ns.load_study(SMOKE).trial()
    trial.step(np.zeros(6))
    action = np.zeros(6)
    action[2] = bad
    with pytest.raises(ns.InputError, match="delta_x: the commanded Delta X must be 6 finite numbers"):
        trial.step(action)
    assert trial.steps == 1 and trial.status == "running"
    trial.step(np.zeros(6))  # the trial goes on
    assert trial.steps == 2


def test_step_after_the_end(ns):
    trial = ns.load_study(SMOKE, set=["run.max_steps=3"]).trial()
    trial.run()
    assert trial.done and trial.status == "done" and trial.end_reason == "step cap reached"
    with pytest.raises(ns.TrialEnded, match="reset"):
        trial.step()
    with pytest.raises(ns.TrialEnded):
        trial.step(np.zeros(6))
    trial.reset()
    trial.step()


def test_env_bad_action(ns):
    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv(SMOKE)
    env.reset(seed=1)
    with pytest.raises(ns.InputError, match=r"shape \(6,\)"):
        env.step(np.zeros(3))
    with pytest.raises(ns.InputError, match="finite"):
        env.step(np.full(6, np.nan))
    with pytest.raises(ValueError):
        env.step(np.zeros(4))


def test_not_a_results_database(ns, tmp_path):
    bad = tmp_path / "notes.sqlite"
    bad.write_text("not a database")
    message, _ = cli_error("results", str(bad))
    with pytest.raises(ns.InputError) as e:
        ns.open_results(str(bad))
    assert str(e.value) == message
    with pytest.raises(ns.InputError):
        ns.dataset(str(bad))


def test_bad_layout_and_split(ns):
    trial = ns.load_study(SMOKE).trial()
    with pytest.raises(ns.InputError, match="layout"):
        trial.observation("nope")
    with pytest.raises(ns.InputError, match="split"):
        ns.dataset(str(ROOT), split="nope")


def test_a_trial_that_cannot_start_is_failed_as_in_the_database(ns, tmp_path):
    """A 4 mm trajectory leaves gel_straight's target sampler no room: the CLI stores the trial
    `failed` with the reason; from Python it is the same status and reason, and stepping it or
    resetting an environment on it is an exception."""
    import sqlite3
    from conftest import run_study
    gel, bad = study_path("gel_straight.yaml"), ["trajectory.length=4 mm"]
    db = tmp_path / "failed.sqlite"
    run_study(db, gel, ["fcn"], 1, bad)
    with sqlite3.connect(db) as con:
        status, reason = con.execute("SELECT status, reason FROM trial").fetchone()
    trial = ns.load_study(gel, set=bad, trials=1).trial("fcn", 0)
    assert (trial.status, trial.reason) == (status, reason) == ("failed", reason) and trial.done
    with pytest.raises(ns.TrialEnded, match="failed"):
        trial.step()
    from needlesteer.gym import NeedleSteerEnv
    env = NeedleSteerEnv(gel, variant="fcn", set=bad, trials=1)
    with pytest.raises(ns.InputError) as e:
        env.reset(seed=0)
    assert str(e.value) == reason
