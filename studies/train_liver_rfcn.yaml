# The liver's learned inverse model (paper III.B-C, IV.A, Table I's "Human liver" row): a residual
# FCN of 3 residual blocks of 2 fully connected layers of 256 (ReLU), trained on the iso-constraint
# insertions of studies/dataset_liver.yaml.
#
#   needlesteer study studies/dataset_liver.yaml          # the samples -> results/dataset_liver.sqlite
#   OMP_WAIT_POLICY=passive needlesteer train studies/train_liver_rfcn.yaml   # -> models/liver_rfcn.nsmodel
#   needlesteer study studies/liver_respiration.yaml      # the rfcn variant beside iso- and obj-constraint
#
# Keys: schema/train.md. Paths are relative to this file.

train:
  name: liver_rfcn
  scenario: Human liver           # Table I's row
  description: "RFCN 3 x (2 x 256) on the 500 dataset_liver insertions (respiration, UR3e)"
  seed: 1
  threads: 2

data:
  databases: [../results/dataset_liver.sqlite]
  variants: []
  label_window: 10                # the expert's mean Delta X over the next 0.2 s (a twentieth of a
                                  # breath: longer windows would average the respiration response away)
  max_samples: 1000000            # the paper's 1,000,000 per scenario
  split: {train: 0.70, validation: 0.15, test: 0.15}   # by insertion

network:
  kind: rfcn
  width: 256                      # paper IV.A: blocks of 2 FC layers of 256
  blocks: 3                       # paper IV.A: 3 residual blocks

optimizer:
  learning_rate: 1e-3
  batch_size: 256
  epochs: 30
  patience: 6
  schedule: {kind: plateau, factor: 0.5, plateau_patience: 3}

output:
  model: ../models/liver_rfcn.nsmodel
  database: ../results/dataset_liver.sqlite
