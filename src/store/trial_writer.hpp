#pragma once
#include "core/layers.hpp"
// The single writer thread: workers hand it trial events through a bounded queue (a slow disk
// slows the workers down instead of piling results up in memory); it owns its own connection
// and commits one transaction per finished trial. It also claims trials for the workers (a
// synchronous request: the worker waits for the answer) and refreshes this run's claims'
// heartbeat every ClaimTiming::heartbeat_s while it lives (store/trial_claim.hpp).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <thread>

#include "core/trial.hpp"
#include "store/results_db.hpp"
#include "store/trial_claim.hpp"

namespace needlesteer::store {

class TrialWriter {
 public:
  /// Called on the writer thread after a finished trial was committed.
  using CommittedFn = std::function<void(const TrialKey&, TrialStatus)>;

  /// `owner`: this run's claim owner text (empty: no claims, no heartbeat).
  TrialWriter(const std::filesystem::path& db_path, std::size_t capacity, CommittedFn on_committed = {},
              std::string owner = {}, ClaimTiming timing = {});
  /// Drains the queue and joins (errors are swallowed here: call close() to see them).
  ~TrialWriter();
  TrialWriter(const TrialWriter&) = delete;
  TrialWriter& operator=(const TrialWriter&) = delete;

  /// Thread-safe; blocks while the queue is full. Rethrows a writer failure.
  /// claim: waits for the writer's answer (TrialRecorder::claim): true when this run now holds
  /// the trial and should run it.
  bool claim(const TrialKey& key, std::uint64_t seed);
  /// finished: queues the result (TrialRecorder::record; one not stored because another worker
  /// stored the trial first is counted in lost()).
  void finished(const TrialKey& key, std::uint64_t seed, TrialResult result);
  /// Writes everything queued, stops the thread, and rethrows a writer failure.
  void close();
  /// True once the writer failed (workers should stop starting trials).
  bool failed() const;
  /// Finished trials not stored because the database held their result already.
  int lost() const;

 private:
  struct Event {
    TrialKey key;
    std::uint64_t seed = 0;
    bool finished = false;
    TrialResult result;
    std::promise<bool>* claimed = nullptr;  // a claim: the answer goes here
  };
  void push(Event e);
  void loop(const std::filesystem::path& db_path);

  std::size_t capacity_;
  CommittedFn on_committed_;
  std::string owner_;
  ClaimTiming timing_;
  int lost_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<Event> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace needlesteer::store
