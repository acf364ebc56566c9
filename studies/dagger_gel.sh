#!/usr/bin/env bash
# Expert relabelling (DAgger) rounds for the gel's fcn: roll out, relabel, retrain, evaluate.
#
#   studies/dagger_gel.sh [ROUNDS] [TRIALS]      # defaults: 3 rounds, 125 trials per start pose
#
# Needs results/dataset_gel.sqlite (needlesteer study studies/dataset_gel.yaml) and the
# behaviour-cloning model models/gel_fcn.nsmodel (round 0). Round k:
#   1. studies/dagger_gel.yaml with the model of round k-1 driving and iso-constraint labelling,
#      on targets of the round's own seed (100 + k)        -> results/dagger_gel_<k>.sqlite
#   2. training on the expert's dataset and every relabelled round so far
#      (studies/train_gel_fcn_dagger.yaml)                 -> models/gel_fcn_dagger<k>.nsmodel,
#      its training_run row in results/dataset_gel.sqlite
#   3. the fcn variant of studies/gel_straight.yaml with that model (the 200 evaluation trials)
#                                                          -> results/gel_straight_dagger<k>.sqlite
# The gain per round, from SQLite:
#   needlesteer results results/dagger_gel_<k>.sqlite            # round k-1's model on its own states
#   needlesteer results results/gel_straight_dagger<k>.sqlite    # round k's model, evaluation
#   sqlite3 results/dataset_gel.sqlite 'select name, final_loss, best_epoch from training_run'
# A round that is already stored resumes (each command resumes); NEEDLESTEER picks the program,
# TRAIN_THREADS the training threads (default: the training file's; 1 on a loaded machine, where
# libtorch's threads wait on each other).
set -euo pipefail
cd "$(dirname "$0")/.."
ns=${NEEDLESTEER:-build/release/needlesteer}
rounds=${1:-3}
trials=${2:-125}
[ -f results/dataset_gel.sqlite ] || { echo "dagger_gel.sh: run needlesteer study studies/dataset_gel.yaml first" >&2; exit 2; }

model=models/gel_fcn.nsmodel
databases=../results/dataset_gel.sqlite
for k in $(seq 1 "$rounds"); do
  echo "== round $k: $model drives, iso-constraint labels" >&2
  "$ns" study studies/dagger_gel.yaml --db "results/dagger_gel_$k.sqlite" --trials "$trials" \
    --set "controller.model=../$model" --set "study.seed=$((100 + k))"
  databases="$databases, ../results/dagger_gel_$k.sqlite"
  next=models/gel_fcn_dagger$k.nsmodel
  if [ ! -f "$next" ]; then
    OMP_WAIT_POLICY=passive "$ns" train studies/train_gel_fcn_dagger.yaml --set "data.databases=[$databases]" \
      --set "output.model=../$next" --set "train.name=gel_fcn_dagger$k" ${TRAIN_THREADS:+--threads "$TRAIN_THREADS"}
  fi
  "$ns" study studies/gel_straight.yaml --variant fcn --db "results/gel_straight_dagger$k.sqlite" \
    --set "variants.fcn.controller.model=../$next"
  model=$next
done
