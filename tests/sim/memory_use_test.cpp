// `vslsph check`'s memory estimate (summarize_scene) against the heap the run
// then keeps (Simulation::memory_use), for the solvers whose arrays differ.
#include <gtest/gtest.h>

#include <string>

#include "sim/simulation.h"

namespace vslsph {
namespace {

// A block of water in a closed box, resting: 3D 27000 fluid particles, 2D 4900.
std::string tank_scene(int dim, const std::string& method) {
  const std::string z = dim == 3 ? ", 0" : "";
  const std::string zmax = dim == 3 ? ", 0.3" : "";
  const std::string radius = dim == 3 ? "0.005" : "0.003";
  return R"({"dimension": )" + std::to_string(dim) + R"(, "particle_radius": )" + radius + R"(,
    "gravity": [0, -9.81)" + z + R"(],
    "domain": {"min": [0, 0)" + z + R"(], "max": [0.3, 0.5)" + zmax + R"(]},
    "fluid": [{"box": {"min": [0, 0)" + z + R"(], "max": [0.3, 0.3)" + zmax + R"(]}}],
    "time": {"end": 1, "fps": 25},
    "solver": {"method": ")" + method + R"("}})";
}

template <int D>
void expect_estimate_near_accounts(const std::string& method) {
  const Scene scene = parse_scene(tank_scene(D, method), "tank.json");
  const SceneSummary summary = summarize_scene(scene);
  Simulation<D> sim(scene);
  for (int k = 0; k < 10; ++k) sim.step(scene.time.dt_max_s);
  const MemoryUse m = sim.memory_use();
  const double counted = double(m.total());
  ASSERT_GT(m.particles, 0u);
  ASSERT_GT(m.neighbor_lists, 0u);
  ASSERT_GT(m.pair_factors, 0u);
  // Within a third either way: what a user sizing a machine needs.
  EXPECT_GT(summary.memory_bytes, counted / 1.35) << method << ": counted " << counted / 1e6 << " MB";
  EXPECT_LT(summary.memory_bytes, counted * 1.35) << method << ": counted " << counted / 1e6 << " MB";
}

TEST(MemoryUse, CheckEstimateNearTheAccountsVslsph3D) { expect_estimate_near_accounts<3>("vslsph"); }
TEST(MemoryUse, CheckEstimateNearTheAccountsWcsph3D) { expect_estimate_near_accounts<3>("wcsph"); }
TEST(MemoryUse, CheckEstimateNearTheAccountsDfsph3D) { expect_estimate_near_accounts<3>("dfsph"); }
TEST(MemoryUse, CheckEstimateNearTheAccountsVslsph2D) { expect_estimate_near_accounts<2>("vslsph"); }

}  // namespace
}  // namespace vslsph
