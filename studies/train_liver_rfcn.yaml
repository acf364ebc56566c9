# The liver's learned inverse model by behaviour cloning (paper III.B-C, IV.A, Table I's "Human
# liver" row): a residual FCN of 3 residual blocks of 2 fully connected layers of 256 (ReLU),
# trained on the expert (obj-constraint) insertions of studies/dataset_liver.yaml. It is round 0
# of the expert relabelling, and the shipped model (studies/dagger.sh liver; its round 1 ended
# further off: docs/results/2026-12-25-liver-randomized.md):
#
#   needlesteer study studies/dataset_liver.yaml          # the samples -> results/dataset_liver.sqlite
#   OMP_WAIT_POLICY=passive needlesteer train studies/train_liver_rfcn.yaml   # -> results/liver_rfcn_bc.nsmodel
#   studies/dagger.sh liver                               # this round ships -> models/liver_rfcn.nsmodel
#   needlesteer study studies/liver_respiration.yaml      # the rfcn variant beside iso- and obj-constraint
#
# Keys: schema/train.md. Paths are relative to this file.

train:
  name: liver_rfcn
  scenario: Human liver           # Table I's row
  description: "RFCN 3 x (2 x 256), needle-frame layout, on the 500 dataset_liver insertions (respiration, UR3e; behaviour cloning)"
  seed: 1
  threads: 2

data:
  databases: [../results/dataset_liver.sqlite]
  variants: []
  label_window: 1                 # the expert's own command: obj-constraint's are smooth (the former
                                  # iso-constraint labels needed a 0.2 s mean, and still diverged)
  max_samples: 1000000            # the paper's 1,000,000 per scenario
  split: {train: 0.70, validation: 0.15, test: 0.15}   # by insertion

network:
  kind: rfcn
  layout: needle-frame            # e_p, tip and aim directions, e_rcm, entry in the EEF frame; Delta X
                                  # there too (schema/model_format.md; the gel's, docs/learning.md)
  width: 256                      # paper IV.A: blocks of 2 FC layers of 256
  blocks: 3                       # paper IV.A: 3 residual blocks

optimizer:
  learning_rate: 1e-3
  batch_size: 256
  epochs: 15
  patience: 4                     # early stopping on the validation loss
  schedule: {kind: plateau, factor: 0.5, plateau_patience: 2}

output:
  model: ../results/liver_rfcn_bc.nsmodel   # round 0 of studies/dagger.sh liver, copied to models/ (the shipped round)
  database: ../results/dataset_liver.sqlite
