#pragma once
#include "test_namespaces.hpp"
// Helpers for the learn tests: small synthetic results databases (a study, variants, trials and
// sample rows written with the store API) whose outputs are a smooth function of the inputs, and
// training files written next to them.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/rng.hpp"
#include "store/results_db.hpp"
#include "store/sqlite.hpp"
#include "store/store_test_util.hpp"

namespace needlesteer::testing {

struct SyntheticStudy {
  std::string name = "synthetic";
  std::vector<std::string> variants{"expert"};
  int trials = 10;  // per variant
  int samples_per_trial = 50;
  std::uint64_t seed = 7;
  std::vector<std::string> statuses;  // per trial index (cycled); empty: all done
  bool geometry = false;              // also the schema-5 columns tip_*, aim_*, entry_* (else NULL)
  bool reference = false;             // also the schema-6 columns ref_* (else NULL)
};

/// The schema-5 geometry of a synthetic sample, from its inputs (no random draws: the inputs
/// stay those of a study without geometry).
inline void synthetic_geometry(const double* in, double* tip, double* aim, double* entry) {
  const Eigen::Vector3d t = Eigen::Vector3d(1.0, in[3], in[4]).normalized();
  const Eigen::Vector3d o = Eigen::Vector3d(1.0, in[4] - in[9], in[5] + in[10]).normalized();
  for (int c = 0; c < 3; ++c) {
    tip[c] = t[c];
    aim[c] = o[c];
    entry[c] = 0.1 * in[c];
  }
}

/// The schema-6 target step of a synthetic sample, from its inputs (no random draws).
inline Eigen::Vector3d synthetic_target_step(const double* in) {
  return 4e-5 * Eigen::Vector3d(1.0, std::sin(in[1] / 0.01), in[8] / 0.01);
}

/// The 6 outputs as a smooth function of the 14 inputs (m, rad magnitudes like the real data).
inline void synthetic_output(const double* in, double* out) {
  out[0] = 1e-3 * (std::sin(in[0] / 0.03) + 0.5 * in[6] / 0.01);
  out[1] = 1e-3 * (std::cos(in[1] / 0.03) - 0.3 * in[7] / 0.01);
  out[2] = 1e-3 * (0.8 * in[8] / 0.01 + 0.2 * in[9] / 0.2);
  out[3] = 0.01 * std::tanh(in[3] / 0.2 + in[10] / 0.2);
  out[4] = 0.01 * (in[4] / 0.2) * (in[9] / 0.2);
  out[5] = 0.005 * std::sin(in[5] / 0.2 + in[11] / 0.002);
}

/// A results database (the current schema) with one study, its variants, trials and sample rows.
/// Trial t of each variant starts at a random pose and drifts along its steps, each sample
/// jittered around it (so a few dozen trials cover the input box).
inline void make_dataset_db(const std::filesystem::path& path, const SyntheticStudy& s) {
  ResultsDb db(path, ResultsDb::Open::kCreate);
  StudyRecord st;
  st.name = s.name;
  st.source_path = "studies/" + s.name + ".yaml";
  st.yaml = "study: {name: " + s.name + "}\n";
  st.resolved_yaml = st.yaml;
  st.content_hash = "hash-" + s.name;
  st.trials = s.trials;
  st.seed = s.seed;
  st.program_version = "test";
  st.git_revision = "test";
  st.host = "test";
  st.threads = 1;
  st.created_at = utc_now_iso8601();
  std::vector<VariantRecord> variants;
  for (std::size_t i = 0; i < s.variants.size(); ++i)
    variants.push_back({0, static_cast<int>(i), s.variants[i], "iso-constraint", "", ""});
  db.insert_study(st, variants);
  std::vector<std::pair<TrialKey, std::uint64_t>> pending;
  for (const auto& v : variants)
    for (int t = 0; t < s.trials; ++t) pending.push_back({{v.id, t}, s.seed + static_cast<std::uint64_t>(t)});
  db.add_pending(pending);

  Transaction tx(db.db());
  Statement status(db.db(), "UPDATE trial SET status = ? WHERE variant_id = ? AND trial_index = ?");
  Statement id(db.db(), "SELECT id FROM trial WHERE variant_id = ? AND trial_index = ?");
  Statement insert(db.db(),
                   "INSERT INTO sample (trial_id, step, x, y, z, rx, ry, rz, e_x, e_y, e_z, theta1, theta2,"
                   " rcm_x, rcm_y, rcm_z, dx, dy, dz, drx, dry, drz)"
                   " VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  Statement geometry(db.db(),
                     "UPDATE sample SET tip_x = ?, tip_y = ?, tip_z = ?, aim_x = ?, aim_y = ?, aim_z = ?,"
                     " entry_x = ?, entry_y = ?, entry_z = ? WHERE trial_id = ? AND step = ?");
  Statement reference(db.db(), "UPDATE sample SET ref_dx = ?, ref_dy = ?, ref_dz = ? WHERE trial_id = ? AND step = ?");
  const double scale[14] = {0.03, 0.03, 0.03, 0.2, 0.2, 0.2, 0.01, 0.01, 0.01, 0.2, 0.2, 0.002, 0.002, 0.002};
  for (const auto& v : variants)
    for (int t = 0; t < s.trials; ++t) {
      const std::string stat =
          s.statuses.empty() ? "done" : s.statuses[static_cast<std::size_t>(t) % s.statuses.size()];
      status.bind(1, stat).bind(2, v.id).bind(3, t).run();
      id.bind(1, v.id).bind(2, t);
      id.step();
      const std::int64_t trial_id = id.column_int(0);
      id.reset();
      Rng rng = Rng::for_trial(s.seed + static_cast<std::uint64_t>(v.idx) * 1000, 9, static_cast<std::uint64_t>(t));
      double start[14], drift[14];
      for (int c = 0; c < 14; ++c) {
        start[c] = rng.uniform(-0.5, 0.5) * scale[c];
        drift[c] = rng.uniform(-1.0, 1.0) * scale[c] / s.samples_per_trial;
      }
      for (int k = 0; k < s.samples_per_trial; ++k) {
        double in[14], out[6];
        for (int c = 0; c < 14; ++c) in[c] = start[c] + drift[c] * k + rng.uniform(-1.0, 1.0) * scale[c];
        synthetic_output(in, out);
        insert.bind(1, trial_id).bind(2, k);
        for (int c = 0; c < 14; ++c) insert.bind(3 + c, in[c]);
        for (int c = 0; c < 6; ++c) insert.bind(17 + c, out[c]);
        insert.run();
        if (s.geometry) {
          double g[9];
          synthetic_geometry(in, g, g + 3, g + 6);
          for (int c = 0; c < 9; ++c) geometry.bind(1 + c, g[c]);
          geometry.bind(10, trial_id).bind(11, k).run();
        }
        if (s.reference) {
          const Eigen::Vector3d d = synthetic_target_step(in);
          reference.bind(1, d.x()).bind(2, d.y()).bind(3, d.z()).bind(4, trial_id).bind(5, k).run();
        }
      }
    }
  tx.commit();
}

inline std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// A small, fast training file over `db` (relative to the file's folder).
inline std::string small_training_yaml(const std::string& db = "data.sqlite", const std::string& extra = "") {
  return "train:\n  name: small\n  scenario: Synthetic\n  seed: 3\n  threads: 1\n"
         "data:\n  databases: [" +
         db +
         "]\n"
         "network:\n  kind: fcn\n  hidden: [16, 16]\n"
         "optimizer:\n  learning_rate: 0.01\n  batch_size: 64\n  epochs: 3\n  patience: 0\n"
         "output:\n  model: small.nsmodel\n" +
         extra;
}

}  // namespace needlesteer::testing
