// Hard cases stay numerically stable, for every solver: small 2D scenes of
// the violent situations users hit (a splash into a shallow pool, a 10 m/s
// jet against a wall, isolated particles in free flight), each checked after
// every step with the suite's bounds (tests/stability/stability_harness.h).
// Cases a solver cannot pass are listed in docs/stability.md with the values
// measured here, and the test prints them; they are never skipped silently.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/stability/stability_harness.h"

namespace vslsph {
namespace {

using stability::kSolvers;

// Walled 2D box, r = 5 mm, nu = 1e-4 m^2/s (as the 2D dam break); the speed of
// sound of the weakly compressible solvers is fixed so that every case has
// the same stiffness: c = 40 m/s, 4x the 10 m/s of the fastest case.
std::string scene_json(const std::string& solver, const std::string& fluid, const Real end_s, const Real width,
                       const Real height) {
  const std::string params = stability::solver_json(solver);
  return R"({"dimension": 2, "particle_radius": 0.005, "domain": {"min": [0, 0], "max": [)" + std::to_string(width) +
         ", " + std::to_string(height) + R"(]}, "fluid": )" + fluid + R"(, "time": {"end": )" + std::to_string(end_s) +
         R"(, "dt_max": 0.001}, "solver": )" + params + R"(, "effects": {"viscosity": {"nu": 1e-4}}})";
}

struct Case {
  const char* name;
  std::string fluid;
  Real end_s, width, height;
};

std::vector<Case> cases() {
  return {
      // A 0.1 x 0.1 m column dropped 0.3 m into a 2 cm pool: thin sheets, spray.
      {"splash",
       R"([{"box": {"min": [0, 0], "max": [0.6, 0.02]}}, {"box": {"min": [0.25, 0.32], "max": [0.35, 0.42]}}])",
       0.35, 0.6, 0.5},
      // A 10 m/s jet, 3 cm thick, against the right wall.
      {"jet",
       R"([{"box": {"min": [0.05, 0.1], "max": [0.25, 0.13]}, "velocity": [10, 0]}])", 0.06, 0.4, 0.3},
      // Three particles far apart in free flight: h and densities of isolated particles.
      {"isolated",
       R"([{"box": {"min": [0.1, 0.5], "max": [0.112, 0.512]}, "velocity": [1, 2]},
          {"box": {"min": [0.3, 0.5], "max": [0.312, 0.512]}, "velocity": [-1, 1]},
          {"box": {"min": [0.5, 0.6], "max": [0.512, 0.612]}}])",
       0.25, 0.7, 0.8},
  };
}

void run_all(const Case& c) {
  for (const char* solver : kSolvers) {
    Simulation<2> sim(parse_scene(scene_json(solver, c.fluid, c.end_s, c.width, c.height), "stability.json"));
    stability::report(c.name, solver, stability::run_case(sim, c.end_s, stability::Bounds{}), stability::known_failures());
  }
}

TEST(Stability, SplashIntoShallowPool) { run_all(cases()[0]); }
TEST(Stability, JetAgainstWall) { run_all(cases()[1]); }
TEST(Stability, IsolatedParticlesInFreeFlight) { run_all(cases()[2]); }

}  // namespace
}  // namespace vslsph
