// The Python module `needlesteer._needlesteer` (docs/python.md): studies, trials stepped from
// Python, and the C++ errors as Python exceptions. A trial here is the CLI's trial: the same
// InsertionModel per variant, the same InsertionRun, the same seed per index (study/runner.cpp),
// so stepping it with its own controller gives the numbers the `step` table stores, bit for bit.
#include <pybind11/stl.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "control/insertion_trial.hpp"
#include "core/error.hpp"
#include "nn/input_layout.hpp"
#include "render.hpp"
#include "store/sqlite.hpp"
#include "study/runner.hpp"
#include "study/runner_math_threads.hpp"
#include "study/study.hpp"

namespace needlesteer::python {

py::array_t<double> points_to_numpy(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = points[i][k];
  return a;
}

py::array_t<double> coordinates_to_numpy(const Eigen::VectorXd& x) {
  const py::ssize_t n = x.size() / 3;
  py::array_t<double> a({n, py::ssize_t{3}});
  std::copy(x.data(), x.data() + 3 * n, a.mutable_data());
  return a;
}

namespace {

using control::InsertionModel;
using control::InsertionRun;

nn::InputLayout layout_named(const std::string& name) {
  const auto layout = nn::layout_from_name(name);
  if (!layout) throw InputError("layout", "'" + name + "' is not paper, needle-frame or needle-frame-ref");
  return *layout;
}

/// A loaded study and its variants' models, built on first use and shared by its trials.
class PyStudy {
 public:
  PyStudy(const std::string& path, const std::vector<std::string>& set, std::optional<int> trials) {
    study::StudyOverrides o;
    o.set = set;
    o.trials = trials;
    study_ = study::load_study(path, o);
    base_dir_ = std::filesystem::path(path).parent_path().string();  // as cmd_study.cpp
    models_.resize(study_.variants.size());
  }
  const study::Study& study() const { return study_; }

  int variant_index(const py::object& variant) const {
    if (variant.is_none()) return 0;
    if (py::isinstance<py::int_>(variant)) {
      const int v = variant.cast<int>();
      if (v < 0 || v >= static_cast<int>(study_.variants.size()))
        throw InputError("variant", "index " + std::to_string(v) + " is out of range: the study has " +
                                        std::to_string(study_.variants.size()) + " variant(s)");
      return v;
    }
    return study::select_variants(study_, {variant.cast<std::string>()}).front();  // the CLI's --variant message
  }

  std::shared_ptr<const InsertionModel> model(int v) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& m = models_[static_cast<std::size_t>(v)];
    if (!m) m = std::make_shared<const InsertionModel>(study_.variants[static_cast<std::size_t>(v)].config, base_dir_);
    return m;
  }

 private:
  study::Study study_;
  std::string base_dir_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const InsertionModel>> models_;
};

/// One trial of one variant, as the runner runs it, stepped from Python.
class PyTrial {
 public:
  PyTrial(std::shared_ptr<PyStudy> s, int variant, int index) : study_(std::move(s)), variant_(variant), index_(index) {
    if (index < 0) throw InputError("trial", "the trial index must be >= 0, got " + std::to_string(index));
    seed_ = study::trial_seed(study_->study().seed, index);
    {
      py::gil_scoped_release release;
      model_ = study_->model(variant);
    }
    reset();
  }

  void reset() {
    Busy busy(*this);
    py::gil_scoped_release release;
    run_.reset();
    last_.reset();
    reason_.clear();
    status_ = TrialStatus::kRunning;
    try {
      study::pin_math_threads_in_this_thread();
      run_.emplace(*model_, index_, seed_);
    } catch (const InputError& e) {  // as the trial program: a trial that cannot start is `failed`
      status_ = TrialStatus::kFailed;
      reason_ = e.what();
      return;
    }
    update_end();  // no stall check: a trial cannot stall before its first step
  }

  void step(const py::object& delta_x) {
    Vec6 external;
    const bool own = delta_x.is_none();
    if (!own) external = read_delta(delta_x);
    Busy busy(*this);
    if (status_ != TrialStatus::kRunning) {
      throw TrialEnded("trial " + std::to_string(index_) + " of variant '" + variant_name() + "' is " +
                       std::string(to_string(status_)) + (reason_.empty() ? "" : " (" + reason_ + ")") +
                       ": reset() starts it again");
    }
    py::gil_scoped_release release;
    try {
      last_ = run_->step(own ? nullptr : &external);
    } catch (const InputError&) {
      throw;                             // a refused command (not finite): nothing changed
    } catch (const NumericalError& e) {  // as the trial program
      status_ = TrialStatus::kDiverged;
      reason_ = std::string("step ") + std::to_string(run_->steps_done()) + ": " + e.what();
      return;
    } catch (const std::exception& e) {  // as the runner (run_guarded): `failed` with the reason
      status_ = TrialStatus::kFailed;
      reason_ = e.what();
      return;
    }
    if (std::string why; run_->stalled(&why)) {  // as the trial program: `failed`, before the end criteria
      status_ = TrialStatus::kFailed;
      reason_ = why;
      return;
    }
    update_end();
  }

  /// Runs to the end with the variant's own controller; the tip error of every step.
  std::vector<double> run_to_end() {
    std::vector<double> errors;
    while (status_ == TrialStatus::kRunning) {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C between steps
      step(py::none());
      if (last_ && status_ != TrialStatus::kDiverged && status_ != TrialStatus::kFailed)
        errors.push_back(last_->tip_error);
    }
    return errors;
  }

  bool done() const { return status_ != TrialStatus::kRunning; }
  std::string status() const { return std::string(to_string(status_)); }
  const std::string& reason() const { return reason_; }
  const std::string& end_reason() const { return end_reason_; }
  std::string variant_name() const { return study_->study().variants[static_cast<std::size_t>(variant_)].name; }
  int variant() const { return variant_; }
  int index() const { return index_; }
  std::uint64_t seed() const { return seed_; }
  const InsertionModel& model() const { return *model_; }

  const InsertionRun& run() const {
    if (!run_)
      throw TrialEnded("trial " + std::to_string(index_) + " of variant '" + variant_name() +
                       "' failed to start: " + reason_);
    return *run_;
  }
  const StepSample* last() const { return last_ ? &*last_ : nullptr; }

  /// The learned controllers' input row at the current state, in `layout`: what a fcn / rfcn
  /// would be given at the next step (the same computation as InsertionRun::step's context).
  Eigen::VectorXd observation(nn::InputLayout layout) const {
    const InsertionRun& r = run();
    const SimState& s = r.state();
    const double t = r.time(), dt = model_->config().simulation.dt;
    const ObjectiveReferences now = r.references(s, t, InsertionRun::Aim::kControl);
    const Objectives o = InsertionRun::objectives_against(s, now);
    nn::SampleGeometry g{.e_p = o.e_p,
                         .e_rcm = o.e_rcm,
                         .tip_direction = s.needle.tip_direction().normalized(),
                         .aim_direction = now.target_tangent.normalized(),
                         .entry_point = now.entry_point,
                         .target_step = r.references(s, t + dt, InsertionRun::Aim::kRecord).target - now.target};
    g.paper << r.robot().actual_pose().to_vector(), o.vector();
    return nn::layout_input(layout, g);
  }

  struct TrialEnded : std::runtime_error {
    using std::runtime_error::runtime_error;
  };

 private:
  // One Python thread at a time per trial (the GIL is released inside a step).
  struct Busy {
    explicit Busy(PyTrial& t) : t_(t) {
      if (t_.busy_.exchange(true))
        throw std::runtime_error("this trial is being stepped by another thread: use one trial per thread");
    }
    ~Busy() { t_.busy_.store(false); }
    PyTrial& t_;
  };

  static Vec6 read_delta(const py::object& o) {
    py::array_t<double, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
    } catch (const py::error_already_set&) {
    }
    if (!a) throw InputError("delta_x", "expected 6 numbers (dx, dy, dz, rx, ry, rz: m, rad) or None");
    if (a.ndim() != 1 || a.shape(0) != 6) {
      std::string shape = "(";
      for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
      shape += a.ndim() == 1 ? ",)" : ")";
      throw InputError("delta_x", "expected shape (6,) (dx, dy, dz, rx, ry, rz: m, rad), got " + shape);
    }
    Vec6 d;
    for (int i = 0; i < 6; ++i) d[i] = a.at(i);
    return d;
  }

  void update_end() {
    std::string why;
    if (run_->finished(&why)) {
      status_ = TrialStatus::kDone;
      end_reason_ = why;
    }
  }

  std::shared_ptr<PyStudy> study_;
  int variant_ = 0, index_ = 0;
  std::uint64_t seed_ = 0;
  std::shared_ptr<const InsertionModel> model_;
  std::optional<InsertionRun> run_;
  std::optional<StepSample> last_;
  TrialStatus status_ = TrialStatus::kRunning;
  std::string reason_, end_reason_;
  std::atomic<bool> busy_{false};
};

py::dict step_dict(const StepSample& s) {
  py::dict d;
  d["step"] = s.step;
  d["t"] = s.t;
  d["tip"] = to_numpy(s.tip);
  d["target"] = to_numpy(s.target);
  d["tip_error"] = s.tip_error;
  d["theta1"] = s.theta1;
  d["theta2"] = s.theta2;
  d["rcm_error"] = s.rcm_error;
  d["depth"] = s.depth;
  d["cmd_pose"] = to_numpy(s.cmd_pose);
  d["eef_pose"] = to_numpy(s.eef_pose);
  d["delta_x"] = to_numpy(s.delta_x);
  d["base_force"] = to_numpy(s.base_force);
  d["joints"] = to_numpy(s.joints);
  d["mm_ms"] = s.mm_ms;
  d["inv_ms"] = s.inv_ms;
  d["fe_ms"] = s.fe_ms;
  d["n_constraints"] = s.n_constraints;
  d["solver_iterations"] = s.solver_iterations;
  return d;
}

}  // namespace

void bind_trials(py::module_& m) {
  py::class_<PyStudy, std::shared_ptr<PyStudy>>(m, "Study", "A loaded, resolved study (load_study)")
      .def_property_readonly("name", [](const PyStudy& s) { return s.study().name; })
      .def_property_readonly("description", [](const PyStudy& s) { return s.study().description; })
      .def_property_readonly("source_path", [](const PyStudy& s) { return s.study().source_path; })
      .def_property_readonly("seed", [](const PyStudy& s) { return s.study().seed; })
      .def_property_readonly(
          "trials", [](const PyStudy& s) { return s.study().trials; }, "trials per variant")
      .def_property_readonly("variants",
                             [](const PyStudy& s) {
                               std::vector<std::string> names;
                               for (const auto& v : s.study().variants) names.push_back(v.name);
                               return names;
                             })
      .def_property_readonly("controllers",
                             [](const PyStudy& s) {
                               std::vector<std::string> kinds;
                               for (const auto& v : s.study().variants) kinds.push_back(v.controller);
                               return kinds;
                             })
      .def_property_readonly("resolved_yaml", [](const PyStudy& s) { return s.study().resolved_yaml; })
      .def_property_readonly("content_hash", [](const PyStudy& s) { return s.study().content_hash; })
      .def(
          "variant_yaml",
          [](const PyStudy& s, const py::object& v) {
            return s.study().variants[static_cast<std::size_t>(s.variant_index(v))].resolved_yaml;
          },
          py::arg("variant") = py::none(), "the variant's resolved trial configuration (YAML)")
      .def(
          "trial_seed", [](const PyStudy& s, int i) { return study::trial_seed(s.study().seed, i); }, py::arg("index"))
      .def(
          "trial",
          [](const std::shared_ptr<PyStudy>& s, const py::object& variant, int index) {
            return std::make_shared<PyTrial>(s, s->variant_index(variant), index);
          },
          py::arg("variant") = py::none(), py::arg("index") = 0,
          "Trial `index` of `variant` (name or index; None: the first), at t = 0")
      .def("__repr__", [](const PyStudy& s) {
        return "<needlesteer.Study '" + s.study().name + "': " + std::to_string(s.study().variants.size()) +
               " variant(s) x " + std::to_string(s.study().trials) + " trial(s)>";
      });

  py::class_<PyTrial, std::shared_ptr<PyTrial>>(m, "Trial", "One trial stepped from Python (Study.trial)")
      .def("reset", &PyTrial::reset, "back to t = 0 (the same trajectory and seed)")
      .def("step", &PyTrial::step, py::arg("delta_x") = py::none(),
           "One control step: None, the variant's own controller; 6 numbers (dx, dy, dz, rx, ry, rz: m, rad, "
           "world), that Delta X, through the robot and its speed limits. The GIL is released meanwhile.")
      .def("run", &PyTrial::run_to_end, "steps with the own controller to the end; returns every step's tip error")
      .def_property_readonly("done", &PyTrial::done)
      .def_property_readonly("status", &PyTrial::status, "running, done, diverged or failed")
      .def_property_readonly("reason", &PyTrial::reason, "why it diverged or failed ('' otherwise)")
      .def_property_readonly("end_reason", &PyTrial::end_reason, "which end criterion held (done)")
      .def_property_readonly("variant", &PyTrial::variant_name)
      .def_property_readonly("index", &PyTrial::index)
      .def_property_readonly("seed", &PyTrial::seed)
      .def_property_readonly("steps", [](const PyTrial& t) { return t.run().steps_done(); })
      .def_property_readonly("max_steps", [](const PyTrial& t) { return t.model().max_steps(); })
      .def_property_readonly("dt", [](const PyTrial& t) { return t.model().config().simulation.dt; })
      .def_property_readonly(
          "step_limits",
          [](const PyTrial& t) {
            const auto& c = t.model().config();
            return py::make_tuple(c.robot.max_linear_speed * c.simulation.dt,
                                  c.robot.max_angular_speed * c.simulation.dt);
          },
          "(m, rad): how far the robot moves the EEF in one step at most (robot.max_*_speed x dt)")
      .def_property_readonly("t", [](const PyTrial& t) { return t.run().time(); })
      .def_property_readonly(
          "tip_error",
          [](const PyTrial& t) {
            return t.last() ? t.last()->tip_error : t.run().objectives().e_p.norm();  // = step.tip_error
          },
          "|q_target - q_tip| (m), the value the step table stores")
      .def_property_readonly(
          "errors", [](const PyTrial& t) { return to_numpy(t.run().objectives().vector()); },
          "T of eq. 12 (8: e_p m, theta1 rad, theta2 rad, e_rcm m), as the step table's columns")
      .def_property_readonly("rcm_error", [](const PyTrial& t) { return t.run().objectives().e_rcm.norm(); })
      .def_property_readonly("depth", [](const PyTrial& t) { return t.run().depth(); })
      .def_property_readonly(
          "eef_pose", [](const PyTrial& t) { return to_numpy(t.run().robot().actual_pose().to_vector()); },
          "actual EEF pose (x, y, z, rx, ry, rz: m, rotation vector rad)")
      .def_property_readonly("commanded_pose",
                             [](const PyTrial& t) { return to_numpy(t.run().robot().commanded_pose().to_vector()); })
      .def_property_readonly("joints", [](const PyTrial& t) { return to_numpy(t.run().robot().joints()); })
      .def_property_readonly("tip", [](const PyTrial& t) { return to_numpy(t.run().state().needle.tip()); })
      .def_property_readonly(
          "tip_direction",
          [](const PyTrial& t) { return to_numpy(Vec3(t.run().state().needle.tip_direction().normalized())); })
      .def_property_readonly(
          "target", [](const PyTrial& t) { return to_numpy(t.run().virtual_target()); }, "the virtual target (m)")
      .def_property_readonly(
          "final_target", [](const PyTrial& t) { return to_numpy(t.run().rest_path().end()); },
          "the trajectory's end at rest (trial.target_*)")
      .def_property_readonly("entry_point", [](const PyTrial& t) { return to_numpy(t.run().entry_point()); })
      .def_property_readonly(
          "needle_nodes", [](const PyTrial& t) { return points_to_numpy(t.run().state().needle.x); },
          "(n, 3) m, base first")
      .def_property_readonly(
          "tissue_nodes", [](const PyTrial& t) { return coordinates_to_numpy(t.run().state().tissue.x); },
          "(n, 3) m, current positions")
      .def_property_readonly("tissue_rest_nodes",
                             [](const PyTrial& t) { return points_to_numpy(t.model().scene().mesh().nodes); })
      .def_property_readonly("tissue_tets",
                             [](const PyTrial& t) {
                               const auto& tets = t.model().scene().mesh().tets;
                               py::array_t<int> a({static_cast<py::ssize_t>(tets.size()), py::ssize_t{4}});
                               auto m = a.mutable_unchecked<2>();
                               for (std::size_t e = 0; e < tets.size(); ++e)
                                 for (int k = 0; k < 4; ++k) m(static_cast<py::ssize_t>(e), k) = tets[e][k];
                               return a;
                             })
      .def(
          "observation",
          [](const PyTrial& t, const std::string& layout) { return to_numpy(t.observation(layout_named(layout))); },
          py::arg("layout") = "paper",
          "the learned controllers' input row for the next step: paper (14), needle-frame (21), needle-frame-ref (24)")
      .def_property_readonly(
          "last_step",
          [](const PyTrial& t) -> py::object {
            if (!t.last()) return py::none();
            return step_dict(*t.last());
          },
          "the last step's record (the step table's row), None before the first step")
      .def_property_readonly(
          "sample",
          [](const PyTrial& t) -> py::object {
            if (!t.last()) return py::none();
            const LearningSample& s = t.run().last_sample();
            py::dict d;
            d["step"] = s.step;
            d["input"] = to_numpy(s.input);
            d["label"] = to_numpy(s.output);
            d["relabelled"] = s.relabelled;
            d["executed"] = to_numpy(s.relabelled ? s.executed : s.output);
            d["tip_direction"] = to_numpy(s.tip_direction);
            d["aim_direction"] = to_numpy(s.aim_direction);
            d["entry_point"] = to_numpy(s.entry_point);
            d["target_step"] = to_numpy(s.target_step);
            return d;
          },
          "the last step's learning sample (the sample table's row): input, label (the dataset.label_with "
          "expert's Delta X, or the executed one), executed")
      .def(
          "render",
          [](const PyTrial& t, const std::string& view, int width, int height) {
            const Image img = render_trial(t.run(), t.model(), view, width, height);
            py::array_t<std::uint8_t> a({img.height, img.width, 3});
            std::copy(img.rgb.begin(), img.rgb.end(), a.mutable_data());
            return a;
          },
          py::arg("view") = "xz", py::arg("width") = 640, py::arg("height") = 400,
          "the insertion now as an RGB image (height, width, 3) uint8")
      .def("__repr__", [](const PyTrial& t) {
        return "<needlesteer.Trial " + t.variant_name() + "#" + std::to_string(t.index()) + " " + t.status() + ">";
      });
}

}  // namespace needlesteer::python

PYBIND11_MODULE(_needlesteer, m) {
  namespace py = pybind11;
  using namespace needlesteer;
  m.doc() = "needlesteer's C++ core (docs/python.md); import needlesteer, not this module";
  // The C++ errors with the CLI's messages (what `needlesteer` prints after "error: ").
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NumericalError> numerical_error(m, "NumericalError", PyExc_ArithmeticError);
  static py::exception<store::StoreError> store_error(m, "StoreError", PyExc_OSError);
  static py::exception<python::PyTrial::TrialEnded> trial_ended(m, "TrialEnded", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const NumericalError& e) {
      numerical_error(e.what());
    } catch (const store::StoreError& e) {
      store_error(e.what());
    } catch (const python::PyTrial::TrialEnded& e) {
      trial_ended(e.what());
    }
  });
  // Trials are the parallelism (threads of Python): BLAS and OpenMP stay single-threaded in them,
  // as in `needlesteer study` (study/runner_math_threads.hpp), so trials give the CLI's numbers.
  m.def("pin_math_threads", &study::pin_math_library_threads,
        "OMP/OPENBLAS_NUM_THREADS=1, as `needlesteer study` does (load_study calls it)");
  m.def(
      "load_study",
      [](const std::string& path, const std::vector<std::string>& set, std::optional<int> trials) {
        study::pin_math_library_threads();
        return std::make_shared<python::PyStudy>(path, set, trials);
      },
      py::arg("path"), py::arg("set") = std::vector<std::string>{}, py::arg("trials") = py::none(),
      "Reads, checks and resolves a study as `needlesteer study` does: `set` are its --set key=value items, "
      "`trials` its --trials. InputError (file:line:column: key: ...) on bad input.");
  m.def("layouts", [] {
    std::vector<std::string> names;
    for (auto l : nn::kAllLayouts) names.emplace_back(nn::layout_name(l));
    return names;
  });
  m.def(
      "layout_inputs", [](const std::string& layout) { return nn::layout_input_names(python::layout_named(layout)); },
      py::arg("layout") = "paper");
  m.def(
      "layout_outputs", [](const std::string& layout) { return nn::layout_output_names(python::layout_named(layout)); },
      py::arg("layout") = "paper");
  m.attr("source_dir") = NEEDLESTEER_SOURCE_DIR;
  python::bind_trials(m);
  python::bind_data(m);
}
