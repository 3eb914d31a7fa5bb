// _towsim: the engine for Python (pybind11), wrapped by the `towsim` package (towsim/__init__.py), which
// turns what it returns into xarray and pandas. The same library calls as the command line: a run, a
// trim and a study give the same numbers as `towsim run`, `towsim trim` and `towsim study`.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>

#include "towsim/config/error.hpp"
#include "towsim/config/estimate.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/cf.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/run/run.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/validate.hpp"
#include "towsim/trim/at_rest.hpp"
#include "towsim/trim/trim.hpp"

namespace py = pybind11;

namespace {

py::array_t<double> array(const std::vector<double>& v, std::vector<py::ssize_t> shape = {}) {
  if (shape.empty()) shape = {static_cast<py::ssize_t>(v.size())};
  py::array_t<double> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// One run of a configuration: status, channels (names, units, long names, values) and cable shapes.
py::dict run(const std::string& config, const std::vector<std::string>& sets, bool allow_large, int threads) {
  if (threads < 1 || threads > 1024) throw py::value_error("threads must be 1 to 1024, not " + std::to_string(threads));
  const towsim::Model model = towsim::config::load_model_file(config, sets);
  if (!allow_large) towsim::config::check_run_limits(towsim::config::estimate_run(model), {}, config);
  towsim::RunResult r;
  {
    py::gil_scoped_release release;
    towsim::RunOptions options;
    options.threads = threads;
    r = towsim::run_simulation(model, towsim::initial_state(model), options);
  }
  const towsim::TimeHistory& h = r.history;
  py::dict channels;
  for (std::size_t c = 1; c < h.names.size(); ++c)
    channels[py::str(h.names[c])] =
        py::make_tuple(array(h.columns[c]), h.units[c], towsim::io::long_name(h.names[c]));
  const auto nj = static_cast<py::ssize_t>(model.layout.links) + 1;
  py::dict out;
  out["model"] = model.name;
  out["status"] = std::string(r.status.name());
  out["status_reason"] = r.status.reason;
  out["status_component"] = r.status.component;
  out["status_time_s"] = r.status.time;
  out["time"] = array(h.columns[0]);
  out["channels"] = channels;
  out["shape_time"] = array(h.shape_time);
  out["shapes"] = array(h.shapes, {static_cast<py::ssize_t>(h.shape_time.size()), nj, 3});
  py::list events;
  for (const towsim::Event& e : r.events) events.append(py::make_tuple(e.time, e.kind, e.detail));
  out["events"] = events;
  out["config"] = model.config_text;
  out["steps"] = r.steps;
  out["wall_s"] = r.wall_seconds;
  out["initial_stability"] = r.stability.text();
  out["unstable_growth_rate_per_s"] = r.stability.growth_rate();
  return out;
}

py::dict trim(const std::string& config, const std::vector<std::string>& sets) {
  const towsim::Model m = towsim::config::load_model_file(config, sets);
  const towsim::SteadyState s = towsim::trim(m);
  py::dict out, deflections;
  if (m.bottom.type == towsim::CableEnd::Type::towfish)
    for (std::size_t i = 0; i < s.deflections.size(); ++i) deflections[py::str(m.bottom.towfish.surfaces[i].name)] = s.deflections[i];
  out["model"] = m.name;
  out["tension_top_N"] = s.tension_top;
  out["tension_bottom_N"] = s.tension_bottom;
  out["towfish_depth_m"] = s.depth;
  out["layback_m"] = s.layback;
  out["cable_top_angle_rad"] = s.top_angle;
  out["towfish_pitch_rad"] = s.pitch;
  out["deflections_rad"] = deflections;
  out["warning"] = s.warning;
  if (s.vehicle.present) {
    const towsim::VehicleTrim& v = s.vehicle;
    py::dict veh, vd;
    for (std::size_t i = 0; i < v.deflections.size(); ++i) vd[py::str(m.top.vehicle.surfaces[i].name)] = v.deflections[i];
    veh["speed_m_s"] = v.speed;
    veh["depth_m"] = v.depth;
    veh["pitch_rad"] = v.pitch;
    veh["engine_rpm"] = v.engine_rpm;
    veh["rack"] = v.rack;
    veh["power_W"] = v.power;
    veh["thrust_N"] = v.thrust;
    veh["tow_tension_N"] = v.tow_tension;
    veh["power_limited"] = v.power_limited;
    veh["deflections_rad"] = vd;
    out["vehicle"] = veh;
  }
  return out;
}

// The tow vehicle at rest, as `towsim check` prints it (trim/at_rest.hpp).
py::dict at_rest(const std::string& config, const std::vector<std::string>& sets) {
  const towsim::Model m = towsim::config::load_model_file(config, sets);
  if (m.top.type != towsim::CableEnd::Type::vehicle)
    throw py::value_error(config + ": no tow vehicle (top end " + std::string("is not `vehicle`): nothing floats at rest"));
  const towsim::AtRestReport r = towsim::at_rest_report(m);
  auto state = [](const towsim::AtRest& a) {
    py::dict d;
    d["mass_kg"] = a.mass;
    d["mast_immersion_m"] = a.mast_immersion;
    d["reserve_kg"] = a.reserve();
    d["sinks"] = a.sinks();
    return d;
  };
  py::dict out;
  out["start"] = state(r.start);
  out["heaviest"] = state(r.heaviest);
  out["with_tow"] = state(r.with_tow);
  out["tow_kg"] = r.tow;
  out["mast_height_m"] = r.start.mast_height;
  out["warning"] = r.warning();
  return out;
}

// A study, checked and run as `towsim study` runs it; returns the report (the study file is `output`).
py::dict study(const std::string& file, const std::string& output, int jobs, const std::vector<std::string>& sets,
               bool resume, bool progress, bool allow_large) {
  towsim::study::StudyDef s = towsim::study::load_study(file);
  towsim::study::add_command_line_set(s, sets);
  const towsim::study::CaseTable t = towsim::study::expand(s);
  towsim::study::validate_study(s, t);
  if (!allow_large) towsim::study::check_study_limits(towsim::study::estimate_study(s, t), {}, jobs);
  towsim::study::ExecOptions o;
  o.output = output.empty() ? "results/" + s.name + ".h5" : output;
  if (const std::string problem = towsim::io::output_file_problem(o.output); !problem.empty())
    throw py::value_error("output: " + problem);  // as towsim study -o refuses it (exit 2)
  towsim::io::make_parent_folder(o.output);  // as towsim study does
  o.jobs = jobs;
  o.resume = resume;
  o.progress = progress;
  o.allow_large = allow_large;
  o.command = "towsim.study(" + file + ")";
  // The study runs on its own thread; this one wakes every 0.1 s to let Python see a signal (Ctrl-C). On
  // one, no more cases start, the running ones finish and are kept (resume=True goes on from them), and the
  // KeyboardInterrupt is raised here.
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  std::future<towsim::study::ExecReport> done = std::async(std::launch::async, [&] { return towsim::study::run_study(s, o); });
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    while (done.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (!interrupted && PyErr_CheckSignals() != 0) {
        interrupted = true;
        cancel = true;
      }
    }
  }
  towsim::study::ExecReport r = done.get();  // (rethrows the study's error)
  if (interrupted) throw py::error_already_set();
  py::list failures;
  for (const auto& f : r.failures) failures.append(py::make_tuple(f.id, f.status, f.reason));
  py::dict out;
  out["output"] = o.output;
  out["cases"] = r.cases;
  out["ran"] = r.ran;
  out["already_done"] = r.skipped;
  out["failures"] = failures;
  out["complete"] = r.complete;
  out["wall_s"] = r.wall_seconds;
  return out;
}

}  // namespace

PYBIND11_MODULE(_towsim, m) {
  m.doc() = "towsim engine (use the towsim package: towsim.run, towsim.trim, towsim.at_rest, towsim.study and the loaders)";
  // Errors in the user's terms: a bad configuration or study is a ValueError naming file, line, key and value.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const towsim::config::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const towsim::config::LimitError& e) {
      PyErr_SetString(PyExc_ValueError, (std::string("refused: ") + e.what()).c_str());
    } catch (const towsim::io::WriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const towsim::io::LockError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  m.def("version", &towsim::io::program_version, "towsim version and git commit");
  m.def("long_name", &towsim::io::long_name, "description of a channel or summary quantity");
  m.def("run", &run, py::arg("config"), py::arg("sets"), py::arg("allow_large") = false, py::arg("threads") = 1);
  m.def("trim", &trim, py::arg("config"), py::arg("sets"));
  m.def("at_rest", &at_rest, py::arg("config"), py::arg("sets"));
  m.def("study", &study, py::arg("file"), py::arg("output"), py::arg("jobs"), py::arg("sets"), py::arg("resume"),
        py::arg("progress"), py::arg("allow_large"));
}
