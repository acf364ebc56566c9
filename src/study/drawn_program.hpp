#pragma once
#include "core/layers.hpp"
// The trial program of a variant with drawn keys (`{uniform: [a, b]}` where a number stands):
// each trial draws its values (core/parameter_draw.hpp), checks the drawn configuration's
// cross-field rules, builds its own program from it and runs it. The model is then per trial,
// not per variant: a drawn stiffness or needle radius is another mesh, material, factorization.
// The drawn values go with the trial's result, also when it failed, so any trial can be looked
// up and rerun alone (`needlesteer study --trial I`).
#include <functional>
#include <memory>

#include "core/trial.hpp"
#include "study/study.hpp"

namespace needlesteer::study {

/// `run`'s result, or for an exception out of it the trial's outcome: a NumericalError is
/// `diverged`, any other exception `failed`, with its message (after `failed_prefix`) as the reason.
TrialResult result_or_outcome(const std::function<TrialResult()>& run, const std::string& failed_prefix = "");

/// Builds the trial program of one variant (the CLI passes make_trial_program; tests, doubles).
using ProgramFactory = std::function<std::unique_ptr<TrialProgram>(const VariantSpec&)>;

class DrawnParameterProgram final : public TrialProgram {
 public:
  /// `variant.config.draws` non-empty; `make_program` builds a program from a drawn variant.
  DrawnParameterProgram(VariantSpec variant, ProgramFactory make_program);
  TrialResult run(int trial_index, std::uint64_t seed, const StopFlag& stop) const override;

  /// The variant with trial `seed`'s values set (its draws cleared), and the values.
  VariantSpec drawn_variant(std::uint64_t seed, std::vector<DrawnValue>* values) const;

 private:
  VariantSpec variant_;
  ProgramFactory make_program_;
};

}  // namespace needlesteer::study
