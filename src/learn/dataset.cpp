#include "learn/dataset.hpp"
#include "core/layers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "io/key_suggestion.hpp"
#include "store/results_db.hpp"

namespace needlesteer::learn {
namespace {

// Rng stream of the max_samples draw (the split and the batch order use others).
constexpr std::uint64_t kSubsetStream = 101;

struct TrialRow {
  std::int64_t id;
  std::string variant;
  int trial_index;
  double end_tip_error;  // m (NaN when not stored)
};

std::string placeholders(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += i ? ",?" : "?";
  return s;
}

// The trials of the selected statuses, in (variant name, trial index) order.
std::vector<TrialRow> matching_trials(Database& db, const std::vector<std::string>& statuses) {
  Statement st(db,
               "SELECT t.id, v.name, t.trial_index, t.end_tip_error FROM trial t JOIN variant v ON t.variant_id = v.id"
               " WHERE t.status IN (" +
                   placeholders(statuses.size()) + ") ORDER BY v.name, t.trial_index");
  for (std::size_t i = 0; i < statuses.size(); ++i) st.bind(static_cast<int>(i) + 1, statuses[i]);
  std::vector<TrialRow> out;
  while (st.step())
    out.push_back({st.column_int(0), st.column_text(1), static_cast<int>(st.column_int(2)), st.column_double(3)});
  return out;
}

std::vector<std::string> variant_names(Database& db) {
  Statement st(db, "SELECT name FROM variant ORDER BY idx");
  std::vector<std::string> out;
  while (st.step()) out.push_back(st.column_text(0));
  return out;
}

// Keeps the rows in `keep` (sorted), renumbering the insertions that still have rows.
void keep_rows(Dataset& d, const std::vector<std::int64_t>& keep) {
  Eigen::MatrixXd in(static_cast<Eigen::Index>(keep.size()), d.inputs.cols());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(keep.size()), kSampleOutputs);
  std::vector<int> old_insertion(keep.size());
  for (std::size_t r = 0; r < keep.size(); ++r) {
    in.row(static_cast<Eigen::Index>(r)) = d.inputs.row(keep[r]);
    out.row(static_cast<Eigen::Index>(r)) = d.outputs.row(keep[r]);
    old_insertion[r] = d.insertion_of[static_cast<std::size_t>(keep[r])];
  }
  std::vector<int> renumber(d.insertions.size(), -1);
  std::vector<Insertion> insertions;
  for (auto& db : d.databases) db.rows_used = db.insertions = 0;
  for (std::size_t r = 0; r < keep.size(); ++r) {
    int& id = renumber[static_cast<std::size_t>(old_insertion[r])];
    const Insertion& ins = d.insertions[static_cast<std::size_t>(old_insertion[r])];
    if (id < 0) {
      id = static_cast<int>(insertions.size());
      insertions.push_back(ins);
      ++d.databases[static_cast<std::size_t>(ins.database)].insertions;
    }
    ++d.databases[static_cast<std::size_t>(ins.database)].rows_used;
    old_insertion[r] = id;
  }
  d.inputs = std::move(in);
  d.outputs = std::move(out);
  d.insertion_of = std::move(old_insertion);
  d.insertions = std::move(insertions);
}

}  // namespace

Dataset load_dataset(const DataConfig& data, const std::vector<std::filesystem::path>& paths, std::uint64_t seed,
                     nn::InputLayout layout) {
  Dataset d;
  d.layout = layout;
  const int n_in = nn::layout_input_size(layout);
  std::vector<double> in_rows, out_rows;  // row-major while reading
  std::set<std::string> all_variants;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    ResultsDb results(paths[k], ResultsDb::Open::kExisting);  // ours, schema 2 (InputError otherwise)
    const auto study = results.study();
    if (!study) throw InputError(paths[k].string(), "holds no study; expected a database made by `needlesteer study`");
    DatabaseUse use{paths[k], study->name, study->source_path, study->content_hash, 0, 0, 0};
    for (const auto& v : variant_names(results.db())) all_variants.insert(v);

    // The paper's 14 inputs, the 6 outputs (world), the geometry of schema 5 and the target's
    // motion of schema 6 (NULL before).
    Statement samples(results.db(),
                      "SELECT x, y, z, rx, ry, rz, e_x, e_y, e_z, theta1, theta2, rcm_x, rcm_y, rcm_z,"
                      " dx, dy, dz, drx, dry, drz, tip_x, tip_y, tip_z, aim_x, aim_y, aim_z, entry_x, entry_y, entry_z,"
                      " ref_dx, ref_dy, ref_dz"
                      " FROM sample WHERE trial_id = ? ORDER BY step");
    const bool needs_geometry = layout != nn::InputLayout::kPaper;
    const bool needs_reference = layout == nn::InputLayout::kNeedleFrameRef;
    for (const TrialRow& t : matching_trials(results.db(), data.statuses)) {
      if (!data.variants.empty() &&
          std::find(data.variants.begin(), data.variants.end(), t.variant) == data.variants.end())
        continue;
      if (data.max_end_error > 0.0 && !(t.end_tip_error <= data.max_end_error)) continue;
      samples.reset();
      samples.bind(1, t.id);
      // The insertion's rows, then the label window and the thinning.
      constexpr int kGeometry = 12;
      constexpr int kCols = kSampleInputs + kSampleOutputs + kGeometry;
      std::vector<double> rows;
      while (samples.step()) {
        ++use.rows_read;
        if (needs_geometry && std::isnan(samples.column_double(kSampleInputs + kSampleOutputs)))
          throw InputError(paths[k].string(),
                           "its samples have no needle-frame geometry (sample.tip_x is NULL: recorded before results "
                           "schema 5); network.layout " +
                               std::string(nn::layout_name(layout)) +
                               " needs them: run the dataset study again, or train with network.layout: paper");
        if (needs_reference && std::isnan(samples.column_double(kSampleInputs + kSampleOutputs + 9)))
          throw InputError(paths[k].string(),
                           "its samples have no target motion (sample.ref_dx is NULL: recorded before results schema "
                           "6); network.layout needle-frame-ref needs it: run the dataset study again, or train with "
                           "network.layout: needle-frame");
        for (int c = 0; c < kCols; ++c)
          rows.push_back(needs_geometry || c < kSampleInputs + kSampleOutputs ? samples.column_double(c) : 0.0);
      }
      const auto count = static_cast<std::int64_t>(rows.size() / kCols);
      const bool any = count > 0;
      for (std::int64_t r = 0; r < count; r += data.every) {
        const double* row = rows.data() + r * kCols;
        nn::SampleGeometry g;
        g.paper = Eigen::Map<const Eigen::Matrix<double, 14, 1>>(row);
        g.e_p = g.paper.segment<3>(6);
        g.e_rcm = g.paper.segment<3>(11);
        const double* geo = row + kSampleInputs + kSampleOutputs;
        g.tip_direction = Eigen::Map<const Eigen::Vector3d>(geo);
        g.aim_direction = Eigen::Map<const Eigen::Vector3d>(geo + 3);
        g.entry_point = Eigen::Map<const Eigen::Vector3d>(geo + 6);
        if (needs_reference) g.target_step = Eigen::Map<const Eigen::Vector3d>(geo + 9);
        const Eigen::VectorXd x = nn::layout_input(layout, g);
        in_rows.insert(in_rows.end(), x.data(), x.data() + n_in);
        const std::int64_t w = data.label_window;
        const std::int64_t from = data.label_align == "ahead"     ? r
                                  : data.label_align == "centred" ? r - (w - 1) / 2
                                                                  : r - (w - 1);
        const std::int64_t lo = std::max<std::int64_t>(0, from), hi = std::min<std::int64_t>(count, from + w);
        Eigen::Matrix<double, 6, 1> label;
        for (int c = 0; c < kSampleOutputs; ++c) {
          double sum = 0.0;
          for (std::int64_t q = lo; q < hi; ++q) sum += rows[static_cast<std::size_t>(q * kCols + kSampleInputs + c)];
          label[c] = sum / static_cast<double>(hi - lo);
        }
        const Eigen::Matrix<double, 6, 1> y = nn::output_to_layout(layout, g.paper.segment<3>(3), label);
        out_rows.insert(out_rows.end(), y.data(), y.data() + kSampleOutputs);
        d.insertion_of.push_back(static_cast<int>(d.insertions.size()));
        ++use.rows_used;
      }
      if (any) {
        d.insertions.push_back({static_cast<int>(k), t.variant, t.trial_index});
        ++use.insertions;
      }
    }
    d.databases.push_back(std::move(use));
  }
  for (const auto& v : data.variants)
    if (!all_variants.count(v)) {
      const std::vector<std::string> names(all_variants.begin(), all_variants.end());
      throw InputError("data.variants", "no database has a variant '" + v + "'" + did_you_mean(v, names) +
                                            " (variants: " + join(names) + ")");
    }

  const auto n = static_cast<Eigen::Index>(d.insertion_of.size());
  if (n == 0) {
    std::string dbs;
    for (const auto& p : paths) dbs += (dbs.empty() ? "" : ", ") + p.string();
    throw InputError("data", "no samples in " + dbs + " for statuses [" + join(data.statuses) + "]" +
                                 (data.variants.empty() ? "" : " and variants [" + join(data.variants) + "]") +
                                 "; the study must record them (dataset.record: true)");
  }
  // Row-major buffers -> column-major matrices (n x inputs, n x 6).
  d.inputs =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(in_rows.data(), n, n_in);
  d.outputs = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kSampleOutputs, Eigen::RowMajor>>(
      out_rows.data(), n, kSampleOutputs);

  if (data.max_samples > 0 && n > data.max_samples) {
    // A seeded uniform subset (partial Fisher-Yates), kept in reading order.
    std::vector<std::int64_t> idx(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), 0);
    Rng rng = Rng::for_trial(seed, kSubsetStream, 0);
    const auto m = static_cast<std::size_t>(data.max_samples);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng.next_u64() % (idx.size() - i));
      std::swap(idx[i], idx[j]);
    }
    idx.resize(m);
    std::sort(idx.begin(), idx.end());
    keep_rows(d, idx);
  }
  return d;
}

}  // namespace needlesteer::learn
