#!/usr/bin/env bash
# A scenario's shipped learned model: behaviour cloning, then expert relabelling (DAgger) rounds:
# roll out, relabel, retrain, evaluate.
#
#   studies/dagger.sh gel   [ROUNDS] [TRIALS]   # defaults: 2 rounds (the shipped model's), 100 trials per variant
#   studies/dagger.sh liver [ROUNDS] [TRIALS]   # defaults: 0 rounds (the shipped model's: behaviour cloning), 100 trials
#
#   scenario  dataset (run first)       round 0 training          roll-outs             evaluation
#   gel       studies/dataset_gel.yaml  train_gel_fcn.yaml        dagger_gel.yaml       gel_straight.yaml, variant fcn
#   liver     studies/dataset_liver.yaml train_liver_rfcn.yaml    dagger_liver.yaml     liver_respiration.yaml, variant rfcn
#
# Round 0 is behaviour cloning (-> results/<S>_<net>_bc.nsmodel). Round k:
#   1. the roll-out study with the model of round k-1 driving and the scenario's expert
#      labelling (its dataset.label_with: obj-constraint, the expert of both datasets), on
#      targets of the round's own seed
#                                                          -> results/dagger_<S>_<k>.sqlite
#   2. training on the expert's dataset and every relabelled round so far (the round-0 training
#      file with those databases)                         -> results/<S>_<net>_dagger<k>.nsmodel,
#      its training_run row in results/dataset_<S>.sqlite
# Every round's model (0 too) runs the evaluation study's learned variant (EVAL_TRIALS trials,
# default the study's 200)                                 -> results/<eval>_dagger<k>.sqlite
# and the last round's model is copied to models/<S>_<net>.nsmodel (the shipped one).
# The gain per round, from SQLite:
#   needlesteer results results/gel_straight_dagger<k>.sqlite    # round k's model, evaluation
#   needlesteer results results/dagger_gel_<k>.sqlite            # round k-1's model on its own states
#   sqlite3 results/dataset_gel.sqlite 'select name, final_loss, best_epoch from training_run'
# A round already stored resumes (each command resumes, a model file present is kept);
# NEEDLESTEER picks the program, TRAIN_THREADS the training threads (default: the training
# file's; 1 on a loaded machine, where libtorch's threads wait on each other).
set -euo pipefail
cd "$(dirname "$0")/.."
ns=${NEEDLESTEER:-build/release/needlesteer}
scenario=${1:?usage: studies/dagger.sh gel|liver [ROUNDS] [TRIALS]}
trials=${3:-100}
case "$scenario" in
  gel) net=fcn; eval_study=gel_straight; seed=101; rounds=${2:-2} ;;
  liver) net=rfcn; eval_study=liver_respiration; seed=201; rounds=${2:-0} ;;
  *) echo "dagger.sh: scenario '$scenario' is not gel or liver" >&2; exit 2 ;;
esac
dataset=results/dataset_$scenario.sqlite
[ -f "$dataset" ] || { echo "dagger.sh: run needlesteer study studies/dataset_$scenario.yaml first" >&2; exit 2; }
training=studies/train_${scenario}_$net.yaml
threads=(${TRAIN_THREADS:+--threads "$TRAIN_THREADS"})
eval_trials=(${EVAL_TRIALS:+--trials "$EVAL_TRIALS"})

train() {  # train DATABASES MODEL NAME
  [ -f "$2" ] || OMP_WAIT_POLICY=passive "$ns" train "$training" --set "data.databases=[$1]" \
    --set "output.model=../$2" --set "train.name=$3" "${threads[@]}"
}
evaluate() {  # evaluate MODEL ROUND
  "$ns" study "studies/$eval_study.yaml" --variant "$net" "${eval_trials[@]}" \
    --db "results/${eval_study}_dagger$2.sqlite" --set "variants.$net.controller.model=../$1"
}

databases=../$dataset
model=results/${scenario}_${net}_bc.nsmodel
train "$databases" "$model" "${scenario}_${net}_bc"
evaluate "$model" 0
for k in $(seq 1 "$rounds"); do
  echo "== $scenario round $k: $model drives, the expert labels" >&2
  "$ns" study "studies/dagger_$scenario.yaml" --db "results/dagger_${scenario}_$k.sqlite" --trials "$trials" \
    --set "controller.model=../$model" --set "study.seed=$((seed + k - 1))"
  databases="$databases, ../results/dagger_${scenario}_$k.sqlite"
  next=results/${scenario}_${net}_dagger$k.nsmodel
  train "$databases" "$next" "${scenario}_${net}_dagger$k"
  evaluate "$next" "$k"
  model=$next
done
cp "$model" "models/${scenario}_$net.nsmodel"
echo "dagger.sh: $model -> models/${scenario}_$net.nsmodel" >&2
