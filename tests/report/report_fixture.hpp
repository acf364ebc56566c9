#pragma once
#include "test_namespaces.hpp"
// Test fixture: results databases made by executing schema/results.sql and inserting synthetic,
// plausible rows (decaying tip error and angle, growing phase timings), so the figures can be
// checked against SQL aggregates on the same file.
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "needlesteer/results_schema.hpp"

namespace needlesteer::test {

struct FixtureVariant {
  std::string name;
  std::string controller;
  std::string resolved_yaml;
};

struct FixtureStudy {
  std::string name = "gel_straight";
  std::vector<FixtureVariant> variants;
  int trials = 5;
  int steps = 101;      // stored steps of a full trial, t = k / 10 s
  int short_every = 3;  // every short_every-th trial stops at 80% of the steps
  std::string status = "done";
  int failed_trial = -1;   // index of a trial stored as diverged (left out of the figures)
  int shapes_every = 20;   // a needle shape every N stored steps (0: none)
  bool timings = true;     // fill trial.end_*_ms (else NULL: the figures use the step series)
  double offset = 0.0;     // added to the errors (tells databases apart)
  std::string study_yaml;  // study.resolved_yaml (the base settings; empty: all defaults)
};

inline std::string box_yaml(const std::string& waveform, const std::string& shape, const std::string& source = "box") {
  return "tissue:\n  mesh:\n    source: " + source +
         "\n    size: [0.12, 0.08, 0.08]\n    origin: [0.0, -0.04, -0.04]\n  motion:\n    waveform: " + waveform +
         "\ntrajectory:\n  shape: " + shape + "\ncontroller:\n  kind: x\n";
}

class Sqlite {
 public:
  explicit Sqlite(const std::filesystem::path& p) {
    if (sqlite3_open(p.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("open " + p.string());
  }
  ~Sqlite() { sqlite3_close(db_); }
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      std::string m = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error(m + " in " + sql.substr(0, 200));
    }
  }
  sqlite3* get() { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

/// First column of the first row as a double (NaN for NULL / no row).
inline double sql_double(const std::filesystem::path& p, const std::string& sql) {
  Sqlite db(p);
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &st, nullptr) != SQLITE_OK)
    throw std::runtime_error(std::string(sqlite3_errmsg(db.get())) + " in " + sql);
  double v = NAN;
  if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_type(st, 0) != SQLITE_NULL) v = sqlite3_column_double(st, 0);
  sqlite3_finalize(st);
  return v;
}

inline std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// An empty results database: the schema, no rows.
inline void make_empty_db(const std::filesystem::path& p) {
  std::filesystem::remove(p);
  Sqlite db(p);
  db.exec(kResultsSchemaSql);
}

inline void make_study_db(const std::filesystem::path& p, const FixtureStudy& s) {
  make_empty_db(p);
  Sqlite db(p);
  db.exec("BEGIN");
  db.exec(
      "INSERT INTO study(id,name,source_path,yaml,resolved_yaml,content_hash,trials,seed,program_version,"
      "git_revision,host,threads,created_at) VALUES (1,'" +
      s.name + "','studies/" + s.name + ".yaml','','" + s.study_yaml + "','h'," + std::to_string(s.trials) +
      ",1,'0.1.0','test','host',1,'2024-01-01T00:00:00Z')");
  long long trial_id = 0;
  for (size_t vi = 0; vi < s.variants.size(); ++vi) {
    const auto& v = s.variants[vi];
    db.exec("INSERT INTO variant(id,study_id,idx,name,controller,overrides_yaml,resolved_yaml) VALUES (" +
            std::to_string(vi + 1) + ",1," + std::to_string(vi) + ",'" + v.name + "','" + v.controller + "','','" +
            v.resolved_yaml + "')");
    const double gain = 1.0 + 0.5 * static_cast<double>(vi);  // controllers differ in accuracy
    for (int k = 0; k < s.trials; ++k) {
      ++trial_id;
      const bool diverged = k == s.failed_trial;
      const int n = (s.short_every > 0 && k % s.short_every == s.short_every - 1) ? s.steps * 4 / 5 : s.steps;
      const double a = 4e-3 * gain * (1.0 + 0.1 * k) + s.offset * 1e-3, b = 1e-4 * gain * (1 + k % 4);
      auto tip_error = [&](double t) { return a * std::exp(-t / 3.0) + b; };
      auto theta = [&](double t) { return 0.2 * gain * std::exp(-t / 2.0) + 0.005 * (1 + k % 3) + s.offset * 0.01; };
      const double t_end = (n - 1) / 10.0;
      const std::string status = diverged ? "diverged" : s.status;
      const bool finished = status == "done";
      const struct { double x, y, z; } target{0.1, 0.01 * (k % 3 - 1), 0.005 * (k % 2)};
      db.exec(
          "INSERT INTO trial(id,variant_id,trial_index,seed,status,target_x,target_y,target_z,n_steps,"
          "end_tip_error,end_theta1,end_mm_ms,end_inv_ms,end_fe_ms) VALUES (" +
          std::to_string(trial_id) + "," + std::to_string(vi + 1) + "," + std::to_string(k) + "," +
          std::to_string(100 + k) + ",'" + status + "'," + num(target.x) + "," + num(target.y) + "," + num(target.z) +
          "," + std::to_string(n) + "," + (finished ? num(tip_error(t_end)) : "NULL") + "," +
          (finished ? num(theta(t_end)) : "NULL") + "," +
          (finished && s.timings ? num(2.0 + 0.1 * k) + "," + num(0.05 * gain * (vi + 1)) + "," + num(1.0 + 0.01 * k)
                                 : std::string("NULL,NULL,NULL")) +
          ")");
      if (!finished && !diverged) continue;
      for (int i = 0; i < n; ++i) {
        const double t = i / 10.0, f = t / 10.0;
        const double tip_x = f * 0.1, tip_y = target.y * f, tip_z = target.z * f + 0.002 * std::sin(3 * f);
        db.exec(
            "INSERT INTO step(trial_id,step,t,tip_x,tip_y,tip_z,target_x,target_y,target_z,tip_error,theta1,"
            "mm_ms,inv_ms,fe_ms,n_constraints) VALUES (" +
            std::to_string(trial_id) + "," + std::to_string(i * 5) + "," + num(t) + "," + num(tip_x) + "," +
            num(tip_y) + "," + num(tip_z) + "," + num(target.x * std::min(1.0, f + 0.02)) + "," + num(target.y * f) +
            "," + num(target.z * f) + "," + num(tip_error(t)) + "," + num(theta(t)) + "," + num(2.0 + 0.02 * i) + "," +
            num(0.1 * gain) + "," + num(1.0 + 0.01 * i) + "," + std::to_string(i / 10) + ")");
        if (s.shapes_every > 0 && (i % s.shapes_every == 0 || i == n - 1)) {
          // A 13-node needle: base 6 cm behind the tip, slightly bent.
          std::vector<double> xyz;
          for (int j = 0; j < 13; ++j) {
            const double u = j / 12.0;
            xyz.push_back(tip_x - 0.06 * (1 - u));
            xyz.push_back(tip_y * u);
            xyz.push_back(tip_z * u + 0.003 * u * u * f);
          }
          sqlite3_stmt* st = nullptr;
          sqlite3_prepare_v2(db.get(), "INSERT INTO shape(trial_id,step,t,n_nodes,nodes) VALUES (?,?,?,13,?)", -1, &st,
                             nullptr);
          sqlite3_bind_int64(st, 1, trial_id);
          sqlite3_bind_int64(st, 2, i * 5);
          sqlite3_bind_double(st, 3, t);
          sqlite3_bind_blob(st, 4, xyz.data(), static_cast<int>(xyz.size() * sizeof(double)), SQLITE_TRANSIENT);
          if (sqlite3_step(st) != SQLITE_DONE) throw std::runtime_error(sqlite3_errmsg(db.get()));
          sqlite3_finalize(st);
        }
      }
    }
  }
  db.exec("COMMIT");
}

}  // namespace needlesteer::test
