#include "store/merge.hpp"
#include "core/layers.hpp"

#include <set>

#include "core/error.hpp"
#include "store/results_db.hpp"

namespace needlesteer::store {
namespace {

// Column names of `table` except those in `skip`, comma-separated and prefixed.
std::string columns(Database& db, const char* table, const std::set<std::string>& skip, const std::string& prefix) {
  Statement st(db, std::string("SELECT name FROM pragma_table_info('") + table + "') ORDER BY cid");
  std::string out;
  while (st.step()) {
    const std::string c = st.column_text(0);
    if (skip.count(c)) continue;
    if (!out.empty()) out += ", ";
    out += prefix + c;
  }
  return out;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace

MergeReport merge_databases(const std::filesystem::path& out, const std::vector<std::filesystem::path>& shards) {
  if (shards.empty()) throw InputError("merge", "no shard databases given");
  if (std::filesystem::exists(out))
    throw InputError(out.string(), "already exists; merge writes a new database (remove it or choose another name)");
  for (size_t i = 0; i < shards.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (std::filesystem::equivalent(shards[i], shards[j])) throw InputError(shards[i].string(), "given twice");

  // Check every shard first: ours, one study, same content hash.
  StudyRecord first;
  std::vector<VariantRecord> variants;
  for (size_t i = 0; i < shards.size(); ++i) {
    ResultsDb db(shards[i], ResultsDb::Open::kExisting);
    auto s = db.study();
    if (!s) throw InputError(shards[i].string(), "holds no study");
    if (i == 0) {
      first = *s;
      variants = db.variants();
    } else if (s->content_hash != first.content_hash) {
      throw InputError(shards[i].string(), "holds another study than " + shards[0].string() + " (content hash " +
                                               s->content_hash + " vs " + first.content_hash +
                                               "): not shards of one study");
    }
  }

  std::filesystem::path partial = out;
  partial += ".partial";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(partial.string() + suffix);
  MergeReport report;
  report.shards = static_cast<int>(shards.size());
  try {
    {
      ResultsDb merged(partial, ResultsDb::Open::kCreate);
      StudyRecord s = first;
      s.shard.reset();
      merged.insert_study(s, variants);
      Database& db = merged.db();
      // Claims stay behind: a merged database holds none (a trial a shard left `running` is
      // taken over by the next run at once).
      const std::string trial_cols = columns(db, "trial", {"id", "variant_id", "owner", "heartbeat"}, "");
      const std::string trial_src = columns(db, "trial", {"id", "variant_id", "owner", "heartbeat"}, "t.");
      const std::string step_src = columns(db, "step", {"trial_id"}, "x.");
      const std::string shape_src = columns(db, "shape", {"trial_id"}, "x.");
      const std::string sample_src = columns(db, "sample", {"trial_id"}, "x.");
      const std::string parameter_src = columns(db, "trial_parameter", {"trial_id"}, "x.");
      // Shard rows map onto merged rows by (variant idx, trial index).
      const std::string map_trial =
          " JOIN s.trial t ON x.trial_id = t.id JOIN s.variant sv ON t.variant_id = sv.id"
          " JOIN main.variant mv ON mv.idx = sv.idx"
          " JOIN main.trial mt ON mt.variant_id = mv.id AND mt.trial_index = t.trial_index";
      for (const auto& shard : shards) {
        db.exec("ATTACH DATABASE " + quote(shard.string()) + " AS s");
        try {
          const std::int64_t overlap = db.query_int(
              "SELECT COUNT(*) FROM s.trial t JOIN s.variant sv ON t.variant_id = sv.id"
              " JOIN main.variant mv ON mv.idx = sv.idx"
              " JOIN main.trial mt ON mt.variant_id = mv.id AND mt.trial_index = t.trial_index");
          if (overlap > 0)
            throw InputError(
                shard.string(),
                std::to_string(overlap) + " trial(s) also in an earlier shard: overlapping shards cannot be merged");
          Transaction tx(db);
          db.exec("INSERT INTO main.trial (variant_id, " + trial_cols + ") SELECT mv.id, " + trial_src +
                  " FROM s.trial t JOIN s.variant sv ON t.variant_id = sv.id JOIN main.variant mv ON mv.idx = sv.idx");
          db.exec("INSERT INTO main.step SELECT mt.id, " + step_src + " FROM s.step x" + map_trial);
          db.exec("INSERT INTO main.shape SELECT mt.id, " + shape_src + " FROM s.shape x" + map_trial);
          db.exec("INSERT INTO main.sample SELECT mt.id, " + sample_src + " FROM s.sample x" + map_trial);
          db.exec("INSERT INTO main.trial_parameter SELECT mt.id, " + parameter_src + " FROM s.trial_parameter x" +
                  map_trial);
          tx.commit();
        } catch (...) {
          db.exec("DETACH DATABASE s");
          throw;
        }
        db.exec("DETACH DATABASE s");
      }
      report.trials = static_cast<int>(db.query_int("SELECT COUNT(*) FROM trial"));
      report.expected_trials = first.trials * static_cast<int>(variants.size());
      db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    }
    std::filesystem::rename(partial, out);
    for (const char* suffix : {"-wal", "-shm"}) std::filesystem::remove(partial.string() + suffix);
  } catch (...) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(partial.string() + suffix);
    throw;
  }
  return report;
}

}  // namespace needlesteer::store
