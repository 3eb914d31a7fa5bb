#include "towsim/calibrate/calibration_def.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "towsim/config/reader.hpp"
#include "towsim/study/trials.hpp"

namespace towsim::calibrate {

using config::Limits;
using config::Section;

namespace {

std::string resolve_file(Section& s, const std::string& key, const std::string& dir) {
  const std::string rel = s.text(key);
  const std::string path = (std::filesystem::path(dir) / rel).lexically_normal().string();
  if (!rel.empty() && !std::filesystem::is_regular_file(path)) s.problem(key, "file not found: " + path);
  return path;
}

}  // namespace

CalibrationDef load_calibration_string(const std::string& text, const std::string& name) {
  const config::Source src = config::Source::from_string(text, name);
  config::Reader reader(src);
  Section root = reader.root();
  CalibrationDef d;
  d.file = name;
  d.text = text;
  const std::string dir = std::filesystem::path(name).parent_path().string();
  d.name = root.has("name") ? root.text("name") : std::filesystem::path(name).stem().string();
  d.study_path = resolve_file(root, "study", dir);
  Section trials = root.sub("trials");
  d.inputs_csv = resolve_file(trials, "inputs", dir);
  d.measurements_csv = resolve_file(trials, "measurements", dir);
  trials.finish();
  if (root.has("cases")) {
    std::set<int> seen;
    for (double c : root.numbers("cases", Limits::closed(1, 1000), 1)) {
      if (c != static_cast<int>(c) || !seen.insert(static_cast<int>(c)).second)
        root.problem("cases", "must be distinct whole case numbers");
      d.cases.push_back(static_cast<int>(c));
    }
  }
  std::set<std::string> keys;
  for (Section p : root.list("parameters")) {
    Parameter q;
    q.key = p.text("key");
    q.lower = p.number("lower", Limits::any());
    q.upper = p.number("upper", Limits::any());
    q.initial = p.number("initial", Limits::any());
    if (!(q.lower < q.upper)) p.problem("upper", "must be greater than lower");
    else if (q.initial < q.lower || q.initial > q.upper) p.problem("initial", "must lie within [lower, upper]");
    if (!keys.insert(q.key).second) p.problem("key", "is fitted twice");
    p.finish();
    d.parameters.push_back(q);
  }
  if (root.has("fixed"))
    for (Section f : root.list("fixed")) {
      FixedSetting q{f.text("key"), f.text("value")};
      if (!keys.insert(q.key).second) f.problem("key", "is both fitted and fixed, or fixed twice");
      for (const std::string& k : keys)  // a.b fixed and a.b.c fitted (or the other way) set one value twice
        if (k != q.key && (k.rfind(q.key + ".", 0) == 0 || q.key.rfind(k + ".", 0) == 0))
          f.problem("key", "overlaps '" + k + "', which is also fitted or fixed");
      f.finish();
      d.fixed.push_back(q);
    }
  std::set<std::string> names;
  for (const auto& q : study::trials_quantities()) names.insert(q.quantity);
  std::set<std::string> seen_targets;
  for (Section t : root.list("targets")) {
    Target q;
    q.quantity = t.text("quantity");
    q.sigma = t.number("sigma", Limits::positive());
    if (!names.count(q.quantity)) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      t.problem("quantity", "is not a Table 1 quantity (one of " + all + ")");
    }
    if (!seen_targets.insert(q.quantity).second) t.problem("quantity", "is a target twice");
    t.finish();
    d.targets.push_back(q);
  }
  if (root.has("bands")) {
    std::set<std::string> seen_bands;
    for (Section b : root.list("bands")) {
      AcceptanceBand q;
      q.quantity = b.text("quantity");
      q.within = b.number("within", Limits::positive());
      if (!names.count(q.quantity)) b.problem("quantity", "is not a Table 1 quantity (see targets)");
      if (!seen_bands.insert(q.quantity).second) b.problem("quantity", "has a band twice");
      b.finish();
      d.bands.push_back(q);
    }
  }
  if (auto o = root.optional_sub("optimizer")) {
    d.max_evaluations = static_cast<int>(o->integer("max_evaluations", d.max_evaluations, 1, 100000));
    d.xtol_rel = o->number("xtol_rel", d.xtol_rel, Limits::open(0, 1));
    d.jacobian_step = o->number("jacobian_step", d.jacobian_step, Limits::open(0, 0.5));
    d.failed_residual = o->number("failed_residual", d.failed_residual, Limits::positive());
    o->finish();
  }
  root.finish();
  reader.throw_if_any();
  return d;
}

CalibrationDef load_calibration(const std::string& path) {
  return load_calibration_string(config::read_config_file(path, "(command line)", "(calibration file)"), path);
}

}  // namespace towsim::calibrate
