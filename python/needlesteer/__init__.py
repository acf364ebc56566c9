"""needlesteer: the needle-steering simulator from Python (docs/python.md).

    import needlesteer
    study = needlesteer.load_study("studies/gel_straight.yaml", set=["study.trials=2"])
    trial = study.trial("fcn", 0)
    while not trial.done:
        trial.step()              # the variant's own controller; step(delta_x) commands Delta X
    print(trial.status, trial.tip_error)
"""
from ._needlesteer import (  # noqa: F401
    Dataset,
    InputError,
    NumericalError,
    Results,
    StoreError,
    Study,
    Trial,
    TrialEnded,
    layout_inputs,
    layout_outputs,
    layouts,
    load_study,
    open_results,
    pin_math_threads,
    source_dir,
)
from . import _needlesteer

__all__ = ["load_study", "open_results", "dataset", "layouts", "layout_inputs", "layout_outputs", "Study", "Trial",
           "Results", "Dataset", "InputError", "NumericalError", "StoreError", "TrialEnded"]


def dataset(db=None, layout=None, variants=None, split=None, set=(), train=None):
    """The `sample` rows of results databases as NumPy arrays, with `needlesteer train`'s split and scalers.

    db: a results database path or a list of them; or train=: a training file (its data: section,
    seed and network.layout, as `needlesteer train FILE --set ...` reads it). layout: paper,
    needle-frame or needle-frame-ref (default: the training file's network.layout, else paper).
    variants: the variants whose samples are used (default: all). split: None (every row),
    "train", "validation" or "test": the rows of that part of the split by insertion (seeded by
    train.seed). set: training-file --set items, e.g. ["data.every=2", "train.seed=3"].

    Returns a Dataset: inputs (n, k) and labels (n, 6) float64 (m, rad), scaled_inputs and
    scaled_labels (float32, standardized with the scalers fitted on the training part: what the
    network trains on), insertion (n,) indices into insertions [(database, variant, trial_index)],
    parts (n,) 0/1/2, the scalers (input_mean, input_scale, output_mean, output_scale).
    """
    if isinstance(db, (str, bytes)) or hasattr(db, "__fspath__"):
        dbs = [str(db)]
    else:
        dbs = [str(d) for d in (db or [])]
    return _needlesteer._dataset(dbs, None if train is None else str(train), layout,
                                 None if variants is None else list(variants), list(set), split)
