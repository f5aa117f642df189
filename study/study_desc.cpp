#include "study/study_desc.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "sim/json_reader.h"
#include "sim/scene.h"
#include "sim/solver.h"
#include "sim/solvers/dfsph/dfsph.h"
#include "sim/solvers/wcsph/wcsph.h"

namespace vslsph::study {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kAxes = {"method", "dt", "cfl", "speed_of_sound", "max_error_percent",
                                        "particle_radius"};
// Keys an EOS solver block shares with another EOS method (same fluid for WCSPH and VSLSPH).
const std::vector<std::string> kEosKeys = {"speed_of_sound", "stiffness", "eos", "exponent",
                                           "clamp_negative_pressure", "tension_limit"};

nlohmann::json read_json(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the " + what);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

/// The axis array, non-empty; InputError otherwise.
const nlohmann::json& axis_values(const JsonObject& axes, const nlohmann::json& raw, const std::string& key) {
  if (!raw.is_array()) axes.fail(key, "expected an array of values to sweep, got " + json_type_name(raw));
  if (raw.empty()) axes.fail(key, "empty sweep (expected at least one value)");
  return raw;
}

double positive_value(const JsonObject& axes, const std::string& key, std::size_t k, const nlohmann::json& v,
                      const std::string& unit) {
  const std::string field = fmt::format("{}[{}]", key, k);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() <= 0)
    axes.fail(field, "expected a number > 0 (" + unit + "), got " + (v.is_number() ? v.dump() : json_type_name(v)));
  return v.get<double>();
}

std::string number_text(double x) { return fmt::format("{:g}", x); }

std::string sanitized(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
  return s;
}

}  // namespace

bool is_eos_method(const std::string& method) { return method == "wcsph" || method == "vslsph"; }

StudyDesc load_study(const std::string& path) {
  StudyDesc s;
  s.file = path;
  const nlohmann::json doc = read_json(path, "study file");
  JsonObject root(doc, "", path);
  s.name = root.string("name", fs::path(path).stem().string());
  if (s.name.empty() || sanitized(s.name) != s.name)
    root.fail("name", "expected a non-empty name of letters, digits, '.', '-' or '_' (an output folder)");
  const std::string scene_rel = root.string("scene", "");
  if (scene_rel.empty()) root.fail("scene", "missing (expected the base scene file, relative to the study file)");
  s.scene_path = (fs::path(path).parent_path() / scene_rel).lexically_normal().string();
  try {
    s.base = read_json(s.scene_path, "base scene");
  } catch (const InputError& e) {
    root.fail("scene", e.what());
  }
  const nlohmann::json& overrides = root.raw("scene_overrides");
  if (!overrides.is_null()) {
    if (!overrides.is_object()) root.fail("scene_overrides", "expected an object merged into the base scene");
    s.base.merge_patch(overrides);
  }
  try {
    const Scene base = parse_scene(s.base.dump(), s.scene_path);
    s.base_method = base.solver.method;
  } catch (const InputError& e) {
    throw InputError(path, "scene", std::string("the base scene (with scene_overrides) is invalid: ") + e.what());
  }

  const nlohmann::json& axes_raw = root.raw("axes");
  if (!axes_raw.is_object()) root.fail("axes", "missing or not an object (expected e.g. {\"method\": [...], \"dt\": [...]})");
  JsonObject axes(axes_raw, "axes", path);
  for (auto it = axes_raw.begin(); it != axes_raw.end(); ++it) {
    bool known = false;
    for (const std::string& a : kAxes) known = known || it.key() == a;
    if (!known) {
      std::string list;
      for (const std::string& a : kAxes) list += (list.empty() ? "" : ", ") + a;
      axes.fail(it.key(), "unknown axis (expected one of: " + list + ")");
    }
  }
  if (axes.has("method")) {
    const nlohmann::json& v = axis_values(axes, axes.raw("method"), "method");
    std::set<std::string> labels;
    for (std::size_t k = 0; k < v.size(); ++k) {
      MethodDesc m;
      const std::string field = fmt::format("method[{}]", k);
      if (v[k].is_string()) {
        const std::string name = v[k].get<std::string>();
        m.label = name;
        if (name == s.base_method) {
          m.solver = s.base.value("solver", nlohmann::json::object());
        } else {
          m.solver = nlohmann::json::object();
          // Another EOS method keeps the base scene's fluid (EOS, c); iterative solvers start from their defaults.
          if (is_eos_method(name) && is_eos_method(s.base_method) && s.base.contains("solver"))
            for (const std::string& key : kEosKeys)
              if (s.base["solver"].contains(key)) m.solver[key] = s.base["solver"][key];
        }
        m.solver["method"] = name;
      } else if (v[k].is_object()) {
        JsonObject mo(v[k], "axes." + field, path);
        m.solver = mo.raw("solver");
        if (!m.solver.is_object() || !m.solver.contains("method") || !m.solver["method"].is_string())
          mo.fail("solver", "expected the solver block, an object with a \"method\" string");
        m.label = mo.string("label", m.solver["method"].get<std::string>());
        if (mo.has("dt")) m.dt_s = mo.required_positive("dt");
        mo.finish();
      } else {
        axes.fail(field, "expected a solver name or {\"label\", \"solver\": {...}, \"dt\"}, got " +
                             json_type_name(v[k]));
      }
      if (sanitized(m.label) != m.label || m.label.empty())
        axes.fail(field, "label \"" + m.label + "\": expected letters, digits, '.', '-' or '_'");
      if (!labels.insert(m.label).second) axes.fail(field, "label \"" + m.label + "\" appears twice");
      s.methods.push_back(m);
    }
  } else {
    MethodDesc m;
    m.label = s.base_method;
    m.solver = s.base.value("solver", nlohmann::json::object());
    m.solver["method"] = s.base_method;
    s.methods.push_back(m);
  }
  if (axes.has("dt")) {
    const nlohmann::json& v = axis_values(axes, axes.raw("dt"), "dt");
    for (std::size_t k = 0; k < v.size(); ++k) {
      DtValue d;
      if (v[k] == "cfl") {
        d.kind = DtValue::kCfl;
      } else if (v[k] == "method") {
        d.kind = DtValue::kMethod;
        bool any = false;
        for (const MethodDesc& m : s.methods) any = any || !std::isnan(m.dt_s);
        if (!any) axes.fail(fmt::format("dt[{}]", k), "\"method\" needs a \"dt\" in at least one method entry");
      } else if (v[k].is_number()) {
        d.kind = DtValue::kFixed;
        d.s = positive_value(axes, "dt", k, v[k], "s, a fixed step");
      } else {
        axes.fail(fmt::format("dt[{}]", k), "expected a step in s, \"cfl\" or \"method\", got " + v[k].dump());
      }
      s.dts.push_back(d);
    }
  }
  if (axes.has("cfl")) {
    const nlohmann::json& v = axis_values(axes, axes.raw("cfl"), "cfl");
    for (std::size_t k = 0; k < v.size(); ++k) {
      s.cfls.push_back(positive_value(axes, "cfl", k, v[k], "a CFL number in (0, 1]"));
      if (s.cfls.back() > 1) axes.fail(fmt::format("cfl[{}]", k), "expected a CFL number in (0, 1]");
    }
  }
  if (axes.has("speed_of_sound")) {
    const nlohmann::json& v = axis_values(axes, axes.raw("speed_of_sound"), "speed_of_sound");
    for (std::size_t k = 0; k < v.size(); ++k) {
      SpeedValue c;
      if (v[k] == "match_dt")
        c.match_dt = true;
      else
        c.m_per_s = positive_value(axes, "speed_of_sound", k, v[k], "m/s, or \"match_dt\"");
      s.speeds.push_back(c);
    }
  }
  if (axes.has("max_error_percent")) {
    const nlohmann::json& v = axis_values(axes, axes.raw("max_error_percent"), "max_error_percent");
    for (std::size_t k = 0; k < v.size(); ++k)
      s.tolerances.push_back(positive_value(axes, "max_error_percent", k, v[k], "% of rho0"));
  }
  if (axes.has("particle_radius")) {
    const nlohmann::json& v = axis_values(axes, axes.raw("particle_radius"), "particle_radius");
    for (std::size_t k = 0; k < v.size(); ++k) s.radii.push_back(positive_value(axes, "particle_radius", k, v[k], "m"));
  }
  axes.finish();

  if (root.has("front")) {
    JsonObject f = root.object("front");
    s.front.enabled = true;
    const std::string data = f.string("data", "");
    if (data.empty()) f.fail("data", "missing (expected a CSV of T,Z, relative to the study file)");
    s.front.data_path = (fs::path(path).parent_path() / data).lexically_normal().string();
    if (!fs::exists(s.front.data_path)) f.fail("data", "no such file: " + s.front.data_path);
    s.front.n2 = f.positive("n2", 1);
    s.front.min_fraction = f.positive("min_fraction", s.front.min_fraction);
    if (s.front.min_fraction >= 1) f.fail("min_fraction", "expected a share in (0, 1)");
    s.front.max_gap_bins = int(f.integer("max_gap_bins", s.front.max_gap_bins, 0, 100));
    f.finish();
    const nlohmann::json& fluid = s.base.value("fluid", nlohmann::json::array());
    if (!fluid.is_array() || fluid.empty() || !fluid[0].contains("box"))
      root.fail("front", "the base scene's fluid[0] must be a box (the collapsing column)");
  }
  if (root.has("snapshot_time")) s.snapshot_s = root.required_positive("snapshot_time");
  s.reference_method = root.string("reference_method", s.reference_method);
  s.preview_width = int(root.integer("preview_width", s.preview_width, 16, 4096));
  root.finish();
  return s;
}

namespace {

template <int D>
void check_solver(const Scene& scene) {
  (void)make_solver<D>(scene);
}

}  // namespace

std::vector<RunSpec> expand_runs(const StudyDesc& s) {
  const std::vector<DtValue> dts = s.dts.empty() ? std::vector<DtValue>{DtValue{}} : s.dts;
  const std::vector<double> cfls = s.cfls.empty() ? std::vector<double>{kNone} : s.cfls;
  const std::vector<SpeedValue> speeds = s.speeds.empty() ? std::vector<SpeedValue>{SpeedValue{}} : s.speeds;
  const std::vector<double> tols = s.tolerances.empty() ? std::vector<double>{kNone} : s.tolerances;
  const std::vector<double> radii = s.radii.empty() ? std::vector<double>{kNone} : s.radii;
  std::vector<RunSpec> runs;
  std::set<std::string> seen, scenes;
  for (const MethodDesc& m : s.methods)
    for (const DtValue& dt : dts)
      for (double cfl : cfls)
        for (const SpeedValue& c : speeds)
          for (double tol : tols)
            for (double r : radii) {
              RunSpec run;
              run.method_label = m.label;
              run.method = m.solver["method"].get<std::string>();
              const bool eos = is_eos_method(run.method);
              nlohmann::json scene = s.base;
              scene["solver"] = m.solver;
              nlohmann::json& time = scene["time"];
              std::string label = m.label;
              double fixed_dt = kNone;
              if (!s.dts.empty()) {
                if (dt.kind == DtValue::kFixed) fixed_dt = dt.s;
                if (dt.kind == DtValue::kMethod) {
                  if (std::isnan(m.dt_s)) continue;  // a method without its own step: its CFL run stands for it
                  fixed_dt = m.dt_s;
                }
                run.dt_request = std::isnan(fixed_dt) ? "cfl" : number_text(fixed_dt);
                label += "_dt" + run.dt_request;
                if (!std::isnan(fixed_dt)) {
                  // A fixed step: dt_max = dt and the CFL relaxed to 1, DFSPH's to the most it
                  // accepts (unless the cfl axis sets it); stats.csv's dt_mean tells whether the
                  // CFL bound still cut it.
                  time["dt_max"] = fixed_dt;
                  time["cfl"] = run.method == "dfsph" ? double(Dfsph<2>::kMaxCfl) : 1.0;
                  time["dt_min"] = std::min(time.value("dt_min", 1e-6), fixed_dt / 10);
                }
              } else {
                run.dt_request = "cfl";
              }
              if (!std::isnan(cfl)) {
                time["cfl"] = cfl;
                label += "_cfl" + number_text(cfl);
              }
              run.cfl = time.value("cfl", 0.4);
              run.particle_radius = std::isnan(r) ? scene.value("particle_radius", 0.0) : r;
              if (!std::isnan(r)) {
                scene["particle_radius"] = r;
                label += "_r" + number_text(r);
              }
              if (!s.speeds.empty() && eos) {
                double value = c.m_per_s;
                if (c.match_dt && !std::isnan(fixed_dt)) {
                  value = run.cfl * 2 * run.particle_radius / fixed_dt;
                  label += "_cdt";
                } else if (!c.match_dt) {
                  label += "_c" + number_text(value);
                }
                if (!std::isnan(value)) {  // "match_dt" with the CFL step keeps the scene's c
                  scene["solver"].erase("stiffness");
                  scene["solver"]["speed_of_sound"] = value;
                }
              }
              if (eos && scene["solver"].contains("speed_of_sound") && scene["solver"]["speed_of_sound"].is_number()) {
                run.speed_of_sound = scene["solver"]["speed_of_sound"].get<double>();
              }
              if (!s.tolerances.empty() && !eos) {
                scene["solver"]["max_error_percent"] = tol;
                run.max_error_percent = tol;
                label += "_tol" + number_text(tol);
              } else if (!eos) {
                run.max_error_percent = scene["solver"].value("max_error_percent", 0.1);
              }
              run.label = sanitized(label);
              if (!seen.insert(run.label).second) continue;  // an axis that does not apply to this method
              if (!scenes.insert(scene.dump()).second) continue;  // the same run as an earlier combination
              scene["name"] = run.label;
              run.scene = scene;
              try {
                const Scene parsed = parse_scene(scene.dump(), s.scene_path);
                if (eos && std::isnan(run.speed_of_sound) && !scene["solver"].contains("stiffness"))
                  run.speed_of_sound = default_speed_of_sound(parsed);
                if (parsed.dimension == 2)
                  check_solver<2>(parsed);
                else
                  check_solver<3>(parsed);
              } catch (const InputError& e) {
                throw InputError(s.file, "axes", "run " + run.label + ": " + e.what());
              }
              runs.push_back(std::move(run));
            }
  return runs;
}

}  // namespace vslsph::study
