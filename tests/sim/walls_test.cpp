// Walled domains keep their fluid: a lone fast particle has no pressure and
// so no wall force, and would cross the one layer of wall particles in a step;
// the domain-wall safety net (Simulation::step) puts it back on the face.
#include <gtest/gtest.h>

#include "sim/scene.h"
#include "sim/simulation.h"

namespace vslsph {
namespace {

template <int D>
void check_fast_block_stays_inside(const std::string& text) {
  const Scene scene = parse_scene(text, "walls.json");
  Simulation<D> sim(scene);
  FrameAccumulator acc;
  sim.advance_to(scene.time.end_s, &acc);
  EXPECT_EQ(sim.removed(), 0) << "particles left the walled domain";
  EXPECT_GT(sim.wall_corrections(), 0) << "the block never reached the wall: the test does not test the net";
  for (const auto& x : sim.world().fluid.x)
    for (int d = 0; d < D; ++d) {
      EXPECT_GE(x[d], scene.domain.min[d]);
      EXPECT_LE(x[d], scene.domain.max[d]);
    }
}

TEST(Walls, FastSparseBlockStaysInside2D) {
  // 3 x 3 particles thrown at 30 m/s into the right wall and the floor.
  check_fast_block_stays_inside<2>(R"({"dimension": 2, "particle_radius": 0.01,
    "domain": {"min": [0, 0], "max": [0.5, 0.5]},
    "fluid": [{"box": {"min": [0.2, 0.2], "max": [0.26, 0.26]}, "velocity": [30, -20]}],
    "time": {"end": 0.1, "fps": 10, "dt_max": 0.001}, "solver": {"method": "wcsph"}})");
}

TEST(Walls, FastSparseBlockStaysInside3D) {
  check_fast_block_stays_inside<3>(R"({"dimension": 3, "particle_radius": 0.02,
    "domain": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.5]},
    "fluid": [{"box": {"min": [0.2, 0.2, 0.2], "max": [0.28, 0.28, 0.28]}, "velocity": [30, -20, 10]}],
    "time": {"end": 0.1, "fps": 10, "dt_max": 0.001}, "solver": {"method": "vslsph"}})");
}

}  // namespace
}  // namespace vslsph
