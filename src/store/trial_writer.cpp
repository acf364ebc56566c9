#include "store/trial_writer.hpp"
#include "core/layers.hpp"

#include <sqlite3.h>

#include <chrono>

#include "core/error.hpp"
#include "store/trial_recorder.hpp"

namespace needlesteer::store {

TrialWriter::TrialWriter(const std::filesystem::path& db_path, std::size_t capacity, CommittedFn on_committed,
                         std::string owner, ClaimTiming timing)
    : capacity_(capacity < 1 ? 1 : capacity),
      on_committed_(std::move(on_committed)),
      owner_(std::move(owner)),
      timing_(timing) {
  thread_ = std::thread([this, db_path] { loop(db_path); });
}

TrialWriter::~TrialWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reported it to whoever asked
  }
}

bool TrialWriter::claim(const TrialKey& key, std::uint64_t seed) {
  std::promise<bool> answer;
  std::future<bool> f = answer.get_future();
  push({key, seed, false, {}, &answer});
  f.wait();
  {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
  }
  return f.get();
}

int TrialWriter::lost() const {
  std::lock_guard lock(mutex_);
  return lost_;
}

void TrialWriter::finished(const TrialKey& key, std::uint64_t seed, TrialResult result) {
  push({key, seed, true, std::move(result)});
}

bool TrialWriter::failed() const {
  std::lock_guard lock(mutex_);
  return error_ != nullptr;
}

void TrialWriter::push(Event e) {
  std::unique_lock lock(mutex_);
  not_full_.wait(lock, [&] { return queue_.size() < capacity_ || error_ || closing_; });
  if (error_) std::rethrow_exception(error_);
  NS_CHECK(!closing_, "TrialWriter: event after close()");
  queue_.push_back(std::move(e));
  not_empty_.notify_one();
}

void TrialWriter::close() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

void TrialWriter::loop(const std::filesystem::path& db_path) {
  std::promise<bool>* pending_claim = nullptr;  // answered (with the error) if the writer fails
  try {
    Database db(db_path, Database::Mode::kReadWrite);
    configure_connection(db);
    TrialRecorder recorder(db, owner_, timing_);
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(timing_.heartbeat_s));
    auto next_beat = std::chrono::steady_clock::now() + period;
    const auto beat_if_due = [&] {
      if (owner_.empty() || std::chrono::steady_clock::now() < next_beat) return;
      try {
        recorder.heartbeat();
      } catch (const StoreError& e) {
        // Another process held the database longer than the busy timeout: try again next
        // period (a claim goes stale only after many missed beats).
        if (e.code() != SQLITE_BUSY && e.code() != SQLITE_LOCKED) throw;
      }
      next_beat = std::chrono::steady_clock::now() + period;
    };
    for (;;) {
      Event e;
      {
        std::unique_lock lock(mutex_);
        while (queue_.empty() && !closing_) {
          if (owner_.empty()) {
            not_empty_.wait(lock);
          } else if (not_empty_.wait_until(lock, next_beat) == std::cv_status::timeout) {
            lock.unlock();
            beat_if_due();
            lock.lock();
          }
        }
        if (queue_.empty()) return;  // closing and drained
        e = std::move(queue_.front());
        queue_.pop_front();
        not_full_.notify_one();
      }
      if (e.claimed) {
        pending_claim = e.claimed;
        const bool ok = recorder.claim(e.key, e.seed);
        pending_claim = nullptr;
        e.claimed->set_value(ok);
      } else if (recorder.record(e.key, e.seed, e.result)) {
        if (on_committed_) on_committed_(e.key, e.result.status);
      } else {
        std::lock_guard lock(mutex_);
        ++lost_;
      }
      beat_if_due();
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    for (Event& e : queue_)
      if (e.claimed) e.claimed->set_value(false);
    queue_.clear();
    if (pending_claim) pending_claim->set_value(false);
    not_full_.notify_all();
  }
}

}  // namespace needlesteer::store
