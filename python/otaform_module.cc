// _otaform: the C++ core of `import otaform` (python/otaform/__init__.py wraps it). The same
// objects as `otaform sim`, `analyze` and `sweep`: a scenario loaded and validated by config/,
// a run simulated by sim::simulate_run into a recording in memory (and, when asked, into the
// same RunRecorder files as `otaform sim`), the theory of analysis/run_theory.h computed from
// that recording. The GIL is released while C++ runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_data.h"
#include "analysis/run_theory.h"
#include "analysis/sweep.h"
#include "config/json_file.h"
#include "config/scenario_error.h"
#include "config/scenario_loader.h"
#include "core/metrics.h"
#include "core/schedule.h"
#include "output/run_recorder.h"
#include "sim/simulator.h"

namespace py = pybind11;

namespace otaform::python {
namespace {

/// A numpy array of `shape` holding a copy of `values` (row-major).
template <typename T>
py::array_t<T> array(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

/// JSON to Python (dict, list, numbers, strings) through the json module: exact for doubles
/// (nlohmann writes the shortest text that reads back the same double).
py::object to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

/// One run's instants in memory: what agents.csv, rounds.csv and weights.csv hold, and the
/// RunData (analysis/run_data.h) its theory is computed from; the summary entry of summary.json
/// from the same tally RunRecorder keeps.
class Recording : public output::InstantSink {
 public:
  explicit Recording(const core::RunSpec& run)
      : run_(run), n_(static_cast<int>(run.agents.size())) {
    data_.n_agents = n_;
    data_.has_weights = true;
  }

  void record(const output::InstantRecord& in) override {
    std::vector<core::Vec2> shifted, positions;
    for (const output::AgentSample& a : in.agents) {
      shifted.push_back(a.shifted());
      positions.push_back(a.position);
      heading_.push_back(a.heading);
    }
    disagreement_.push_back(core::disagreement(shifted));
    data_.times.push_back(in.t);
    data_.realised.positions.push_back(positions);
    tally_.add_instant(in.t, core::formation_mse(shifted), in.latency_ms);
    if (in.weights.size() == 0) return;  // the final instant: no round
    const core::TransmissionCount round =
        core::round_transmissions(in.active_links, run_.channel.duplex.groups);
    ota_.push_back(round.ota);
    node_to_node_.push_back(round.node_to_node);
    active_links_.push_back(in.active_links);
    std::vector<core::Vec2> references;
    for (const output::AgentSample& a : in.agents) {
      references.push_back(a.reference);
      held_.push_back(a.held);
    }
    data_.realised.references.push_back(references);
    data_.weights.push_back(in.weights);
    tally_.add_round(round, in);
    tally_.add_agents(in.agents);
  }

  /// The arrays, as a dict of numpy arrays (K rounds, n agents): times, positions, references and
  /// H_k from the RunData, the MSE from the tally, the rest as recorded.
  py::dict arrays() const {
    const auto instants = static_cast<py::ssize_t>(data_.times.size());
    const auto rounds = static_cast<py::ssize_t>(ota_.size());
    const auto n = static_cast<py::ssize_t>(n_);
    const auto flat = [](const std::vector<std::vector<core::Vec2>>& points) {
      std::vector<double> xy;
      for (const auto& instant : points) {
        for (const core::Vec2& p : instant) xy.insert(xy.end(), {p.x(), p.y()});
      }
      return xy;
    };
    // H_k as COO: weights.csv's rows (k, i, j, h), nonzeros only.
    std::vector<int> h_round, h_row, h_col;
    std::vector<double> h_value;
    for (std::size_t k = 0; k < data_.weights.size(); ++k) {
      const core::SparseMatrix& h = data_.weights[k];
      for (int i = 0; i < h.rows(); ++i) {
        for (core::SparseMatrix::InnerIterator it(h, i); it; ++it) {
          if (it.value() == 0.0) continue;
          h_round.push_back(static_cast<int>(k));
          h_row.push_back(i);
          h_col.push_back(static_cast<int>(it.col()));
          h_value.push_back(it.value());
        }
      }
    }
    py::dict d;
    d["t"] = array(data_.times, {instants});
    d["positions"] = array(flat(data_.realised.positions), {instants, n, 2});
    d["headings"] = array(heading_, {instants, n});
    d["references"] = array(flat(data_.realised.references), {rounds, n, 2});
    d["held"] = array(held_, {rounds, n}).attr("astype")("bool");
    d["mse"] = array(tally_.mse, {instants});
    d["disagreement"] = array(disagreement_, {instants});
    d["ota_transmissions"] = array(ota_, {rounds});
    d["node_to_node_transmissions"] = array(node_to_node_, {rounds});
    d["active_links"] = array(active_links_, {rounds});
    const auto nnz = static_cast<py::ssize_t>(h_value.size());
    d["weights_round"] = array(h_round, {nnz});
    d["weights_row"] = array(h_row, {nnz});
    d["weights_col"] = array(h_col, {nnz});
    d["weights_value"] = array(h_value, {nnz});
    return d;
  }
  nlohmann::json summary() const { return output::run_summary(run_, tally_); }
  const analysis::RunData& data() const { return data_; }
  const core::RunSpec& run() const { return run_; }

 private:
  core::RunSpec run_;
  int n_;
  std::vector<double> heading_, disagreement_;
  std::vector<std::uint8_t> held_;
  std::vector<long long> ota_, node_to_node_;
  std::vector<int> active_links_;
  analysis::RunData data_;
  output::RunTally tally_;
};

/// Every instant to both sinks: the recording and, when asked, the files of `otaform sim`.
class Tee : public output::InstantSink {
 public:
  Tee(output::InstantSink& a, output::InstantSink* b) : a_(a), b_(b) {}
  void record(const output::InstantRecord& in) override {
    if (b_ != nullptr) b_->record(in);
    a_.record(in);
  }

 private:
  output::InstantSink& a_;
  output::InstantSink* b_;
};

const core::RunSpec& run_of(const core::Scenario& scenario, const py::object& which) {
  if (py::isinstance<py::int_>(which)) {
    const auto k = which.cast<long long>();
    if (k < 0 || k >= static_cast<long long>(scenario.runs.size())) {
      throw py::index_error("run " + std::to_string(k) + ": expected 0 <= run < " +
                            std::to_string(scenario.runs.size()) + " (the scenario's runs)");
    }
    return scenario.runs[static_cast<std::size_t>(k)];
  }
  const auto slug = which.cast<std::string>();
  std::string slugs;
  for (const core::RunSpec& run : scenario.runs) {
    if (run.slug == slug) return run;
    slugs += (slugs.empty() ? "" : ", ") + run.slug;
  }
  throw py::key_error("run '" + slug + "': expected one of " + slugs);
}

std::unique_ptr<Recording> simulate(const core::Scenario& scenario, const py::object& which,
                                    const std::optional<std::filesystem::path>& out) {
  const core::RunSpec& run = run_of(scenario, which);
  auto recording = std::make_unique<Recording>(run);
  py::gil_scoped_release unlocked;
  std::unique_ptr<output::RunRecorder> files;
  if (out) files = std::make_unique<output::RunRecorder>(*out, run);
  Tee both(*recording, files.get());
  sim::simulate_run(run, both);
  if (files) files->close();
  return recording;
}

nlohmann::json analyze(const Recording& recording, int max_window, int sigma_grid) {
  analysis::TheoryOptions options;
  options.max_window = max_window;
  options.sigma_grid = sigma_grid;
  analysis::RunTheory theory;
  {
    py::gil_scoped_release unlocked;
    theory = analysis::compute_run_theory(recording.run(), recording.data(), options);
  }
  return analysis::theory_json(theory, recording.run());
}

py::dict run_info(const core::RunSpec& run) {
  py::dict d;
  d["slug"] = run.slug;
  d["label"] = run.label;
  d["seed"] = run.seed;
  d["agents"] = run.agents.size();
  d["rounds"] = core::Schedule(run.timing, run.seed).rounds();
  d["horizon"] = run.timing.horizon;
  d["T_min"] = run.timing.T_min;
  d["T_max"] = run.timing.T_max;
  return d;
}

py::dict sweep_row(const analysis::SweepSpec& spec, const analysis::SweepRow& row) {
  py::dict d;
  d["point"] = row.point;
  py::dict values;
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    values[spec.axes[a].path.c_str()] = row.values[a];
  d["values"] = values;
  d["seed"] = row.seed;
  d["outcome"] = row.outcome;
  d["decay_rate"] = row.decay_rate;
  d["mse_final"] = row.mse_final;
  d["mse_floor"] = row.mse_floor;
  d["mse_floor_predicted"] = row.mse_floor_predicted;
  d["theorem1_T_star"] = row.t_star;
  d["T_min"] = row.t_min;
  d["theorem1"] = row.theorem1;
  d["theorem2_min_margin"] = row.theorem2_margin;
  d["theorem2"] = row.theorem2;
  d["wall_ms"] = row.wall_ms;
  d["error"] = row.error;
  return d;
}

}  // namespace
}  // namespace otaform::python

PYBIND11_MODULE(_otaform, m) {
  using namespace otaform;          // NOLINT(google-build-using-namespace)
  using namespace otaform::python;  // NOLINT(google-build-using-namespace)
  m.doc() = "otaform's C++ core: scenarios, the simulator, the theory, sweeps";
  // A scenario that cannot be run: ValueError with the message `otaform` prints after
  // "otaform: " ("invalid scenario: runs[1].agents[3].dynamics.kappa = 1.2, expected ...").
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, (std::string("invalid scenario: ") + e.what()).c_str());
    }
  });

  py::class_<core::Scenario>(m, "Scenario")
      .def_readonly("name", &core::Scenario::name)
      .def_readonly("seed", &core::Scenario::seed)
      .def_readonly("hash", &core::Scenario::hash)
      .def_property_readonly("runs",
                             [](const core::Scenario& s) {
                               py::list runs;
                               for (const core::RunSpec& run : s.runs) runs.append(run_info(run));
                               return runs;
                             })
      .def("__repr__", [](const core::Scenario& s) {
        return "<otaform.Scenario '" + s.name + "', " + std::to_string(s.runs.size()) + " runs>";
      });

  m.def(
      "load_scenario",
      [](const std::filesystem::path& file, std::optional<std::uint64_t> seed) {
        py::gil_scoped_release unlocked;
        return config::load_scenario(file, seed);
      },
      py::arg("file"), py::arg("seed") = py::none(),
      "Reads, validates and resolves a scenario file (trace files relative to it)");
  m.def(
      "parse_scenario",
      [](const std::string& text, const std::filesystem::path& base_dir,
         std::optional<std::uint64_t> seed) {
        py::gil_scoped_release unlocked;
        return config::parse_scenario(config::parse_json_text(text, "scenario"), base_dir, seed);
      },
      py::arg("text"), py::arg("base_dir") = ".", py::arg("seed") = py::none(),
      "The same for a scenario's JSON text (trace files relative to base_dir)");

  py::class_<Recording>(m, "Recording")
      .def_property_readonly("slug", [](const Recording& r) { return r.run().slug; })
      .def("arrays", &Recording::arrays)
      .def("summary", [](const Recording& r) { return to_python(r.summary()); })
      .def(
          "analyze",
          [](const Recording& r, int max_window, int sigma_grid) {
            return to_python(analyze(r, max_window, sigma_grid));
          },
          py::arg("max_window") = 10, py::arg("sigma_grid") = 400);

  m.def("simulate", &simulate, py::arg("scenario"), py::arg("run") = 0, py::arg("out") = py::none(),
        "Runs one run of the scenario (index or slug); with `out`, also writes the run's "
        "DIR/<slug>/ files as `otaform sim` does");

  py::class_<analysis::SweepSpec>(m, "SweepSpec")
      .def_readonly("name", &analysis::SweepSpec::name)
      .def_readonly("metric", &analysis::SweepSpec::metric)
      .def_property_readonly("axes",
                             [](const analysis::SweepSpec& s) {
                               py::list axes;
                               for (const analysis::SweepAxis& a : s.axes) {
                                 py::dict d;
                                 d["path"] = a.path;
                                 d["label"] = a.label;
                                 d["values"] = a.values;
                                 axes.append(d);
                               }
                               return axes;
                             })
      .def_property_readonly("seeds", [](const analysis::SweepSpec& s) { return s.seeds; })
      .def("__len__", [](const analysis::SweepSpec& s) { return s.points.size(); });
  m.def(
      "load_sweep",
      [](const std::filesystem::path& file) {
        py::gil_scoped_release unlocked;
        return analysis::load_sweep(file);
      },
      py::arg("file"));
  m.def(
      "run_sweep_point",
      [](const analysis::SweepSpec& spec, std::size_t index, const std::filesystem::path& scratch) {
        if (index >= spec.points.size()) {
          throw py::index_error("point " + std::to_string(index) + ": the sweep has " +
                                std::to_string(spec.points.size()));
        }
        analysis::SweepRow row;
        {
          py::gil_scoped_release unlocked;
          row = analysis::run_sweep_point(spec.points[index], scratch, false);
        }
        return sweep_row(spec, row);
      },
      py::arg("spec"), py::arg("index"), py::arg("scratch"));
}
