#include "study/drawn_program.hpp"
#include "core/layers.hpp"

#include "core/error.hpp"
#include "study/cross_checks.hpp"

namespace needlesteer::study {

DrawnParameterProgram::DrawnParameterProgram(VariantSpec variant, ProgramFactory make_program)
    : variant_(std::move(variant)), make_program_(std::move(make_program)) {}

VariantSpec DrawnParameterProgram::drawn_variant(std::uint64_t seed, std::vector<DrawnValue>* values) const {
  VariantSpec v = variant_;
  const ParameterDraws draws = std::move(v.config.draws);
  v.config.draws.clear();
  std::vector<DrawnValue> drawn =
      apply_parameter_draws([&](ConfigVisitor& vis) { v.config.visit_fields(vis); }, draws, seed);
  if (values) *values = std::move(drawn);
  return v;
}

TrialResult result_or_outcome(const std::function<TrialResult()>& run, const std::string& failed_prefix) {
  TrialResult r;
  try {
    r = run();
  } catch (const NumericalError& e) {
    r = TrialResult{};
    r.status = TrialStatus::kDiverged;
    r.reason = e.what();
  } catch (const std::exception& e) {
    r = TrialResult{};
    r.status = TrialStatus::kFailed;
    r.reason = failed_prefix + e.what();
  }
  return r;
}

TrialResult DrawnParameterProgram::run(int trial_index, std::uint64_t seed, const StopFlag& stop) const {
  std::vector<DrawnValue> values;
  TrialResult r = result_or_outcome(
      [&] {
        const VariantSpec v = drawn_variant(seed, &values);
        // A draw can break a rule between keys that the ranges' ends kept (a period too short for
        // the drawn amplitude): the trial fails with the rule's message, the study goes on.
        check_cross_fields(v.config, "trial " + std::to_string(trial_index), "variant '" + v.name + "'");
        return make_program_(v)->run(trial_index, seed, stop);
      },
      "with its drawn values: ");
  r.parameters = std::move(values);
  return r;
}

}  // namespace needlesteer::study
