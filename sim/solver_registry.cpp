// The registration tables: scene names -> creators, for solvers and effects.
#include <functional>

#include "sim/effects/drag_quadratic.h"
#include "sim/effects/surface_tension_akinci2013.h"
#include "sim/effects/viscosity_standard.h"
#include "sim/effects/vorticity_confinement_macklin2013.h"
#include "sim/solver.h"
#include "sim/solvers/dfsph/dfsph.h"
#include "sim/solvers/iisph/iisph.h"
#include "sim/solvers/pcisph/pcisph.h"
#include "sim/solvers/vslsph/vslsph.h"
#include "sim/solvers/wcsph/wcsph.h"

namespace vslsph {
namespace {

template <int D>
using SolverCreator = std::function<std::unique_ptr<Solver<D>>(JsonObject&, const Scene&)>;

template <int D>
struct SolverEntry {
  const char* name;
  SolverCreator<D> create;
};

template <int D>
std::vector<SolverEntry<D>> solver_table() {
  return {
      {"wcsph", [](JsonObject& p, const Scene& s) { return std::make_unique<Wcsph<D>>(p, s); }},
      {"pcisph", [](JsonObject& p, const Scene& s) { return std::make_unique<Pcisph<D>>(p, s); }},
      {"iisph", [](JsonObject& p, const Scene& s) { return std::make_unique<Iisph<D>>(p, s); }},
      {"dfsph", [](JsonObject& p, const Scene& s) { return std::make_unique<Dfsph<D>>(p, s); }},
      {"vslsph", [](JsonObject& p, const Scene& s) { return std::make_unique<Vslsph<D>>(p, s); }},
  };
}

template <int D>
using EffectCreator = std::function<std::unique_ptr<Effect<D>>(JsonObject&, const Scene&)>;

template <int D>
std::vector<std::pair<const char*, EffectCreator<D>>> effect_table() {
  return {
      {"viscosity", [](JsonObject& p, const Scene& s) { return make_viscosity<D>(p, s); }},
      {"surface_tension", [](JsonObject& p, const Scene& s) { return make_surface_tension<D>(p, s); }},
      {"drag", [](JsonObject& p, const Scene& s) { return make_drag<D>(p, s); }},
      {"vorticity", [](JsonObject& p, const Scene& s) { return make_vorticity<D>(p, s); }},
  };
}

}  // namespace

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const auto& e : solver_table<3>()) names.push_back(e.name);
  return names;
}

template <int D>
std::unique_ptr<Solver<D>> make_solver(const Scene& scene, const std::string& method_override) {
  const std::string method = method_override.empty() ? scene.solver.method : method_override;
  for (const auto& entry : solver_table<D>()) {
    if (method != entry.name) continue;
    // An override runs the scene under another method: the scene's parameter
    // block belongs to its own method, so the new one starts from defaults.
    const nlohmann::json none = nlohmann::json::object();
    const bool own = method == scene.solver.method;
    JsonObject params(own ? scene.solver.params : none, "solver", scene.file);
    auto solver = entry.create(params, scene);
    params.finish();
    return solver;
  }
  std::string list;
  for (const auto& n : solver_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError(scene.file, method_override.empty() ? "solver.method" : "--solver",
                   "unknown solver \"" + method + "\" (expected one of: " + list + ")");
}

template <int D>
std::vector<std::unique_ptr<Effect<D>>> make_effects(const Scene& scene) {
  std::vector<std::unique_ptr<Effect<D>>> out;
  for (const EffectDesc& desc : scene.effects) {
    bool found = false;
    for (const auto& [name, create] : effect_table<D>()) {
      if (desc.name != name) continue;
      JsonObject params(desc.params, "effects." + desc.name, scene.file);
      out.push_back(create(params, scene));
      params.finish();
      found = true;
    }
    if (!found) {
      std::string list;
      for (const auto& [name, create] : effect_table<D>()) list += (list.empty() ? "" : ", ") + std::string(name);
      throw InputError(scene.file, "effects." + desc.name, "unknown effect (expected one of: " + list + ")");
    }
  }
  return out;
}

template std::unique_ptr<Solver<2>> make_solver<2>(const Scene&, const std::string&);
template std::unique_ptr<Solver<3>> make_solver<3>(const Scene&, const std::string&);
template std::vector<std::unique_ptr<Effect<2>>> make_effects<2>(const Scene&);
template std::vector<std::unique_ptr<Effect<3>>> make_effects<3>(const Scene&);

}  // namespace vslsph
