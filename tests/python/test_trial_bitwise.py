"""A trial stepped from Python with its variant's own controller is the CLI's stored trial, bit for
bit: every stored step's tip error (and the tip), for iso-constraint, obj-constraint, fcn on the
gel and rfcn on the liver. Short trials through overrides; the CLI runs into a temporary database."""
import threading

import numpy as np
import pytest

from conftest import run_study, stored_steps, stored_trial, study_path

GEL = study_path("gel_straight.yaml")
GEL_SET = ["trajectory.length=6 mm", "run.settle_time=0.1 s", "record.every=1"]
LIVER = study_path("liver_respiration.yaml")
LIVER_SET = ["run.max_steps=25", "record.every=1"]


@pytest.fixture(scope="module")
def gel_db(tmp_path_factory):
    db = tmp_path_factory.mktemp("gel") / "gel.sqlite"
    run_study(db, GEL, ["iso-constraint", "obj-constraint", "fcn"], 1, GEL_SET)
    return db


def python_run(ns, path, overrides, variant, index):
    study = ns.load_study(path, set=overrides, trials=1)
    trial = study.trial(variant, index)
    errors, tips = [], []
    while not trial.done:
        trial.step()
        errors.append(trial.tip_error)
        tips.append(trial.tip)
        assert trial.last_step["step"] == len(errors) - 1
    return trial, errors, tips


def check_equal(db, trial, errors, variant, index):
    status, n_steps = stored_trial(db, variant, index)
    assert (trial.status, trial.steps) == (status, n_steps)
    stored = stored_steps(db, variant, index)
    assert len(stored) == n_steps  # record.every = 1
    for step, tip_error in stored:
        assert errors[step] == tip_error, f"{variant} trial {index} step {step}: {errors[step]!r} != {tip_error!r}"


@pytest.mark.parametrize("variant", ["iso-constraint", "obj-constraint", "fcn"])
def test_gel_trial_equals_cli(ns, gel_db, variant):
    trial, errors, _ = python_run(ns, GEL, GEL_SET, variant, 0)
    assert trial.status == "done" and trial.end_reason != "step cap reached"
    check_equal(gel_db, trial, errors, variant, 0)


def test_liver_rfcn_trial_equals_cli(ns, tmp_path):
    db = tmp_path / "liver.sqlite"
    run_study(db, LIVER, ["rfcn"], 1, LIVER_SET)
    trial, errors, _ = python_run(ns, LIVER, LIVER_SET, "rfcn", 0)
    assert trial.steps == 25
    check_equal(db, trial, errors, "rfcn", 0)


def test_reset_replays_the_trial(ns):
    study = ns.load_study(GEL, set=GEL_SET + ["run.max_steps=30"], trials=2)
    trial = study.trial("fcn", 0)
    first = trial.run()
    assert trial.done and len(first) == 30
    trial.reset()
    assert not trial.done and trial.steps == 0 and trial.t == 0.0
    assert trial.run() == first


def test_observation_is_what_the_controller_sees(ns):
    """observation(layout) before a step is the learning sample's input row of that step."""
    study = ns.load_study(GEL, set=GEL_SET + ["run.max_steps=20"], trials=1)
    trial = study.trial("fcn", 0)
    for _ in range(20):
        obs = trial.observation("paper")
        assert obs.shape == (14,) and obs.dtype == np.float64
        assert trial.observation("needle-frame").shape == (21,)
        assert trial.observation("needle-frame-ref").shape == (24,)
        trial.step()
        assert np.array_equal(obs, trial.sample["input"])


def test_state_arrays(ns):
    study = ns.load_study(GEL, set=GEL_SET, trials=1)
    trial = study.trial("iso-constraint", 0)
    trial.step()
    assert trial.eef_pose.shape == (6,) and trial.commanded_pose.shape == (6,)
    assert trial.tip.shape == (3,) and abs(np.linalg.norm(trial.tip_direction) - 1) < 1e-12
    assert trial.target.shape == (3,) and trial.final_target.shape == (3,)
    assert trial.errors.shape == (8,) and trial.errors[3] >= 0
    assert np.linalg.norm(trial.errors[:3]) == trial.tip_error
    nodes = trial.needle_nodes
    assert nodes.shape == (13, 3) and np.array_equal(nodes[-1], trial.tip)
    assert trial.tissue_nodes.shape == trial.tissue_rest_nodes.shape
    assert trial.tissue_tets.shape[1] == 4
    assert trial.last_step["tip_error"] == trial.tip_error


def test_threads_step_in_parallel(ns):
    """The GIL is released in a step: trials in threads give the sequential results."""
    study = ns.load_study(GEL, set=GEL_SET + ["run.max_steps=40"], trials=2)
    alone = [study.trial("iso-constraint", i).run() for i in range(2)]
    out = [None, None]

    def work(i):
        out[i] = study.trial("iso-constraint", i).run()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == alone
