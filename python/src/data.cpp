// Results databases and the learning dataset from Python (docs/python.md): open_results reads a
// study's stored runs; dataset gives the `sample` rows with the training loader's split and
// scalers, through the loader's own code (learn/training_loader, learn/dataset, learn/split),
// so a PyTorch user trains on exactly the rows and numbers `needlesteer train` sees.
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "core/error.hpp"
#include "learn/dataset.hpp"
#include "learn/split.hpp"
#include "learn/training_loader.hpp"
#include "store/results_db.hpp"
#include "store/sqlite.hpp"
#include "study/overrides.hpp"

namespace needlesteer::python {
namespace {

template <typename M>
py::array_t<typename M::Scalar> matrix_to_numpy(const M& m) {
  using S = typename M::Scalar;
  py::array_t<S> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto v = a.template mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) v(r, c) = m(r, c);
  return a;
}

/// A results database opened for reading from Python.
class PyResults {
 public:
  explicit PyResults(const std::string& path) : db_(path, ResultsDb::Open::kExisting) {
    if (!db_.study()) throw InputError(path, "holds no study (run `needlesteer study` into it first)");
  }

  py::dict study() {
    const StudyRecord s = *db_.study();
    py::dict d;
    d["name"] = s.name;
    d["source_path"] = s.source_path;
    d["trials"] = s.trials;
    d["seed"] = s.seed;
    d["content_hash"] = s.content_hash;
    d["resolved_yaml"] = s.resolved_yaml;
    d["program_version"] = s.program_version;
    d["git_revision"] = s.git_revision;
    return d;
  }
  std::vector<std::string> variants() {
    std::vector<std::string> names;
    for (const VariantRecord& v : db_.variants()) names.push_back(v.name);
    return names;
  }

  /// The trial table (optionally one variant's) as columns.
  py::dict trials(const std::optional<std::string>& variant) {
    return query("SELECT v.name AS variant, t.* FROM trial t JOIN variant v ON t.variant_id = v.id" +
                     std::string(variant ? " WHERE v.name = ?1" : "") + " ORDER BY v.idx, t.trial_index",
                 variant, std::nullopt);
  }
  /// One trial's step table as columns (every stored step, in order).
  py::dict steps(const std::string& variant, int trial) {
    py::dict d = query(
        "SELECT s.* FROM step s JOIN trial t ON s.trial_id = t.id JOIN variant v ON t.variant_id = v.id"
        " WHERE v.name = ?1 AND t.trial_index = ?2 ORDER BY s.step",
        variant, trial);
    if (py::len(d["step"]) == 0) throw InputError(variant, "trial " + std::to_string(trial) + ": no stored steps");
    return d;
  }

 private:
  // Columns: TEXT as lists of str, integers as int64, reals as float64 (NULL: NaN).
  py::dict query(const std::string& sql, const std::optional<std::string>& text, std::optional<int> number) {
    Statement st(db_.db(), sql);
    if (text) st.bind(1, *text);
    if (number) st.bind(2, *number);
    std::vector<std::string> names;
    for (int c = 0; c < st.column_count(); ++c) names.push_back(st.column_name(c));
    std::vector<std::vector<double>> reals(names.size());
    std::vector<std::vector<std::string>> texts(names.size());
    std::vector<char> is_text(names.size(), 0), is_int(names.size(), 0);
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string& n = names[c];
      is_text[c] = n == "variant" || n == "status" || n == "reason" || n == "finished_at" || n == "owner";
      is_int[c] = n == "step" || n == "trial_index" || n == "seed" || n == "n_steps" || n == "id" ||
                  n == "variant_id" || n == "trial_id" || n == "n_constraints" || n == "solver_iterations";
    }
    std::vector<std::vector<std::int64_t>> ints(names.size());
    while (st.step())
      for (std::size_t c = 0; c < names.size(); ++c) {
        const int col = static_cast<int>(c);
        if (is_text[c]) texts[c].push_back(st.column_text(col));
        else if (is_int[c]) ints[c].push_back(st.column_int(col));
        else reals[c].push_back(st.column_double(col));
      }
    py::dict d;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (is_text[c]) d[py::str(names[c])] = texts[c];
      else if (is_int[c])
        d[py::str(names[c])] = py::array_t<std::int64_t>(static_cast<py::ssize_t>(ints[c].size()), ints[c].data());
      else d[py::str(names[c])] = py::array_t<double>(static_cast<py::ssize_t>(reals[c].size()), reals[c].data());
    }
    return d;
  }

  ResultsDb db_;
};

/// The rows of one part (or all) with the loader's split and scalers.
struct PyDataset {
  std::string layout, part;
  std::vector<std::string> input_names, output_names;
  py::array_t<double> inputs, labels;               // raw: m, rad (the layout's frame)
  py::array_t<float> scaled_inputs, scaled_labels;  // standardized float32, what training sees
  py::array_t<std::int64_t> insertion;              // per row: index into insertions
  py::array_t<std::uint8_t> parts;                  // per row: 0 train, 1 validation, 2 test
  std::vector<py::tuple> insertions;                // (database, variant, trial_index)
  py::array_t<double> input_mean, input_scale, output_mean, output_scale;
  std::uint64_t seed = 0;
};

std::optional<Part> part_named(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  if (*name == "train") return Part::kTrain;
  if (*name == "validation") return Part::kValidation;
  if (*name == "test") return Part::kTest;
  throw InputError("split", "'" + *name + "' is not train, validation or test (None: every row)");
}

PyDataset make_dataset(const std::vector<std::string>& databases, const std::optional<std::string>& training_file,
                       const std::optional<std::string>& layout,
                       const std::optional<std::vector<std::string>>& variants, const std::vector<std::string>& set,
                       const std::optional<std::string>& split) {
  const std::optional<Part> want = part_named(split);
  std::vector<std::filesystem::path> paths;
  TrainingConfig cfg;
  if (training_file) {  // the training file, as `needlesteer train FILE --set ...` reads it
    if (!databases.empty()) throw InputError("dataset", "give the databases or a training file (train=), not both");
    TrainingOverrides o;
    o.set = set;
    const TrainingSpec spec = load_training(*training_file, o);
    cfg = spec.config;
    paths = spec.database_paths();
  } else {  // the training file's defaults with these databases, and --set items on them
    if (databases.empty()) throw InputError("dataset", "no database given");
    cfg.data.databases = databases;
    for (const std::string& text : set) {
      const study::SetItem item = study::parse_set_item(text);
      if (!item.variant.empty())
        throw InputError(item.source().name,
                         "variants: unknown key; a training file has the sections train, data, "
                         "network, optimizer, output");
      apply_training_yaml(item.tree, item.source(), cfg);
    }
    const SplitConfig& s = cfg.data.split;
    if (std::abs(s.train + s.validation + s.test - 1.0) > 1e-9)
      throw InputError("data.split", "train + validation + test must be 1");
    for (const std::string& d : databases) paths.emplace_back(d);
  }
  if (layout) cfg.network.layout = *layout;
  if (variants) cfg.data.variants = *variants;
  const auto net_layout = nn::layout_from_name(cfg.network.layout);
  if (!net_layout)
    throw InputError("layout", "'" + cfg.network.layout + "' is not paper, needle-frame or needle-frame-ref");

  // learn/training_run.cpp: load_dataset and prepare_data with train.seed.
  const std::uint64_t seed = cfg.train.seed;
  Dataset d;
  PreparedData prepared;
  std::vector<Part> of_insertion;
  {
    py::gil_scoped_release release;
    d = load_dataset(cfg.data, paths, seed, *net_layout);
    prepared = prepare_data(d, cfg.data.split, seed);
    of_insertion = split_insertions(d.insertions.size(), cfg.data.split, seed);  // prepare_data's split
  }
  std::vector<Eigen::Index> rows;
  std::array<Eigen::Index, kParts> next{};               // row of each part's matrix
  std::vector<std::pair<int, Eigen::Index>> scaled_row;  // (part, row in it) of each selected row
  for (std::size_t r = 0; r < d.insertion_of.size(); ++r) {
    const Part p = of_insertion[static_cast<std::size_t>(d.insertion_of[r])];
    const auto pi = static_cast<std::size_t>(p);
    if (!want || *want == p) {
      rows.push_back(static_cast<Eigen::Index>(r));
      scaled_row.emplace_back(static_cast<int>(pi), next[pi]);
    }
    ++next[pi];
  }
  PyDataset out;
  out.layout = cfg.network.layout;
  out.part = split.value_or("");
  out.seed = seed;
  out.input_names = nn::layout_input_names(*net_layout);
  out.output_names = nn::layout_output_names(*net_layout);
  out.inputs = matrix_to_numpy(Eigen::MatrixXd(d.inputs(rows, Eigen::all)));
  out.labels = matrix_to_numpy(Eigen::MatrixXd(d.outputs(rows, Eigen::all)));
  RowMatrixXf si(static_cast<Eigen::Index>(rows.size()), d.inputs.cols()),
      so(static_cast<Eigen::Index>(rows.size()), d.outputs.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PartData& part = prepared.parts[static_cast<std::size_t>(scaled_row[i].first)];
    si.row(static_cast<Eigen::Index>(i)) = part.inputs.row(scaled_row[i].second);
    so.row(static_cast<Eigen::Index>(i)) = part.outputs.row(scaled_row[i].second);
  }
  out.scaled_inputs = matrix_to_numpy(si);
  out.scaled_labels = matrix_to_numpy(so);
  out.insertion = py::array_t<std::int64_t>(static_cast<py::ssize_t>(rows.size()));
  out.parts = py::array_t<std::uint8_t>(static_cast<py::ssize_t>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int ins = d.insertion_of[static_cast<std::size_t>(rows[i])];
    out.insertion.mutable_at(static_cast<py::ssize_t>(i)) = ins;
    out.parts.mutable_at(static_cast<py::ssize_t>(i)) =
        static_cast<std::uint8_t>(of_insertion[static_cast<std::size_t>(ins)]);
  }
  for (const Insertion& ins : d.insertions)
    out.insertions.push_back(py::make_tuple(d.databases[static_cast<std::size_t>(ins.database)].path.string(),
                                            ins.variant, ins.trial_index));
  out.input_mean = to_numpy(prepared.input_scaler.mean);
  out.input_scale = to_numpy(prepared.input_scaler.scale);
  out.output_mean = to_numpy(prepared.output_scaler.mean);
  out.output_scale = to_numpy(prepared.output_scaler.scale);
  return out;
}

}  // namespace

void bind_data(py::module_& m) {
  py::class_<PyResults>(m, "Results", "A results database (open_results)")
      .def_property_readonly("study", &PyResults::study)
      .def_property_readonly("variants", &PyResults::variants)
      .def("trials", &PyResults::trials, py::arg("variant") = py::none(), "the trial table as columns")
      .def("steps", &PyResults::steps, py::arg("variant"), py::arg("trial"),
           "one trial's step table as columns (NumPy arrays)");
  m.def(
      "open_results", [](const std::string& path) { return std::make_unique<PyResults>(path); }, py::arg("path"),
      "Opens a results database of `needlesteer study` (InputError for a missing or foreign file)");

  py::class_<PyDataset>(m, "Dataset", "Learning samples with the training loader's split and scalers (dataset)")
      .def_readonly("layout", &PyDataset::layout)
      .def_readonly("split", &PyDataset::part)
      .def_readonly("seed", &PyDataset::seed)
      .def_readonly("input_names", &PyDataset::input_names)
      .def_readonly("output_names", &PyDataset::output_names)
      .def_readonly("inputs", &PyDataset::inputs)
      .def_readonly("labels", &PyDataset::labels)
      .def_readonly("scaled_inputs", &PyDataset::scaled_inputs)
      .def_readonly("scaled_labels", &PyDataset::scaled_labels)
      .def_readonly("insertion", &PyDataset::insertion)
      .def_readonly("parts", &PyDataset::parts)
      .def_readonly("insertions", &PyDataset::insertions)
      .def_readonly("input_mean", &PyDataset::input_mean)
      .def_readonly("input_scale", &PyDataset::input_scale)
      .def_readonly("output_mean", &PyDataset::output_mean)
      .def_readonly("output_scale", &PyDataset::output_scale)
      .def("__len__", [](const PyDataset& d) { return d.inputs.shape(0); });
  m.def("_dataset", &make_dataset, py::arg("databases"), py::arg("train"), py::arg("layout"), py::arg("variants"),
        py::arg("set"), py::arg("split"));
}

}  // namespace needlesteer::python
