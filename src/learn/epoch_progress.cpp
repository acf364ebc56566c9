#include "learn/epoch_progress.hpp"
#include "core/layers.hpp"

#include <cmath>
#include <cstdio>

#include "study/progress.hpp"

namespace needlesteer::learn {

std::string format_count(double n) {
  char buf[32];
  if (!std::isfinite(n)) return "-";
  if (n >= 1e6) std::snprintf(buf, sizeof buf, "%.1fM", n / 1e6);
  else if (n >= 1e4) std::snprintf(buf, sizeof buf, "%.1fk", n / 1e3);
  else std::snprintf(buf, sizeof buf, "%.0f", n);
  return buf;
}

std::string format_loss(double loss) {
  if (!std::isfinite(loss)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5f", loss);
  return buf;
}

std::string format_epoch_line(const EpochLine& e) {
  const int width = static_cast<int>(std::to_string(e.epochs).size());
  char buf[200];
  std::snprintf(buf, sizeof buf, "epoch %*d/%d  train %.5f  val %.5f %s lr %.3g  %s samples/s  ETA %s", width, e.epoch,
                e.epochs, e.train_loss, e.validation_loss, e.improved ? "*" : " ", e.learning_rate,
                format_count(e.samples_per_s).c_str(), format_duration(e.eta_s).c_str());
  return buf;
}

}  // namespace needlesteer::learn
