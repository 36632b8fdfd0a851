// The Python module `eventfleet` (cli.md, "Python"): check, coverage, plan, track, run and sweep as
// functions that return the commands' --json documents as Python objects (numeric arrays as numpy
// arrays), built by the same functions as the command line (src/commands, sim/run_document,
// sweep/sweep_runner), and Mission, a mission stepped from Python. Scenarios come as a file path or as a dict of the same YAML structure, validated by
// the same reader; errors are eventfleet.ScenarioError (with .path, the key path) or eventfleet.InputError.
// Long calls release the GIL, so Python threads can run missions in parallel.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <thread>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands/check_document.hpp"
#include "commands/coverage_document.hpp"
#include "commands/out_dir.hpp"
#include "commands/run_mission.hpp"
#include "commands/plan_document.hpp"
#include "commands/point_json.hpp"
#include "commands/track_document.hpp"
#include "core/error.hpp"
#include "scenario/load_scenario.hpp"
#include "scenario/load_sweep.hpp"
#include "scenario/yaml_tree.hpp"
#include "sim/mission.hpp"
#include "sim/run_document.hpp"
#include "sim/tracking.hpp"
#include "sweep/sweep_runner.hpp"

namespace py = pybind11;

namespace ef::python {
namespace {

constexpr const char* kDictSource = "<dict>";

// --- JSON -> Python --------------------------------------------------------------------------------
// A non-empty array of numbers -> a 1-D float64 array; an array of equal-length such arrays -> 2-D.
bool numeric_row(const nlohmann::json& a) {
  if (!a.is_array() || a.empty()) return false;
  for (const auto& v : a)
    if (!v.is_number()) return false;
  return true;
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    case nlohmann::json::value_t::array: {
      if (numeric_row(j)) {
        py::array_t<double> a(static_cast<py::ssize_t>(j.size()));
        auto m = a.mutable_unchecked<1>();
        for (std::size_t i = 0; i < j.size(); ++i) m(static_cast<py::ssize_t>(i)) = j[i].get<double>();
        return a;
      }
      bool matrix = !j.empty();
      for (const auto& row : j)
        if (!numeric_row(row) || row.size() != j[0].size()) matrix = false;
      if (matrix) {
        py::array_t<double> a({static_cast<py::ssize_t>(j.size()), static_cast<py::ssize_t>(j[0].size())});
        auto m = a.mutable_unchecked<2>();
        for (std::size_t r = 0; r < j.size(); ++r)
          for (std::size_t c = 0; c < j[r].size(); ++c)
            m(static_cast<py::ssize_t>(r), static_cast<py::ssize_t>(c)) = j[r][c].get<double>();
        return a;
      }
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    default: return py::none();
  }
}

// --- Python -> scenario tree -----------------------------------------------------------------------
yaml::Node scalar(std::string value, bool quoted) {
  yaml::Node n;
  n.kind = yaml::Node::Kind::scalar;
  n.value = std::move(value);
  n.quoted = quoted;
  return n;
}

yaml::Node to_tree(py::handle h, const std::string& path, int depth) {
  if (depth > yaml::max_depth) throw ScenarioError(fmt::format("{}: {}: nested deeper than {} levels", kDictSource, path, yaml::max_depth));
  if (h.is_none()) return yaml::Node{};
  if (py::isinstance<py::bool_>(h)) return scalar(h.cast<bool>() ? "true" : "false", false);
  if (py::isinstance<py::int_>(h)) return scalar(py::str(h).cast<std::string>(), false);
  if (py::isinstance<py::float_>(h)) return scalar(py::repr(h).cast<std::string>(), false);  // shortest round trip
  if (py::isinstance<py::str>(h)) return scalar(h.cast<std::string>(), true);
  if (py::hasattr(h, "tolist") && !py::isinstance<py::dict>(h)) return to_tree(h.attr("tolist")(), path, depth);  // numpy
  if (py::isinstance<py::dict>(h)) {
    yaml::Node n;
    n.kind = yaml::Node::Kind::map;
    for (auto [k, v] : py::reinterpret_borrow<py::dict>(h)) {
      if (!py::isinstance<py::str>(k))
        throw ScenarioError(fmt::format("{}: {}: keys must be strings, found {}", kDictSource, path.empty() ? "(top)" : path,
                                        py::repr(k).cast<std::string>()));
      const std::string key = k.cast<std::string>();
      n.entries.emplace_back(scalar(key, false), to_tree(v, path.empty() ? key : path + "." + key, depth + 1));
    }
    return n;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    yaml::Node n;
    n.kind = yaml::Node::Kind::sequence;
    std::size_t i = 0;
    for (auto item : h) n.items.push_back(to_tree(item, fmt::format("{}[{}]", path, i++), depth + 1));
    return n;
  }
  throw ScenarioError(fmt::format("{}: {}: {} is not a YAML value", kDictSource, path.empty() ? "(top)" : path,
                                  py::repr(h).cast<std::string>()));
}

Scenario load(py::handle scenario) {
  if (py::isinstance<py::dict>(scenario)) {
    const yaml::Node tree = to_tree(scenario, "", 0);
    yaml::check_strings(tree, kDictSource);
    return parse_scenario_tree(tree, kDictSource, std::filesystem::current_path());
  }
  if (py::isinstance<py::str>(scenario) || py::hasattr(scenario, "__fspath__"))
    return load_scenario(py::module_::import("os").attr("fspath")(scenario).cast<std::string>());
  throw InputError(fmt::format("scenario: expected a file path or a dict, found {}", py::repr(scenario).cast<std::string>()));
}

sim::CoveragePolicy policy_of(const std::string& name) {
  if (const auto policy = group::policy_from_name(name)) return *policy;
  throw InputError(fmt::format("policy: '{}' is not one of paper, lloyd, static", name));
}

sim::MissionOptions mission_options(const std::string& policy, std::optional<double> duration, const std::string& queue) {
  sim::MissionOptions o;
  o.policy = policy_of(policy);
  if (queue != "wait" && queue != "hold") throw InputError(fmt::format("queue: '{}' is not one of wait, hold", queue));
  o.hold_partial = queue == "hold";
  if (duration && !(*duration > 0.0 && std::isfinite(*duration)))
    throw InputError(fmt::format("duration: {} is not a positive number of seconds", *duration));
  o.duration = duration;
  o.record_trajectory = false;
  o.record_flights = true;
  return o;
}

std::optional<std::filesystem::path> out_dir(const std::optional<std::string>& out) {
  if (!out || out->empty()) return std::nullopt;
  commands::prepare_out_dir(*out);
  return std::filesystem::path(*out);
}

py::object run(py::handle scenario, const std::string& policy, std::optional<double> duration, const std::string& queue,
               std::optional<std::string> out) {
  const Scenario sc = load(scenario);
  commands::RunRequest request;
  request.policy = policy;
  request.queue = queue;
  request.duration = duration;
  mission_options(policy, duration, queue);  // the same checks, before any file is made
  if (auto dir = out_dir(out)) request.out = *dir;
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = commands::run_mission(sc, request).document;  // as `eventfleet run`
  }
  return to_python(doc);
}

std::string fspath(py::handle file) { return py::module_::import("os").attr("fspath")(file).cast<std::string>(); }

py::object sweep(py::handle file, std::optional<int> jobs, std::optional<std::string> out) {
  const SweepPlan plan = load_sweep(fspath(file), "0.1.0");
  sweep::SweepOptions options;
  options.jobs = jobs;
  if (out) options.out = *out;
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    doc = sweep::run_sweep(plan, options, sweep::MpiWorld::alone()).document;
  }
  return to_python(doc);
}

py::object check(py::handle scenario) { return to_python(commands::check_document(load(scenario))); }

py::object coverage(py::handle scenario, int max_iterations, double tolerance, int starts, int threads,
                    std::optional<std::string> out) {
  const Scenario sc = load(scenario);
  commands::CoverageRequest request;
  request.max_iterations = max_iterations;
  request.tolerance = tolerance;
  request.starts = starts;
  request.threads = threads;
  const auto dir = out_dir(out);
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    const commands::CoverageRun run = commands::run_coverage(sc, request);
    if (dir) commands::write_coverage_out(*dir, sc, run);
    doc = run.document;
  }
  return to_python(doc);
}

// A point given as "X,Y[,Z]" (as on the command line) or as a sequence of numbers.
Vec3 point_of(py::handle h, int dims, const std::string& option) {
  if (py::isinstance<py::str>(h)) return commands::parse_point(h.cast<std::string>(), dims, option);
  std::vector<double> v;
  try {
    v = (py::hasattr(h, "tolist") ? h.attr("tolist")() : py::reinterpret_borrow<py::object>(h)).cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw InputError(fmt::format("{}: expected a point of {} numbers", option, dims));
  }
  if (static_cast<int>(v.size()) != dims) throw InputError(fmt::format("{}: the domain is {}-D: give {} numbers", option, dims, dims));
  Vec3 p = Vec3::Zero();
  for (int d = 0; d < dims; ++d) {
    if (!std::isfinite(v[static_cast<std::size_t>(d)])) throw InputError(fmt::format("{}: not a finite number", option));
    p[d] = v[static_cast<std::size_t>(d)];
  }
  return p;
}

py::object plan(py::object scenario, py::object to, py::object from, py::object map, py::object scen,
                std::optional<std::string> out) {
  if (!map.is_none() || !scen.is_none()) {
    if (map.is_none() || scen.is_none() || !scenario.is_none() || !to.is_none() || !from.is_none() || out)
      throw InputError("plan: give map= and scen= together, and nothing else (the Moving AI mode)");
    const std::string m = fspath(map), s = fspath(scen);
    nlohmann::json doc;
    {
      py::gil_scoped_release release;
      doc = commands::plan_movingai(m, s);
    }
    return to_python(doc);
  }
  if (scenario.is_none() || to.is_none()) throw InputError("plan: give a scenario and to= (and from_= for one path)");
  const Scenario sc = load(scenario);
  const int dims = sc.grid.dims();
  const Vec3 goal = point_of(to, dims, "to");
  std::optional<Vec3> start;
  if (!from.is_none()) start = point_of(from, dims, "from_");
  if (out && dims != 2) throw InputError(fmt::format("out: the figure needs a 2-D domain (this one is {}-D)", dims));
  const auto dir = out_dir(out);
  const commands::PlanRun run = commands::plan_on_scenario(sc, start, goal);
  if (dir) commands::write_plan_out(*dir, sc, run);
  return to_python(run.document);
}

py::object track(py::handle scenario, std::optional<std::string> out) {
  const Scenario sc = load(scenario);
  const auto dir = out_dir(out);
  nlohmann::json doc;
  {
    py::gil_scoped_release release;
    const sim::TrackResult result = sim::simulate_track(sc);
    if (dir) commands::write_track_out(*dir, result);
    doc = commands::track_document(result);
  }
  return to_python(doc);
}

// A mission stepped from Python.
class PyMission {
 public:
  PyMission(py::handle scenario, const std::string& policy, std::optional<double> duration, const std::string& queue)
      : scenario_(load(scenario)), policy_(policy), queue_(queue),
        mission_(std::make_unique<sim::Mission>(scenario_, mission_options(policy, duration, queue))) {}

  void advance(double seconds) {
    if (!(seconds >= 0.0 && std::isfinite(seconds))) throw InputError(fmt::format("advance: {} is not a number of seconds >= 0", seconds));
    py::gil_scoped_release release;
    mission_->advance(seconds);
  }
  int submit_event(const std::vector<double>& position, int uavs) {
    const int dims = scenario_.domain.dims;
    if (static_cast<int>(position.size()) != dims)
      throw MissionError(fmt::format("position: expected {} numbers, found {}", dims, position.size()));
    Vec3 p = Vec3::Zero();
    for (int d = 0; d < dims; ++d) p[d] = position[static_cast<std::size_t>(d)];
    return mission_->submit_event(p, uavs);
  }
  void set_failed(py::handle vehicle, bool failed) {
    int index = -1;
    if (py::isinstance<py::str>(vehicle)) index = scenario_.vehicle_index(vehicle.cast<std::string>());
    else if (py::isinstance<py::int_>(vehicle)) index = vehicle.cast<int>();
    if (index < 0 || index >= static_cast<int>(scenario_.vehicles.size()))
      throw MissionError(fmt::format("set_failed: no vehicle {}", py::repr(vehicle).cast<std::string>()));
    mission_->set_failed(index, failed);
  }
  // The document of GET /api/state (cli.md).
  py::object state() const {
    const int dims = scenario_.domain.dims;
    using commands::point_json;
    nlohmann::json doc;
    doc["time"] = mission_->time();
    doc["vehicles"] = nlohmann::json::array();
    for (const auto& v : mission_->vehicles())
      doc["vehicles"].push_back({{"id", v.id}, {"position", point_json(v.position, 3)}, {"status", sim::to_string(v.status)}});
    doc["events"] = nlohmann::json::array();
    for (const auto& e : mission_->events())
      doc["events"].push_back({{"id", e.id}, {"position", point_json(e.position, dims)}, {"uavs", e.uavs}, {"served", e.served}});
    return to_python(doc);
  }
  py::object summary() const { return to_python(sim::run_summary(*mission_)); }
  py::object document() const { return to_python(sim::run_document(*mission_, policy_, queue_)); }
  double time() const { return mission_->time(); }
  bool finished() const { return mission_->finished(); }

 private:
  Scenario scenario_;
  std::string policy_, queue_;
  std::unique_ptr<sim::Mission> mission_;
};

}  // namespace
}  // namespace ef::python

PYBIND11_MODULE(eventfleet, m) {
  using namespace ef::python;
  m.doc() = "eventfleet: optimal event handling by a fleet of UAVs (de Roo, Frasca, Carloni), from Python";
  static py::exception<ef::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ef::ScenarioError> scenario_error(m, "ScenarioError", input_error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ef::ScenarioError& e) {
      // "file:line:col: key.path: reason" (for a dict, "<dict>:line:col: ..."): .path is the key path.
      std::string what = e.what();
      std::string path;
      if (what.rfind(kDictSource, 0) == 0) {
        // A dict has no lines: drop "<dict>:L:C: ".
        std::size_t at = what.find(": ");
        if (at != std::string::npos) what = what.substr(at + 2);
        path = what.substr(0, what.find(": "));
      } else {
        std::size_t colon = what.find(": ");
        if (colon != std::string::npos) {
          const std::string rest = what.substr(colon + 2);
          path = rest.substr(0, rest.find(": "));
        }
      }
      PyObject* type = scenario_error.ptr();
      py::object exc = py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", what.c_str()));
      exc.attr("path") = path;
      PyErr_SetObject(type, exc.ptr());
    } catch (const ef::InputError& e) {
      input_error(e.what());
    }
  });
  m.def("run", &run, py::arg("scenario"), py::kw_only(), py::arg("policy") = "paper", py::arg("duration") = py::none(),
        py::arg("queue") = "wait", py::arg("out") = py::none(), "`eventfleet run SCENARIO --json`: the document as Python objects");
  m.def("sweep", &sweep, py::arg("sweep"), py::kw_only(), py::arg("jobs") = py::none(), py::arg("out") = py::none(),
        "`eventfleet sweep SWEEP.yaml --json [--jobs J] [--out DIR]` (in this process, on `jobs` threads)");
  m.def("check", &check, py::arg("scenario"), "`eventfleet check SCENARIO --json`");
  m.def("coverage", &coverage, py::arg("scenario"), py::kw_only(),
        py::arg("max_iterations") = ef::commands::CoverageRequest{}.max_iterations,
        py::arg("tolerance") = ef::commands::CoverageRequest{}.tolerance, py::arg("starts") = ef::commands::CoverageRequest{}.starts,
        py::arg("threads") = 0, py::arg("out") = py::none(), "`eventfleet coverage SCENARIO --json [--out DIR]`");
  m.def("plan", &plan, py::arg("scenario") = py::none(), py::kw_only(), py::arg("to") = py::none(),
        py::arg("from_") = py::none(), py::arg("map") = py::none(), py::arg("scen") = py::none(), py::arg("out") = py::none(),
        "`eventfleet plan SCENARIO [--from X,Y] --to X,Y --json`, or `plan --map F --scen F --json` (map=, scen=)");
  m.def("track", &track, py::arg("scenario"), py::kw_only(), py::arg("out") = py::none(),
        "`eventfleet track SCENARIO --json [--out DIR]`");
  py::class_<PyMission>(m, "Mission")
      .def(py::init<py::handle, const std::string&, std::optional<double>, const std::string&>(), py::arg("scenario"),
           py::kw_only(), py::arg("policy") = "paper", py::arg("duration") = py::none(), py::arg("queue") = "wait")
      .def("advance", &PyMission::advance, py::arg("seconds"))
      .def("submit_event", &PyMission::submit_event, py::arg("position"), py::arg("uavs"))
      .def("set_failed", &PyMission::set_failed, py::arg("id"), py::arg("failed") = true)
      .def("state", &PyMission::state)
      .def("summary", &PyMission::summary)
      .def("document", &PyMission::document)
      .def_property_readonly("time", &PyMission::time)
      .def_property_readonly("finished", &PyMission::finished);
}
