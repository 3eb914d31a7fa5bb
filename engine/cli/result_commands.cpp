// towsim table, envelope, sobol, plot and figures: what a study or run file holds, as text and figures.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/config/source.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/study/trials.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/summaries.hpp"
#include "towsim/study/validate.hpp"

namespace towsim::cli {

namespace fs = std::filesystem;

namespace {

study::UnitSystem units_of(const std::string& name) {
  try {
    return study::parse_unit_system(name);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

std::string with_units(const std::string& name, const std::string& units) { return name + " [" + units + "]"; }

// The PNG of an envelope through postprocess/heatmap.py; the CSV it reads is `csv`.
void draw_envelope(const study::Envelope& e, const std::string& csv, const std::string& png) {
  if (!run_python(postprocess_script("heatmap.py"),
                  {csv, png, "--title", e.title(), "--xlabel", with_units(e.x, e.x_units), "--ylabel",
                   with_units(e.y, e.y_units), "--zlabel", with_units(e.z, e.z_units.units), "--source",
                   io::H5File::open_read(e.study_path).attr_string("/", "source")}))
    throw std::runtime_error("the heat map " + png + " could not be drawn (postprocess/heatmap.py failed)");
}

// Writes the envelope CSV to `csv`.
void write_csv(const study::Envelope& e, const std::string& csv) {
  std::ofstream os(csv);
  study::write_envelope_csv(e, os);
  os.close();
  if (!os) throw io::WriteError("cannot write " + csv);
}

// The PNG of an envelope, its CSV in a temporary file next to it (removed afterwards).
void envelope_png(const study::Envelope& e, const std::string& png) {
  make_parent(png);
  const std::string csv = png + "." + std::to_string(getpid()) + ".csv";
  try {
    write_csv(e, csv);
    draw_envelope(e, csv, png);
  } catch (...) {
    remove_quietly(csv);
    throw;
  }
  remove_quietly(csv);
}

// Case `id` of a study file rebuilt into its model from the study's text as the file records it (for the
// turn phase of its plot); nullopt when its base changed since.
std::optional<Model> study_case_model(const std::string& study_h5, long long id) {
  try {
    const io::H5File f = io::H5File::open_read(study_h5);
    study::StudyDef s = study::load_study_string(f.read_strings("/study_text").at(0), f.attr_string("/", "study_file"));
    study::add_command_line_set(s, study::command_line_set_of(f));
    const study::CaseTable t = study::expand(s);
    const config::Source base = config::Source::from_file(s.base_path);
    if (f.has_attr("/", "base_digest") && f.attr_string("/", "base_digest") != study::base_digest(base)) return std::nullopt;
    return study::load_case(base, s, t, static_cast<std::size_t>(id));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

int table_command(const TableArgs& a) {
  std::vector<study::Threshold> th;
  for (const auto& t : a.thresholds) {
    const auto [q, v] = parse_assignment(t, "--exceed");
    th.push_back({q, v});
  }
  if (!th.empty() && !a.stats) throw UsageError("--exceed needs --stats");

  const study::UnitSystem u = units_of(a.units);
  const auto r = study::read_study_results(a.file, "table");
  if (a.stats) {
    if (a.csv) study::print_statistics_csv(r, th, u, std::cout);
    else study::print_statistics(r, th, u, std::cout);
    return kOk;
  }
  if (a.trials || (r.name == "table1" && !a.csv && !a.quantities_given)) {
    const auto trials = shipped_trials();
    if (a.csv) study::write_trials_csv(r, trials, u, std::cout);
    else study::print_trials_tables(r, trials, std::cout);
    return kOk;
  }
  const auto q = a.quantities_given ? study::parse_quantities(r, a.quantities) : study::table1_quantities(r);
  if (a.csv) study::print_table_csv(r, q, u, std::cout);
  else study::print_table(r, q, u, std::cout);
  return kOk;
}

int envelope_command(const EnvelopeArgs& a) {
  if (a.out_given) check_output(a.out, "-o");
  if (!a.png.empty()) check_output(a.png, "--png");
  const auto r = study::read_study_results(a.file, "envelope");
  study::Envelope e = study::envelope(r, a.x, a.y, a.z, a.reduce, units_of(a.units));
  if (a.out_given) {
    make_parent(a.out);
    write_csv(e, a.out);
    std::cout << "wrote " << a.out << "\n";
  } else if (a.png.empty()) {
    study::write_envelope_csv(e, std::cout);
  }
  if (!a.png.empty()) {
    if (a.out_given) draw_envelope(e, a.out, a.png);
    else envelope_png(e, a.png);
    std::cout << "wrote " << a.png << "\n";
  }
  return kOk;
}

int sobol_command(const std::string& file, const std::string& z, long long bootstrap, double max_width) {
  const auto r = study::read_study_results(file, "sobol");
  const auto idx = study::study_sobol(r, z, static_cast<std::size_t>(bootstrap));
  study::print_sobol(idx, z, max_width, std::cout);
  return kOk;
}

int plot_command(const PlotArgs& a) {
  if (a.out_given) check_output(a.out, "-o");
  const io::H5File f = io::H5File::open_read(a.file);
  const bool is_study = f.has_attr("/", "study");
  if (!is_study && !f.exists("/history"))
    throw std::runtime_error(a.file + " is neither a run file (towsim run) nor a study file (towsim study)");
  const std::string out = a.out_given ? a.out : (fs::path(a.file).replace_extension("").string() +
                                                  (a.case_id >= 0 ? "-case" + std::to_string(a.case_id) : "") + ".png");
  make_parent(out);
  // An envelope map of a study: the same map (and refusals) as towsim envelope --png.
  if (!a.z.empty() || !a.x.empty() || !a.y.empty()) {
    if (!is_study) throw UsageError("--x/--y/--z map a study file; " + a.file + " is a run file");
    if (a.x.empty() || a.y.empty() || a.z.empty()) throw UsageError("an envelope map needs --x, --y and --z");
    if (a.case_id >= 0) throw UsageError("--case and an envelope map (--x/--y/--z): choose one");
    study::Envelope e = study::envelope(study::read_study_results(a.file, "plot"), a.x, a.y, a.z, a.reduce,
                                        units_of(a.units));
    envelope_png(e, out);
    std::cout << "wrote " << out << "\n";
    return kOk;
  }
  if (!a.reduce.empty()) throw UsageError("--reduce goes with an envelope map (--x, --y, --z)");
  std::vector<std::string> args{a.file, out, "--units", a.units};
  if (is_study) {
    if (a.case_id >= 0) {
      const auto ids = f.read_ints("/case");
      if (std::find(ids.begin(), ids.end(), a.case_id) == ids.end())
        throw UsageError("case " + std::to_string(a.case_id) + " is not in " + a.file + " (study case ids " +
                         std::to_string(ids.front()) + " to " + std::to_string(ids.back()) + ")");
      args.insert(args.end(), {"--case", std::to_string(a.case_id)});
      if (const int k = trials_case_of(a.file, a.case_id); k > 0) args.insert(args.end(), {"--trials-case", std::to_string(k)});
      if (const auto m = study_case_model(a.file, a.case_id)) args.insert(args.end(), {"--turn-start", json_number(configured_turn_start(*m))});
    }
    if (!a.times.empty()) throw UsageError("--times picks cable shapes of a run file; a study file keeps none");
  } else {
    if (a.case_id >= 0) throw UsageError("--case picks a case of a study file; " + a.file + " is a run file");
    if (!a.times.empty()) {
      if (!f.exists("/shapes/time")) throw UsageError("--times: " + a.file + " keeps no cable shapes");
      const std::vector<double> shape_t = f.read_doubles("/shapes/time");
      for (double t : a.times)
        if (!(t >= shape_t.front() - 1e-9 && t <= shape_t.back() + 1e-9))
          throw UsageError("--times: " + (std::ostringstream() << t).str() + " s is outside the cable shapes of " +
                           a.file + " (" + json_number(shape_t.front()) + " to " + json_number(shape_t.back()) + " s)");
    }
    const Model m = config::load_model(config::Source::from_string(f.read_strings("/config").at(0), a.file), false);
    args.insert(args.end(), {"--turn-start", json_number(configured_turn_start(m))});
    for (double t : a.times) args.insert(args.end(), {"--time", json_number(t)});
  }
  if (!run_python(postprocess_script("plot.py"), args))
    throw std::runtime_error("the plot of " + a.file + " could not be drawn (postprocess/plot.py failed)");
  return kOk;
}

int figures_command(const FiguresArgs& a) {
  std::error_code ec;
  if (a.out.empty()) throw UsageError("-o: the output folder name is empty");
  if (fs::exists(a.out, ec) && !fs::is_directory(a.out, ec))
    throw UsageError("-o: '" + a.out + "' is a file; give a folder");
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the towsim program itself (/proc/self/exe): " + ec.message());
  const io::H5File f = io::H5File::open_read(a.file);
  if (!a.cases.empty() && !f.has_attr("/", "study"))
    throw UsageError("--case picks cases of a study file; " + a.file + " is not one");
  if (!a.cases.empty()) {
    const auto ids = f.read_ints("/case");
    for (long long k : a.cases)
      if (std::find(ids.begin(), ids.end(), k) == ids.end())
        throw UsageError("case " + std::to_string(k) + " is not in " + a.file + " (study case ids " +
                         std::to_string(ids.front()) + " to " + std::to_string(ids.back()) +
                         (f.attr_string("/", "study") == "table1" ? "; id k is trials case k + 1)" : ")"));
  }
  std::vector<std::string> args{a.file, "-o", a.out, "--towsim", self.string(), "--survey",
                                std::string(TOWSIM_SOURCE_DIR) + "/configs/survey.yaml"};
  std::vector<long long> cases;  // each once: a case given twice was drawn twice, the second into the first's lock
  for (long long k : a.cases)
    if (std::find(cases.begin(), cases.end(), k) == cases.end()) cases.push_back(k);
  for (long long k : cases) args.insert(args.end(), {"--case", std::to_string(k)});
  if (!a.uncertainty.empty()) args.insert(args.end(), {"--uncertainty", a.uncertainty});
  if (!run_python(postprocess_script("figures.py"), args))
    throw std::runtime_error("the figures of " + a.file + " were not all drawn (postprocess/figures.py failed)");
  return kOk;
}

}  // namespace towsim::cli
