"""needlesteer.dataset gives the rows, split and scalers `needlesteer train` uses: the scalers
equal the ones train writes into its model file, bit for bit; the parts split by insertion; the
scaled rows are the standardized float32 matrices. open_results reads the stored runs."""
import numpy as np
import pytest

from conftest import cli, run_study, stored_steps, study_path

TRAIN = """train: {name: tiny, seed: 3, threads: 1}
data: {databases: [ds.sqlite], split: {train: 0.5, validation: 0.25, test: 0.25}}
network: {kind: fcn, layout: needle-frame-ref, hidden: [8]}
optimizer: {epochs: 1, batch_size: 16}
output: {model: tiny.nsmodel}
"""


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    folder = tmp_path_factory.mktemp("dataset")
    db = folder / "ds.sqlite"
    run_study(db, study_path("dataset_gel.yaml"), ["along-trajectory"], 4, ["run.max_steps=12"])
    train = folder / "tiny.yaml"
    train.write_text(TRAIN)
    cli("train", str(train), "--quiet")
    return folder


def test_scalers_are_the_trainers(ns, data):
    from needlesteer.policy import load_nsmodel
    header, t = load_nsmodel(data / "tiny.nsmodel")
    ds = ns.dataset(str(data / "ds.sqlite"), layout="needle-frame-ref", split="train", set=["train.seed=3"])
    assert ds.layout == "needle-frame-ref" and ds.input_names == header["inputs"]
    for name in ["input_mean", "input_scale", "output_mean", "output_scale"]:
        assert np.array_equal(getattr(ds, name), t[name]), name
    same = ns.dataset(train=str(data / "tiny.yaml"), split="train")
    assert np.array_equal(same.inputs, ds.inputs) and np.array_equal(same.scaled_labels, ds.scaled_labels)
    split = find_key(header["provenance"], "split")
    assert split["train"]["samples"] == len(ds)  # the training part's rows, as train counted them
    assert split["validation"]["samples"] == len(ns.dataset(train=str(data / "tiny.yaml"), split="validation"))


def find_key(obj, key):
    if isinstance(obj, dict):
        if key in obj:
            return obj[key]
        obj = list(obj.values())
    if isinstance(obj, list):
        for v in obj:
            found = find_key(v, key)
            if found is not None:
                return found
    return None


def test_split_by_insertion(ns, data):
    db = str(data / "ds.sqlite")
    every = ns.dataset(db)
    assert every.inputs.shape == (len(every), 14) and every.labels.shape == (len(every), 6)
    assert len(every) == 4 * 12 and len(every.insertions) == 4
    assert all(v == "along-trajectory" for _, v, _ in every.insertions)
    parts = [ns.dataset(db, split=p) for p in ("train", "validation", "test")]
    assert sum(len(p) for p in parts) == len(every)
    for k, p in enumerate(parts):
        assert np.all(p.parts == k)
        assert np.array_equal(p.inputs, every.inputs[every.parts == k])
        assert np.array_equal(p.scaled_inputs, every.scaled_inputs[every.parts == k])
        assert set(p.insertion) == set(every.insertion[every.parts == k])
    # An insertion lies in one part only; the scaler is fitted on the training part.
    for i in set(every.insertion):
        assert len(set(every.parts[every.insertion == i])) == 1
    train = parts[0]
    assert np.allclose(train.input_mean, train.inputs.mean(axis=0), rtol=0, atol=1e-12)
    assert np.allclose(train.input_scale, train.inputs.std(axis=0), rtol=1e-9)
    z = ((train.inputs - train.input_mean) / train.input_scale).astype(np.float32)
    assert np.allclose(train.scaled_inputs, z, rtol=0, atol=1e-5) and train.scaled_inputs.dtype == np.float32


def test_variants_and_set(ns, data):
    db = str(data / "ds.sqlite")
    assert len(ns.dataset(db, set=["data.every=3"])) == 4 * 4
    with pytest.raises(ns.InputError, match="data.variants|variant"):
        ns.dataset(db, variants=["nope"])
    with pytest.raises(ns.InputError, match="data.evry"):
        ns.dataset(db, set=["data.evry=3"])


def test_open_results(ns, data):
    r = ns.open_results(str(data / "ds.sqlite"))
    assert r.study["name"] == "dataset_gel" and r.study["trials"] == 4
    assert r.variants == ["along-trajectory", "normal-to-face", "moving-gel"]
    trials = r.trials("along-trajectory")
    assert list(trials["trial_index"]) == [0, 1, 2, 3] and trials["status"] == ["done"] * 4
    steps = r.steps("along-trajectory", 2)
    stored = stored_steps(data / "ds.sqlite", "along-trajectory", 2)
    assert list(steps["step"]) == [s for s, _ in stored]
    assert np.array_equal(steps["tip_error"], [e for _, e in stored])
    with pytest.raises(ns.InputError):
        r.steps("along-trajectory", 99)
