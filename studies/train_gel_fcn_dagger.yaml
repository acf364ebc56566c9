# The gel's learned inverse model after expert relabelling (DAgger, studies/dagger_gel.yaml):
# the FCN of studies/train_gel_fcn.yaml trained on the expert's own insertions and on the
# relabelled insertions of the fcn. studies/dagger_gel.sh runs the rounds; each round k sets
#   --set 'data.databases=[../results/dataset_gel.sqlite, ../results/dagger_gel_1.sqlite, ..k]'
#   --set output.model=../models/gel_fcn_dagger<k>.nsmodel --set train.name=gel_fcn_dagger<k>
# and stores its training_run in results/dataset_gel.sqlite beside the behaviour-cloning one.
#
# Keys: schema/train.md. Paths are relative to this file.

train:
  name: gel_fcn_dagger
  scenario: Deformable gel, relabelled   # its own Table I row
  description: "FCN 512 x 3 on 1,000,000 samples of the dataset_gel insertions and the relabelled fcn insertions"
  seed: 1
  threads: 2                      # run with OMP_WAIT_POLICY=passive on a busy machine (schema/train.md)

data:
  databases: [../results/dataset_gel.sqlite, ../results/dagger_gel_1.sqlite]   # round 1
  variants: []                    # both start poses: the normal-to-face insertions, even those the
                                  # expert does not finish, are the off-path states the network must
                                  # know (measured, 8 gel_straight trials, 300k samples: trained on
                                  # the along-trajectory ones alone the FCN ends 63 mm off, 4 diverge;
                                  # on the expert's successes alone (max_end_error 1 mm) it runs away)
  label_window: 50                # the label is the expert's mean Delta X over the next second:
                                  # iso-constraint's lateral commands flip sign every period, a network
                                  # cannot predict that from (pose, T). Measured as above: window 1
                                  # 9.0 mm mean end error (1 of 8 diverged), 10: 4.5 mm, 50: 2.6 mm
  max_samples: 1000000            # the paper's 1,000,000, drawn from all databases together
  split: {train: 0.70, validation: 0.15, test: 0.15}   # by insertion

network:
  kind: fcn
  hidden: [512, 512, 512]         # paper IV.A

optimizer:
  learning_rate: 1e-3
  batch_size: 256
  epochs: 30
  patience: 6                     # early stopping on the validation loss
  schedule: {kind: plateau, factor: 0.5, plateau_patience: 3}

output:
  model: ../models/gel_fcn_dagger.nsmodel
  database: ../results/dataset_gel.sqlite
