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
# The base is liver_respiration.yaml (anatomy, respiration, robot, weights); the ball, the
# recording and the samples are dataset_liver.yaml's, whose lattice of targets this study does
# not use.

base: liver_respiration.yaml

study:
  description: "Expert relabelling: liver rfcn insertions labelled by obj-constraint (respiration, UR3e)"
  seed: 201                       # a round's own tumours (studies/dagger.sh: 200 + round)
  trials: 100

targets:
  sampling: region                # random in the ball, the round's own seed (study.seed)
  radius: 20 mm                   # the dataset's ball: a little wider than the evaluation's 15 mm

controller:
  kind: rfcn                      # the learner drives (the model of the previous round)
  model: ../models/liver_rfcn.nsmodel

variants:
  - name: relabelled              # the rfcn drives, obj-constraint labels

record:
  every: 25                       # the time series every 0.5 s (the samples hold every step)
  shape_every: 0

dataset:
  record: true                    # one learning sample per control step (table sample)
  every: 1
  label_with: obj-constraint      # the expert of studies/dataset_liver.yaml labels, the rfcn drives
