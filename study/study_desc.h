#pragma once
// A study file (scenes/studies/*.json, docs/accuracy-vs-time.md): a base
// scene and the axes to sweep, expanded into one scene per combination.
// The analogue of Li et al. 2023's Table 1 (methods at their own time steps),
// extended to every method x step x stiffness/tolerance x resolution.

#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vslsph::study {

inline constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

/// One entry of the "method" axis: a label and the scene's whole "solver" block.
struct MethodDesc {
  std::string label;         ///< run-name prefix, e.g. "vslsph_eq17"
  nlohmann::json solver;     ///< {"method": ..., parameters}
  double dt_s = kNone;       ///< the method's own step, s ("dt": "method"; e.g. the paper's Table 1); none: no such run
};

/// One value of the "dt" axis: the scene's CFL step, a fixed step, or the method's own.
struct DtValue {
  enum Kind { kCfl, kFixed, kMethod } kind = kCfl;
  double s = kNone;  ///< s, for kFixed
};

/// One value of the "speed_of_sound" axis: c in m/s, or "match_dt": c = cfl 2 r / dt,
/// the stiffest fluid whose acoustic CFL step is the run's fixed dt (with the
/// CFL step, "match_dt" keeps the scene's c).
struct SpeedValue {
  bool match_dt = false;
  double m_per_s = kNone;
};

/// Surge-front validation against Martin & Moyce 1952 (study/surge_front.h).
struct FrontDesc {
  bool enabled = false;
  std::string data_path;     ///< CSV with columns T,Z ('#' comment lines)
  double n2 = 1;             ///< column height / width of the data set; checked against the scene
  double min_fraction = 0.03;  ///< a bin counts as fluid with >= this share of the fullest bin's particles
  int max_gap_bins = 1;      ///< sparse bins (width 2 r) the front may bridge; spray beyond is ignored
};

struct StudyDesc {
  std::string file;          ///< the study file, for messages
  std::string name;          ///< output folder name (default: file stem)
  std::string scene_path;    ///< base scene, resolved against the study file's folder
  nlohmann::json base;       ///< the base scene's JSON with "scene_overrides" merged in
  std::string base_method;   ///< the base scene's solver.method
  std::vector<MethodDesc> methods;
  std::vector<DtValue> dts;             ///< empty: axis absent
  std::vector<double> cfls;
  std::vector<SpeedValue> speeds;
  std::vector<double> tolerances;       ///< max_error_percent, %
  std::vector<double> radii;            ///< particle_radius, m
  FrontDesc front;
  double snapshot_s = kNone;            ///< instant of Figs. 3/6 (default: half the run)
  std::string reference_method = "wcsph";  ///< speedup_vs_wcsph's baseline method
  int preview_width = 480;              ///< pixels of neighbors_<run>.png / density_<run>.png
};

/// One combination: its name, axis values (kNone where the axis is absent or
/// does not apply to the method) and its scene.
struct RunSpec {
  std::string label;
  std::string method_label, method;
  std::string dt_request;    ///< "cfl", or the fixed step in s as text
  double cfl = kNone, speed_of_sound = kNone, max_error_percent = kNone, particle_radius = kNone;
  nlohmann::json scene;      ///< the run's scene file contents
};

/// True for the weakly compressible (EOS) solvers that take speed_of_sound.
bool is_eos_method(const std::string& method);

/// Reads a study file and its base scene. Throws InputError naming the file
/// and field (unknown axis or key, empty sweep, wrong type, base scene invalid).
StudyDesc load_study(const std::string& path);

/// Every combination of the axes in order (methods outermost), duplicates
/// dropped: an axis that does not apply to a method, or a combination whose
/// scene is the same as an earlier one's (e.g. two method entries with the
/// same solver block at the CFL step). Each run's scene is
/// parsed and its solver built once to validate it: a failure is an
/// InputError naming the study file, the axes and the run.
std::vector<RunSpec> expand_runs(const StudyDesc& study);

}  // namespace vslsph::study
