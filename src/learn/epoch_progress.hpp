#pragma once
#include "core/layers.hpp"
// Training progress on stderr: one line per epoch (train and validation loss, learning rate,
// samples/s, ETA), plus the opening and closing summaries. Nothing with --quiet (no stream).
#include <ostream>
#include <string>

namespace needlesteer::learn {

struct EpochLine {
  int epoch = 0, epochs = 0;
  double train_loss = 0.0, validation_loss = 0.0, learning_rate = 0.0, samples_per_s = 0.0;
  bool improved = false;
  double eta_s = 0.0;  // at the current pace, if every epoch runs (early stopping may end sooner)
};

/// "epoch  12/100  train 0.21034  val 0.19876 *  lr 0.001  84.2k samples/s  ETA 3:10"
std::string format_epoch_line(const EpochLine& e);

/// A loss for the log: "0.21034" (5 decimals), "-" when not finite.
std::string format_loss(double loss);

/// "1.5M", "84.2k", "950".
std::string format_count(double n);

}  // namespace needlesteer::learn
