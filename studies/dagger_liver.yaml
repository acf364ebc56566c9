# Expert relabelling (DAgger) for the liver's rfcn: the rfcn drives the insertions under
# respiration, through the wall, with the UR3e, and at every control step obj-constraint, the
# expert of studies/dataset_liver.yaml, is asked what it would command in the state the rfcn
# reached (its answer is the label; the rfcn's own command is kept in sample.exec_*). Targets are
# random in the dataset's 20 mm ball with the round's own seed, never the evaluation tumours of
# studies/liver_respiration.yaml (seed 2025). studies/dagger.sh liver runs the rounds:
#
#   needlesteer study studies/dagger_liver.yaml --db results/dagger_liver_1.sqlite \
#       --set controller.model=../results/liver_rfcn_bc.nsmodel --set study.seed=201
#
# The base is dataset_liver.yaml: its drawn breathing and stiffness (each roll-out draws its own,
# as the dataset's insertions do), its ball, recording and samples; not its lattice of targets.

base: dataset_liver.yaml

study:
  description: "Expert relabelling: liver rfcn insertions labelled by obj-constraint (respiration, UR3e)"
  seed: 201                       # a round's own tumours (studies/dagger.sh: 200 + round)
  trials: 100

targets:
  sampling: region                # random in the dataset's 20 mm ball, the round's own seed (study.seed)

controller:
  kind: rfcn                      # the learner drives (the model of the previous round)
  model: ../models/liver_rfcn.nsmodel

variants:
  - name: relabelled              # the rfcn drives, obj-constraint labels

dataset:
  label_with: obj-constraint      # the expert of studies/dataset_liver.yaml labels, the rfcn drives
