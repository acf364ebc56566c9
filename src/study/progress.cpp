#include "study/progress.hpp"
#include "core/layers.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace needlesteer::study {
namespace {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string pad(const std::string& s, size_t width, bool left = false) {
  if (s.size() >= width) return s;
  return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}

}  // namespace

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s < 60) return std::to_string(s) + " s";
  char buf[32];
  if (s < 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

Progress::Progress(std::ostream& out, Style style, int every) : out_(out), style_(style), every_(every) {}

Progress::Style Progress::style_for_stderr(bool quiet) {
  if (quiet) return Style::kQuiet;
  return isatty(STDERR_FILENO) ? Style::kBar : Style::kLines;
}

void Progress::begin(int to_run, int already_final, int held_by_others) {
  std::lock_guard lock(mutex_);
  total_ = to_run;
  done_ = failures_ = 0;
  start_ = last_draw_ = std::chrono::steady_clock::now();
  if (every_ <= 0) every_ = std::max(1, (to_run + 19) / 20);
  if (style_ == Style::kQuiet) return;
  out_ << "needlesteer: " << to_run << " trial(s) to run";
  if (already_final > 0 || held_by_others > 0) {
    out_ << " (";
    if (already_final > 0) out_ << already_final << " already in the database";
    if (already_final > 0 && held_by_others > 0) out_ << ", ";
    if (held_by_others > 0) out_ << held_by_others << " held by other live workers";
    out_ << ")";
  }
  out_ << "\n" << std::flush;
}

void Progress::claimed_elsewhere() {
  std::lock_guard lock(mutex_);
  if (total_ > 0) --total_;
}

void Progress::took_over() {
  std::lock_guard lock(mutex_);
  ++total_;
  if (style_ == Style::kQuiet) return;
  if (style_ == Style::kBar) out_ << "\n";
  out_ << "needlesteer: took over a trial whose worker stopped (its heartbeat is stale or its process is gone)\n"
       << std::flush;
}

void Progress::committed(int, TrialStatus status) {
  std::lock_guard lock(mutex_);
  ++done_;
  if (status == TrialStatus::kFailed || status == TrialStatus::kDiverged) ++failures_;
  if (style_ == Style::kQuiet) return;
  const auto now = std::chrono::steady_clock::now();
  if (style_ == Style::kBar) {
    if (done_ < total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  } else if (done_ % every_ != 0 && done_ != total_) {
    return;
  }
  last_draw_ = now;
  render(false);
}

void Progress::end() {
  std::lock_guard lock(mutex_);
  if (style_ == Style::kBar && total_ > 0) out_ << "\n";
  out_ << std::flush;
}

void Progress::render(bool) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  const double eta = rate > 0 ? (total_ - done_) / rate : NAN;
  const std::string stats = std::to_string(done_) + "/" + std::to_string(total_) + " trials, " +
                            std::to_string(failures_) + " failed, " + fixed(rate, 2) + " trials/s, ETA " +
                            format_duration(eta);
  if (style_ == Style::kBar) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
    out_ << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << stats << "   "
         << std::flush;
  } else {
    out_ << "needlesteer: " << stats << "\n" << std::flush;
  }
}

void print_variant_table(std::ostream& out, const std::vector<VariantStats>& stats) {
  size_t name_w = 7, ctrl_w = 10;
  for (const auto& v : stats) name_w = std::max(name_w, v.name.size()), ctrl_w = std::max(ctrl_w, v.controller.size());
  out << pad("variant", name_w, true) << "  " << pad("controller", ctrl_w, true)
      << "  trials  done  failed  diverged  interrupted  pending"
      << "  err_mean_mm  err_std_mm  err_median_mm  err_max_mm\n";
  for (const auto& v : stats) {
    const int pending = v.count(TrialStatus::kPending) + v.count(TrialStatus::kRunning);
    out << pad(v.name, name_w, true) << "  " << pad(v.controller, ctrl_w, true) << pad(std::to_string(v.total), 8)
        << pad(std::to_string(v.n_done), 6) << pad(std::to_string(v.count(TrialStatus::kFailed)), 8)
        << pad(std::to_string(v.count(TrialStatus::kDiverged)), 10)
        << pad(std::to_string(v.count(TrialStatus::kInterrupted)), 13) << pad(std::to_string(pending), 9)
        << pad(fixed(v.end_error_mean * 1e3, 3), 13) << pad(fixed(v.end_error_std * 1e3, 3), 12)
        << pad(fixed(v.end_error_median * 1e3, 3), 15) << pad(fixed(v.end_error_max * 1e3, 3), 12) << "\n";
  }
}

}  // namespace needlesteer::study
