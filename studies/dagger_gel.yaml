# Expert relabelling (DAgger) for the gel's learned controller: the fcn drives the insertions
# and at every control step obj-constraint, the expert of studies/dataset_gel.yaml, is asked what
# it would command in the state the fcn reached; its answer is the sample's label, the fcn's own
# command is kept beside it (sample.exec_*). Training on the expert's insertions and on these
# together teaches the network the states its own errors lead to (behaviour cloning never sees
# them). The roll-outs start along the trajectory, as the evaluation studies do, on straight,
# curved and moving-gel paths (gel_straight / gel_curved / gel_moving's settings). One round
# (studies/dagger.sh gel runs them all):
#
#   needlesteer study studies/dagger_gel.yaml --db results/dagger_gel_1.sqlite \
#       --set controller.model=../results/gel_fcn_bc.nsmodel --set study.seed=101
#   needlesteer results results/dagger_gel_1.sqlite      # how often the fcn is off the label
#   needlesteer train studies/train_gel_fcn.yaml --set "data.databases=[../results/dataset_gel.sqlite, ../results/dagger_gel_1.sqlite]" ...
#
# Everything but the controller, the targets, the paths and the trial count is
# studies/dataset_gel.yaml's (its base), its drawn gels, needles, speeds and entry points too,
# and the moving variant draws its motion as the dataset's does: the roll-outs meet the
# randomized conditions the network is trained for. The targets are drawn at random in the evaluation
# studies' cone with a seed of the round's own (study.seed), so no round rolls out on the
# evaluation trials of studies/gel_*.yaml (seed 2024).

base: dataset_gel.yaml

study:
  description: "Expert relabelling: fcn insertions labelled by obj-constraint on straight, curved and moving-gel paths"
  seed: 101                       # a round's own targets (studies/dagger.sh: 100 + round)
  trials: 100                     # per variant: 300 insertions a round

targets:
  sampling: random                # in the cone of the evaluation studies, this round's seed

controller:
  kind: fcn                       # the learner drives (the model of the previous round); the
  model: ../models/gel_fcn.nsmodel  # weights and aim are what the expert minimizes, and the fcn's
                                  # input T uses the same aim

variants:                         # the evaluation studies' paths, the needle along the trajectory
  - name: straight                # gel_straight
  - name: curved                  # gel_curved: arcs of radius 2-5 m
    trajectory: {shape: arc, min_curvature: 0.2, max_curvature: 0.5}
  - name: moving                  # the dataset's moving gel: a drawn motion (dataset_gel.yaml)
    tissue:
      motion:
        waveform: sine
        direction: {unit_vector: any}
        amplitude: {uniform: [0, 4 mm]}
        period: {uniform: [3 s, 8 s]}
        phase: {uniform: [-3.14159, 3.14159]}
        max_speed: 4 mm/s

dataset:
  label_with: obj-constraint      # the expert labels, the fcn drives
