#include "learn/provenance.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "io/json.hpp"
#include "needlesteer/version.hpp"
#include "nn/model_file.hpp"
#include "store/results_db.hpp"

namespace needlesteer::learn {
namespace {

// A word as the shell reads it back: plain when safe, else single-quoted.
std::string shell_word(const std::string& w) {
  const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string_view("-_./=+,:@%").find(c) != std::string_view::npos;
  });
  if (plain) return w;
  std::string out = "'";
  for (const char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

io::Json datasets_value(const std::vector<DatabaseUse>& databases) {
  io::Json items = io::Json::array();
  for (const auto& d : databases)
    items.push_back({{"path", d.path.string()},
                     {"study", d.study_name},
                     {"study_source_path", d.study_source_path},
                     {"content_hash", d.content_hash},
                     {"rows_read", d.rows_read},
                     {"rows_used", d.rows_used},
                     {"insertions", d.insertions}});
  return items;
}

std::string datasets_json(const std::vector<DatabaseUse>& databases) {
  return io::json_text(datasets_value(databases), io::JsonLayout::kSpaced);
}

io::Json test_rmse_value(const Rmse& r, const nn::StandardScaler& output_scaler,
                         const std::vector<std::string>& names) {
  io::Json standardized = io::Json::object(), physical = io::Json::object();
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    standardized[names[j]] = r.per_output[i];
    physical[names[j]] = r.per_output[i] * output_scaler.scale[i];
  }
  return {{"overall_standardized", r.overall},
          {"standardized", std::move(standardized)},
          {"physical", std::move(physical)},
          {"physical_units", "m (" + names[0] + ", " + names[1] + ", " + names[2] + "), rad (" + names[3] + ", " +
                                 names[4] + ", " + names[5] + ")"}};
}

std::string test_rmse_json(const Rmse& r, const nn::StandardScaler& output_scaler,
                           const std::vector<std::string>& names) {
  return io::json_text(test_rmse_value(r, output_scaler, names), io::JsonLayout::kSpaced);
}

std::vector<std::string> provenance_commands(const std::vector<DatabaseUse>& databases,
                                             const std::string& command_line) {
  std::vector<std::string> out;
  for (const auto& d : databases) {
    const std::string c = "needlesteer study " + shell_word(d.study_source_path);
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  out.push_back(command_line);
  return out;
}

std::string provenance_json(const std::vector<std::string>& commands, io::Json training) {
  const io::Json p = {{"program_version", kVersion},
                      {"git_revision", kGitRevision},
                      {"created_at", utc_now_iso8601()},
                      {"commands", commands},
                      {"training", std::move(training)}};
  return io::json_text(p, io::JsonLayout::kSpaced);
}

std::string this_command_line(const std::string& fallback) {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (raw.empty()) return fallback;
  std::vector<std::string> words;
  std::size_t start = 0;
  while (start < raw.size()) {
    const std::size_t end = raw.find('\0', start);
    words.push_back(raw.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::string out = "needlesteer";  // argv[0] is wherever the binary was; the command is what matters
  for (std::size_t i = 1; i < words.size(); ++i) out.append(" ").append(shell_word(words[i]));
  return out;
}

}  // namespace needlesteer::learn
