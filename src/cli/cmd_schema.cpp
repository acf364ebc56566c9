// needlesteer schema: print the study-format reference (schema/study.md) generated from the
// config structs, so the documented keys are the parsed keys.
#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "study/study_reference.hpp"

namespace {

const needlesteer::cli::Registrar kRegister{
    "schema", 90, [](CLI::App& app, int& result) {
      auto* cmd = app.add_subcommand("schema", "Print the study file reference (Markdown; schema/study.md)");
      cmd->callback([&result] {
        std::cout << needlesteer::study::study_reference_markdown();
        result = needlesteer::exit_code::kOk;
      });
    }};

}  // namespace
