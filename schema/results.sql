-- needlesteer results database, schema version 7 (2: learning samples, training runs; 3: the
-- executed command of relabelled samples, sample.exec_*; 4: trial claims, trial.owner and
-- trial.heartbeat; 5: the needle-frame geometry of samples, sample.tip_* / aim_* / entry_*;
-- 6: the virtual target's motion of samples, sample.ref_*; 7: the values trials drew,
-- trial_parameter, and the out-of-distribution guard, step.guard_score / handed_over and
-- trial.handed_over_steps).
-- A version-2 to -5 file is upgraded in place when needlesteer's store opens it
-- (study, merge, results): 2 -> 3 adds sample.exec_* (NULL there: the label was executed),
-- 3 -> 4 adds trial.owner and trial.heartbeat (NULL: no claim; a `running` row without an owner
-- is taken over at once, as before), 4 -> 5 adds sample.tip_*, aim_*, entry_* (NULL there: not
-- recorded; `needlesteer train` with network.layout: needle-frame refuses such samples), 5 -> 6
-- adds sample.ref_* (NULL there; network.layout: needle-frame-ref refuses such samples), 6 -> 7
-- adds trial_parameter (empty: nothing was drawn), step.guard_score, step.handed_over and
-- trial.handed_over_steps (NULL: no guard).
-- PRAGMA application_id = 1314018379 (0x4E52544B) marks the file as needlesteer's;
-- PRAGMA user_version carries the schema version below. The store refuses a foreign file
-- (another application_id) or a newer schema. All quantities SI (m, rad, s) unless the column
-- name ends in _ms (milliseconds). Tables are STRICT; foreign keys are enforced.

PRAGMA application_id = 1314018379;
PRAGMA user_version = 7;

-- One row: the study this database holds (one study per database; shards of one study share
-- content_hash and are merged with `needlesteer merge`).
CREATE TABLE study (
  id            INTEGER PRIMARY KEY,
  name          TEXT NOT NULL,
  source_path   TEXT NOT NULL,          -- the study file as given on the command line
  yaml          TEXT NOT NULL,          -- the study file's text, verbatim
  resolved_yaml TEXT NOT NULL,          -- every default filled in, --set overrides applied
  content_hash  TEXT NOT NULL,          -- hash of resolved_yaml (+ --trials): resume key
  trials        INTEGER NOT NULL,       -- trials per variant
  seed          INTEGER NOT NULL,       -- uint64 study seed, stored as the same 64 bits (signed)
  program_version TEXT NOT NULL,
  git_revision  TEXT NOT NULL,
  host          TEXT NOT NULL,
  threads       INTEGER NOT NULL,       -- worker threads of the latest run
  shard         TEXT,                   -- 'I/N' when this database holds one shard, NULL when whole
  created_at    TEXT NOT NULL,          -- ISO 8601 UTC
  started_at    TEXT,                   -- latest run
  finished_at   TEXT
) STRICT;

-- Compared configurations (controllers or other overrides) run on identical trials.
CREATE TABLE variant (
  id            INTEGER PRIMARY KEY,
  study_id      INTEGER NOT NULL REFERENCES study(id) ON DELETE CASCADE,
  idx           INTEGER NOT NULL,       -- order in the study file
  name          TEXT NOT NULL,
  controller    TEXT NOT NULL,          -- controller.kind
  overrides_yaml TEXT NOT NULL,         -- this variant's overrides of the base study
  resolved_yaml TEXT NOT NULL,          -- the variant's full trial configuration
  UNIQUE (study_id, idx),
  UNIQUE (study_id, name)
) STRICT;

CREATE TABLE trial (
  id            INTEGER PRIMARY KEY,
  variant_id    INTEGER NOT NULL REFERENCES variant(id) ON DELETE CASCADE,
  trial_index   INTEGER NOT NULL,
  seed          INTEGER NOT NULL,       -- per-trial seed (from study seed and trial index; uint64 as signed 64 bits)
  -- Resume: done/failed/diverged are results and kept; pending/running/interrupted run again.
  status        TEXT NOT NULL CHECK (status IN ('pending','running','done','failed','diverged','interrupted')),
  reason        TEXT,                   -- why it failed, diverged or was interrupted
  target_x REAL, target_y REAL, target_z REAL,   -- final target at t = 0 (m)
  n_steps       INTEGER,
  end_tip_error REAL,                   -- end-of-insertion |q_target - q_tip| (m)
  end_theta1    REAL,                   -- rad
  end_theta2    REAL,                   -- rad
  end_rcm_error REAL,                   -- m
  mean_tip_error REAL, max_tip_error REAL,
  mean_theta1   REAL, mean_theta2 REAL, mean_rcm_error REAL,
  end_depth     REAL,                   -- inserted length at the end (m)
  end_mm_ms     REAL, end_inv_ms REAL, end_fe_ms REAL,  -- medians over the last 10% of steps
  mean_step_ms  REAL,
  wall_s        REAL,
  finished_at   TEXT,
  -- The claim of a `running` trial (several `needlesteer study` processes on one database, one
  -- machine; src/store/trial_claim.hpp): owner 'host:pid:start:nonce' of the run that claimed it
  -- (start: the process's start time in clock ticks since boot; nonce: random, per run), and
  -- heartbeat, the unix time (s) the owner last refreshed it (every 5 s). Another process skips a
  -- live claim and takes over one whose heartbeat is older than 60 s, or whose owner on this host
  -- has exited. NULL once the trial's result (or `interrupted`) is stored.
  owner         TEXT,
  heartbeat     REAL,
  -- controller.guard: the control steps commanded by the fallback controller (NULL: no guard).
  handed_over_steps INTEGER,
  UNIQUE (variant_id, trial_index)
) STRICT;

-- The values a trial drew for the study's drawn keys (a key written {uniform: [a, b]},
-- {log_uniform: [a, b]}, {choice: [...]} or {unit_vector: any}; docs/cli.md#drawn-values), SI.
-- A vector's components are key[0], key[1], key[2]. A trial's values depend only on its seed and
-- the key, so `needlesteer study FILE --trial I` reruns it alone.
CREATE TABLE trial_parameter (
  trial_id INTEGER NOT NULL REFERENCES trial(id) ON DELETE CASCADE,
  key      TEXT NOT NULL,              -- "tissue.material.young_modulus", "tissue.motion.direction[0]"
  value    REAL NOT NULL,
  PRIMARY KEY (trial_id, key)
) STRICT, WITHOUT ROWID;

-- Per-step time series (decimated by record.every; the last step is always stored).
CREATE TABLE step (
  trial_id   INTEGER NOT NULL REFERENCES trial(id) ON DELETE CASCADE,
  step       INTEGER NOT NULL,
  t          REAL NOT NULL,
  tip_x REAL, tip_y REAL, tip_z REAL,
  target_x REAL, target_y REAL, target_z REAL,
  tip_error REAL, theta1 REAL, theta2 REAL, rcm_error REAL, depth REAL,
  cmd_x REAL, cmd_y REAL, cmd_z REAL, cmd_rx REAL, cmd_ry REAL, cmd_rz REAL,
  eef_x REAL, eef_y REAL, eef_z REAL, eef_rx REAL, eef_ry REAL, eef_rz REAL,
  dx_x REAL, dx_y REAL, dx_z REAL, dx_rx REAL, dx_ry REAL, dx_rz REAL,
  force_x REAL, force_y REAL, force_z REAL,
  q1 REAL, q2 REAL, q3 REAL, q4 REAL, q5 REAL, q6 REAL,
  mm_ms REAL, inv_ms REAL, fe_ms REAL,
  n_constraints INTEGER, solver_iterations INTEGER, solver_residual REAL,
  -- controller.guard (NULL: no guard): the out-of-distribution score of the network's input
  -- (1: the calibrated threshold) and whether the fallback controller commanded the step (1) or
  -- the network (0).
  guard_score REAL, handed_over INTEGER,
  PRIMARY KEY (trial_id, step)
) STRICT, WITHOUT ROWID;

-- Needle shapes at some instants (record.shape_every): little-endian float64 x,y,z per node,
-- base first.
CREATE TABLE shape (
  trial_id INTEGER NOT NULL REFERENCES trial(id) ON DELETE CASCADE,
  step     INTEGER NOT NULL,
  t        REAL NOT NULL,
  n_nodes  INTEGER NOT NULL,
  nodes    BLOB NOT NULL,
  PRIMARY KEY (trial_id, step)
) STRICT, WITHOUT ROWID;

-- Learning samples (paper III.A, eq. 11-13), one per control step (every dataset.every-th) of a
-- study with dataset.record: true. Input: the EEF pose at the start of the step as the
-- controller saw it (position m, rotation vector rad: core/pose.hpp's X = (x, y, z, rx, ry, rz))
-- and T as the controller saw it (eq. 12: e_p m, theta_1 rad with the controllers' aim, see
-- controller.look_ahead, theta_2 rad, e_rcm m). Output: the label, the Delta X (m, rad; world
-- frame) commanded by the labelling controller: the study's controller, or the expert of
-- dataset.label_with asked in the state the study's controller reached (expert relabelling).
-- exec_*: what the study's controller commanded in that step when another one labels (NULL:
-- the label is what was executed). tip_*, aim_*, entry_*: what T was computed from (world): the
-- tip direction t and the aim direction o of theta_1 (unit), the current entry point (m); the
-- needle-frame input layout is made of them (schema/model_format.md). ref_*: the virtual target's
-- motion over the step, target(t + dt) - target(t) (world, m; the path in the tissue as it is at t,
-- carried by the clamp's prescribed motion over the step: a moving tissue's motion is in it),
-- which the inverse controllers aim with; the needle-frame-ref layout adds it (schema 6; rows of a
-- moving tissue recorded before 2026-12-21 lack the carry).
CREATE TABLE sample (
  trial_id INTEGER NOT NULL REFERENCES trial(id) ON DELETE CASCADE,
  step     INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, rx REAL NOT NULL, ry REAL NOT NULL, rz REAL NOT NULL,
  e_x REAL NOT NULL, e_y REAL NOT NULL, e_z REAL NOT NULL, theta1 REAL NOT NULL, theta2 REAL NOT NULL,
  rcm_x REAL NOT NULL, rcm_y REAL NOT NULL, rcm_z REAL NOT NULL,
  dx REAL NOT NULL, dy REAL NOT NULL, dz REAL NOT NULL, drx REAL NOT NULL, dry REAL NOT NULL, drz REAL NOT NULL,
  exec_dx REAL, exec_dy REAL, exec_dz REAL, exec_drx REAL, exec_dry REAL, exec_drz REAL,
  tip_x REAL, tip_y REAL, tip_z REAL, aim_x REAL, aim_y REAL, aim_z REAL,
  entry_x REAL, entry_y REAL, entry_z REAL,
  ref_dx REAL, ref_dy REAL, ref_dz REAL,
  PRIMARY KEY (trial_id, step)
) STRICT, WITHOUT ROWID;

-- Samples with the trial and variant they came from (what `needlesteer train` reads).
CREATE VIEW dataset_sample AS
SELECT v.name AS variant, t.trial_index AS trial_index, t.status AS trial_status, s.*
FROM sample s JOIN trial t ON s.trial_id = t.id JOIN variant v ON t.variant_id = v.id;

-- Training runs (`needlesteer train`, paper III.C, Table I). Losses are the RMSE of eq. 14 on
-- standardized outputs (StandardScaler fitted on the training split).
CREATE TABLE training_run (
  id             INTEGER PRIMARY KEY,
  name           TEXT NOT NULL,        -- the training file's name (train.name)
  scenario       TEXT NOT NULL,        -- Table I's row label (train.scenario)
  source_path    TEXT NOT NULL,
  yaml           TEXT NOT NULL,        -- the training file, verbatim
  resolved_yaml  TEXT NOT NULL,        -- every default filled in
  architecture   TEXT NOT NULL,        -- fcn | rfcn
  datasets_json  TEXT NOT NULL,        -- per database: path, content hash of its study, sample rows used
  program_version TEXT NOT NULL,
  git_revision   TEXT NOT NULL,
  host           TEXT NOT NULL,
  threads        INTEGER NOT NULL,
  seed           INTEGER NOT NULL,
  n_train INTEGER NOT NULL, n_validation INTEGER NOT NULL, n_test INTEGER NOT NULL,           -- samples
  trials_train INTEGER NOT NULL, trials_validation INTEGER NOT NULL, trials_test INTEGER NOT NULL, -- insertions
  initial_loss   REAL,                 -- test RMSE (standardized) before the first epoch
  final_loss     REAL,                 -- test RMSE (standardized) of the kept (best-validation) model
  best_epoch     INTEGER,              -- 1-based epoch of the kept model
  epochs_run     INTEGER,
  test_rmse_json TEXT,                 -- test RMSE per output in physical units (m, rad) and overall
  model_path     TEXT,                 -- the model file written
  model_hash     TEXT,                 -- its payload hash (as in the file header)
  status         TEXT NOT NULL CHECK (status IN ('running','done','interrupted','imported')),
  wall_s         REAL,
  started_at     TEXT NOT NULL,
  finished_at    TEXT
) STRICT;

CREATE TABLE training_epoch (
  run_id          INTEGER NOT NULL REFERENCES training_run(id) ON DELETE CASCADE,
  epoch           INTEGER NOT NULL,    -- 1-based
  train_loss      REAL NOT NULL,       -- mean batch RMSE (standardized)
  validation_loss REAL NOT NULL,       -- RMSE over the validation split (standardized)
  learning_rate   REAL NOT NULL,
  samples_per_s   REAL NOT NULL,
  wall_s          REAL NOT NULL,
  PRIMARY KEY (run_id, epoch)
) STRICT, WITHOUT ROWID;

-- Per-variant summary of finished trials (end-of-insertion errors in mm and rad).
CREATE VIEW variant_summary AS
SELECT v.name AS variant, v.controller AS controller,
       COUNT(t.id) AS trials,
       SUM(t.status = 'done') AS done,
       SUM(t.status = 'failed') AS failed,
       SUM(t.status = 'diverged') AS diverged,
       SUM(t.status = 'interrupted') AS interrupted,
       AVG(CASE WHEN t.status = 'done' THEN t.end_tip_error END) * 1e3 AS end_error_mean_mm,
       SQRT(MAX(0, AVG(CASE WHEN t.status = 'done' THEN t.end_tip_error * t.end_tip_error END)
              - AVG(CASE WHEN t.status = 'done' THEN t.end_tip_error END)
              * AVG(CASE WHEN t.status = 'done' THEN t.end_tip_error END))) * 1e3 AS end_error_std_mm,
       MAX(CASE WHEN t.status = 'done' THEN t.end_tip_error END) * 1e3 AS end_error_max_mm,
       AVG(CASE WHEN t.status = 'done' THEN t.end_theta1 END) AS end_theta1_mean_rad,
       AVG(CASE WHEN t.status = 'done' THEN t.end_theta2 END) AS end_theta2_mean_rad,
       AVG(CASE WHEN t.status = 'done' THEN t.end_mm_ms END) AS end_mm_ms,
       AVG(CASE WHEN t.status = 'done' THEN t.end_inv_ms END) AS end_inv_ms,
       AVG(CASE WHEN t.status = 'done' THEN t.end_fe_ms END) AS end_fe_ms
FROM variant v LEFT JOIN trial t ON t.variant_id = v.id
GROUP BY v.id ORDER BY v.idx;
