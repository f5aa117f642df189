// The cost of each effect (issue 13): one 3D dam break stepped with no effect
// and with each effect alone, side by side. Every variant is its own
// Simulation of the same scene with the scene's "effects" replaced; all are
// advanced to the same warm-up time, then stepped in interleaved rounds
// (round r steps variant 1, 2, ... each `steps` steps) so that machine noise
// spreads over all of them. Prints ms/step (mean over rounds, and the min and
// max round), the effect's own share of the step time (world.effect_s) and
// the ratio to the no-effect variant; for the implicit viscosity its CG iterations per step.
// Run: build/bench/effects_bench [SCENE.json] [--warmup S] [--rounds N] [--steps K]
// (default scenes/demo_dam_break.json: 4096 particles, VSLSPH).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "sim/effects/viscosity_weiler2018.h"
#include "sim/scene.h"
#include "sim/simulation.h"

namespace vslsph {
namespace {

struct Variant {
  std::string label;
  std::string key;          // "" for none
  nlohmann::json params;
  std::unique_ptr<Simulation<3>> sim;
  std::vector<double> round_ms;  // ms/step of each round
  double step_s = 0, effect_s = 0;
  long steps = 0;
  long cg_iterations = -1;  // the implicit viscosity's CG iterations so far (warm-up included); -1: none
};

int run(int argc, char** argv) {
  std::string path = VSLSPH_SOURCE_DIR "/scenes/demo_dam_break.json";
  double warmup_s = 0.1;
  int rounds = 5, steps = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--warmup" && i + 1 < argc) warmup_s = std::atof(argv[++i]);
    else if (a == "--rounds" && i + 1 < argc) rounds = std::atoi(argv[++i]);
    else if (a == "--steps" && i + 1 < argc) steps = std::atoi(argv[++i]);
    else if (!a.empty() && a[0] != '-') path = a;
    else {
      std::fprintf(stderr, "usage: effects_bench [SCENE.json] [--warmup S] [--rounds N] [--steps K]\n");
      return 2;
    }
  }
  const Scene base = load_scene(path);
  if (base.dimension != 3) {
    std::fprintf(stderr, "%s: expected a 3D scene\n", path.c_str());
    return 2;
  }
  std::vector<Variant> variants;
  auto add = [&](const std::string& label, const std::string& key, const char* json) {
    Variant v;
    v.label = label;
    v.key = key;
    v.params = nlohmann::json::parse(json);
    variants.push_back(std::move(v));
  };
  add("none", "", "{}");
  add("viscosity standard nu 1e-4", "viscosity", R"({"model": "standard", "nu": 1e-4})");
  add("viscosity xsph eps 0.05", "viscosity", R"({"model": "xsph", "epsilon": 0.05})");
  add("viscosity weiler2018 nu 1e-4", "viscosity", R"({"model": "weiler2018", "nu": 1e-4})");
  add("viscosity weiler2018 nu 0.1", "viscosity", R"({"model": "weiler2018", "nu": 0.1})");
  add("surface_tension akinci2013 gamma 0.5", "surface_tension", R"({"gamma": 0.5})");
  add("surface_tension csf sigma 0.0728", "surface_tension", R"({"model": "csf", "sigma": 0.0728})");
  add("drag (defaults)", "drag", "{}");
  add("vorticity eps 0.02", "vorticity", R"({"epsilon": 0.02})");
  for (Variant& v : variants) {
    Scene scene = base;
    scene.effects.clear();
    if (!v.key.empty()) scene.effects.push_back({v.key, v.params});
    v.sim = std::make_unique<Simulation<3>>(scene);
    FrameAccumulator acc;
    v.sim->advance_to(warmup_s, &acc);
    std::fprintf(stderr, "warmed up: %s (%zu particles, %zu effects)\n", v.label.c_str(),
                 v.sim->world().fluid.size(), v.sim->world().effects.size());
  }
  for (int r = 0; r < rounds; ++r)
    for (Variant& v : variants) {
      World<3>& w = v.sim->world();
      double before = 0;
      for (double t : w.effect_s) before += t;
      const auto start = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k) v.sim->step(1.0);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      double after = 0;
      for (double t : w.effect_s) after += t;
      if (!w.effects.empty())
        if (const auto* weiler = dynamic_cast<const ViscosityWeiler2018<3>*>(w.effects[0].get()))
          v.cg_iterations = weiler->total_iterations();
      v.round_ms.push_back(1e3 * s / steps);
      v.step_s += s;
      v.effect_s += after - before;
      v.steps += steps;
    }
  const double none_ms = 1e3 * variants[0].step_s / double(variants[0].steps);
  std::printf("scene %s, %zu particles, solver %s, %d rounds x %d steps per variant, interleaved\n", path.c_str(),
              variants[0].sim->world().fluid.size(), base.solver.method.c_str(), rounds, steps);
  std::printf("%-38s %9s %9s %9s %12s %9s %9s\n", "variant", "ms/step", "min", "max", "effect ms", "share",
              "vs none");
  for (const Variant& v : variants) {
    double lo = v.round_ms[0], hi = v.round_ms[0];
    for (double m : v.round_ms) lo = std::min(lo, m), hi = std::max(hi, m);
    const double ms = 1e3 * v.step_s / double(v.steps), effect_ms = 1e3 * v.effect_s / double(v.steps);
    std::printf("%-38s %9.3f %9.3f %9.3f %12.3f %8.1f%% %9.3f", v.label.c_str(), ms, lo, hi, effect_ms,
                100 * effect_ms / ms, ms / none_ms);
    if (v.cg_iterations >= 0)
      std::printf("  (CG %.1f iterations/step over %llu steps)", double(v.cg_iterations) / double(v.sim->world().step),
                  static_cast<unsigned long long>(v.sim->world().step));
    std::printf("\n");
  }
  return 0;
}

}  // namespace
}  // namespace vslsph

int main(int argc, char** argv) {
  try {
    return vslsph::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "effects_bench: %s\n", e.what());
    return 1;
  }
}
