#pragma once
#include "core/layers.hpp"
// The results database of one study (schema/results.sql): opening with the ownership and
// version checks, the study and variant records, and the trial bookkeeping the runner needs.
// One study per database. Connections: the runner's (this class, main thread) and the writer's
// (store/trial_writer.hpp); WAL mode lets readers (figures, `results`, sqlite3) run alongside.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/trial.hpp"
#include "store/sqlite.hpp"

namespace needlesteer::store {

/// PRAGMA application_id of our files (0x4E52544B) and the schema version this program writes.
inline constexpr std::int64_t kResultsApplicationId = 0x4E52544B;
inline constexpr int kResultsSchemaVersion = 7;
/// The sample columns schema 5 added (the needle-frame layout's geometry), in table order.
inline constexpr const char* kSampleGeometryColumns[] = {"tip_x", "tip_y",   "tip_z",   "aim_x",  "aim_y",
                                                         "aim_z", "entry_x", "entry_y", "entry_z"};
/// The sample columns schema 6 added (the virtual target's motion over the step), in table order.
inline constexpr const char* kSampleReferenceColumns[] = {"ref_dx", "ref_dy", "ref_dz"};

/// The `study` row. Seeds are stored as the signed 64-bit reinterpretation of the uint64.
struct StudyRecord {
  std::string name, source_path, yaml, resolved_yaml, content_hash;
  int trials = 0;  // trials per variant
  std::uint64_t seed = 0;
  std::string program_version, git_revision, host;
  int threads = 0;
  std::optional<std::string> shard;  // "I/N", or none for a whole study
  std::string created_at;            // ISO 8601 UTC
  std::optional<std::string> started_at, finished_at;
};

/// A `variant` row; `id` is the database id (0 before insertion).
struct VariantRecord {
  std::int64_t id = 0;
  int idx = 0;
  std::string name, controller, overrides_yaml, resolved_yaml;
};

/// Identifies a trial inside one database.
struct TrialKey {
  std::int64_t variant_id = 0;
  int trial_index = 0;
  auto operator<=>(const TrialKey&) const = default;
};

/// A stored trial's status and claim (store/trial_claim.hpp): owner and heartbeat (unix s, NaN
/// for NULL) are set while another run (or a crashed one) holds it `running`.
struct TrialState {
  TrialStatus status = TrialStatus::kPending;
  std::optional<std::string> owner;
  double heartbeat = 0.0;
};

/// Current UTC time as "2024-05-01T12:34:56Z".
std::string utc_now_iso8601();
/// Seeds are uint64; SQLite integers are int64: store the same 64 bits.
inline std::int64_t seed_to_db(std::uint64_t s) { return static_cast<std::int64_t>(s); }
inline std::uint64_t seed_from_db(std::int64_t s) { return static_cast<std::uint64_t>(s); }

/// Applies the connection settings every connection of ours uses: foreign keys, busy timeout,
/// synchronous=NORMAL (in WAL a crash of the process loses no committed transaction).
void configure_connection(Database& db);

class ResultsDb {
 public:
  enum class Open {
    kCreate,    // create the file and schema if missing (or an empty SQLite file)
    kExisting,  // the file must exist and be ours
  };
  /// Opens a results database. Throws InputError for a missing file (kExisting), a file that is
  /// not SQLite, a SQLite file of another program, or a newer schema; StoreError for I/O.
  ResultsDb(const std::filesystem::path& path, Open mode);

  Database& db() { return db_; }
  const std::filesystem::path& path() const { return db_.path(); }

  /// The stored study, if any.
  std::optional<StudyRecord> study();
  std::vector<VariantRecord> variants();
  /// Inserts the study and its variants (filling their ids). The database must hold no study.
  void insert_study(const StudyRecord& s, std::vector<VariantRecord>& variants);
  /// The same in one transaction with the check, for processes that may race on a new database:
  /// returns the stored study (and inserts nothing) when there is one already.
  std::optional<StudyRecord> insert_study_unless_present(const StudyRecord& s, std::vector<VariantRecord>& variants);
  /// Records the start of a run (threads, host, start time; clears finished_at).
  void begin_run(int threads, const std::string& host);
  void finish_run();

  /// Status of every stored trial.
  std::map<TrialKey, TrialStatus> trial_statuses();
  /// Status and claim of every stored trial.
  std::map<TrialKey, TrialState> trial_states();
  /// Inserts `pending` rows for trials not stored yet (one transaction).
  void add_pending(const std::vector<std::pair<TrialKey, std::uint64_t>>& trials_with_seed);

 private:
  Database db_;
};

}  // namespace needlesteer::store
