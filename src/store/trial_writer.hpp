#pragma once
// The single writer thread: workers hand it trial events through a bounded queue (a slow disk
// slows the workers down instead of piling results up in memory); it owns its own connection
// and commits one transaction per finished trial.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <mutex>
#include <thread>

#include "core/trial.hpp"
#include "store/results_db.hpp"

namespace needlesteer {

class TrialWriter {
 public:
  /// Called on the writer thread after a finished trial was committed.
  using CommittedFn = std::function<void(const TrialKey&, TrialStatus)>;

  TrialWriter(const std::filesystem::path& db_path, std::size_t capacity, CommittedFn on_committed = {});
  /// Drains the queue and joins (errors are swallowed here: call close() to see them).
  ~TrialWriter();
  TrialWriter(const TrialWriter&) = delete;
  TrialWriter& operator=(const TrialWriter&) = delete;

  /// Thread-safe; blocks while the queue is full. Rethrows a writer failure.
  void started(const TrialKey& key, std::uint64_t seed);
  void finished(const TrialKey& key, std::uint64_t seed, TrialResult result);
  /// Writes everything queued, stops the thread, and rethrows a writer failure.
  void close();
  /// True once the writer failed (workers should stop starting trials).
  bool failed() const;

 private:
  struct Event {
    TrialKey key;
    std::uint64_t seed = 0;
    bool finished = false;
    TrialResult result;
  };
  void push(Event e);
  void loop(const std::filesystem::path& db_path);

  std::size_t capacity_;
  CommittedFn on_committed_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<Event> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace needlesteer
