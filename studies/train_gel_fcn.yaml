# The gel's learned inverse model by behaviour cloning (paper III.B-C, IV.A, Table I): an FCN of 3
# hidden layers of 256 (ReLU; the paper's 512: `--set network.hidden=[512,512,512]`) trained on
# the expert insertions of studies/dataset_gel.yaml. It is
# round 0 of the expert relabelling that makes the shipped model (studies/dagger.sh gel):
#
#   needlesteer study studies/dataset_gel.yaml        # the samples -> results/dataset_gel.sqlite
#   needlesteer train studies/train_gel_fcn.yaml      # -> results/gel_fcn_bc.nsmodel + a training_run row
#   studies/dagger.sh gel                             # rounds 1-3 -> models/gel_fcn.nsmodel
#
# Keys: schema/train.md. Paths are relative to this file.

train:
  name: gel_fcn_bc
  scenario: Deformable gel        # Table I's row
  description: "FCN 256 x 3, needle-frame-ref layout, on 1,000,000 samples of the dataset_gel insertions (behaviour cloning)"
  seed: 1
  threads: 2                      # run with OMP_WAIT_POLICY=passive on a busy machine (schema/train.md)

data:
  databases: [../results/dataset_gel.sqlite]
  variants: []                    # both start poses: the normal-to-face insertions, even those the
                                  # expert does not finish, are off-path states the network must know
  label_window: 1                 # the expert's own command (paper III.A): obj-constraint's are smooth
                                  # (iso-constraint's flip sign every period and needed a 50-step mean)
  max_samples: 1000000            # the paper's 1,000,000 (a seeded random subset)
  split: {train: 0.70, validation: 0.15, test: 0.15}   # by insertion

network:
  kind: fcn
  layout: needle-frame-ref        # needle-frame (e_p, tip and aim directions, e_rcm, entry in the EEF
                                  # frame; Delta X there too) and the virtual target's step over the
                                  # period (schema/model_format.md). Without the step the network cannot
                                  # tell a sliding target from one stopped at the path's end
                                  # (numbers: docs/results/2026-12-18-gel-input-layouts.md)
  hidden: [256, 256, 256]         # paper IV.A: 512. At 512 the weights are as large as the core's L2
                                  # cache and the fcn step is slower than obj-constraint's
                                  # (numbers: docs/results/2026-12-21-step-timings.md)

optimizer:
  learning_rate: 1e-3
  batch_size: 256
  epochs: 15
  patience: 4                     # early stopping on the validation loss
  schedule: {kind: plateau, factor: 0.5, plateau_patience: 2}

output:
  model: ../results/gel_fcn_bc.nsmodel   # round 0 of studies/dagger.sh gel; the shipped model is its last round
  database: ../results/dataset_gel.sqlite
