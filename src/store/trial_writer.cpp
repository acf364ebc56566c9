#include "store/trial_writer.hpp"

#include "core/error.hpp"
#include "store/trial_recorder.hpp"

namespace needlesteer {

TrialWriter::TrialWriter(const std::filesystem::path& db_path, std::size_t capacity, CommittedFn on_committed)
    : capacity_(capacity < 1 ? 1 : capacity), on_committed_(std::move(on_committed)) {
  thread_ = std::thread([this, db_path] { loop(db_path); });
}

TrialWriter::~TrialWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reported it to whoever asked
  }
}

void TrialWriter::started(const TrialKey& key, std::uint64_t seed) { push({key, seed, false, {}}); }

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
  try {
    Database db(db_path, Database::Mode::kReadWrite);
    configure_connection(db);
    TrialRecorder recorder(db);
    for (;;) {
      Event e;
      {
        std::unique_lock lock(mutex_);
        not_empty_.wait(lock, [&] { return !queue_.empty() || closing_; });
        if (queue_.empty()) return;  // closing and drained
        e = std::move(queue_.front());
        queue_.pop_front();
        not_full_.notify_one();
      }
      if (e.finished) {
        recorder.record(e.key, e.seed, e.result);
        if (on_committed_) on_committed_(e.key, e.result.status);
      } else {
        recorder.mark_running(e.key, e.seed);
      }
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
    queue_.clear();
    not_full_.notify_all();
  }
}

}  // namespace needlesteer
