#pragma once
#include "core/layers.hpp"
// VTK export of one insertion state for ParaView: the deformed tissue (with its displacement),
// the needle polyline, the constraint points (tissue side, with their kind) and the deformed
// trajectory polyline, one .vtu file each: <dir>/<stem>_tissue.vtu, _needle.vtu,
// _constraints.vtu, _trajectory.vtu.
#include <filesystem>
#include <string>
#include <vector>

#include "control/insertion_trial.hpp"

namespace needlesteer::control {

/// Writes the four files (creating `dir`) and returns their paths. InputError if a file cannot
/// be written.
std::vector<std::filesystem::path> write_state_vtu(const std::filesystem::path& dir, const std::string& stem,
                                                   const InsertionRun& run);

}  // namespace needlesteer::control
