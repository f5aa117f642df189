// Every solver runs the tiny 2D and 3D dam breaks to the end without NaN
// (Simulation::step throws on a non-finite state), VSLSPH's default h update
// stays off its upper clamp, and neighbors_var is finite and bounded.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/solvers/vslsph/vslsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

template <int D>
FrameStats run_to_end(const Scene& scene, const std::string& method, double end_s, HClampStats* clamp = nullptr) {
  Simulation<D> sim(scene, method);
  FrameAccumulator acc;
  EXPECT_NO_THROW(sim.advance_to(end_s, &acc)) << method;
  const FrameStats s = sim.frame_stats(1, acc);
  EXPECT_TRUE(std::isfinite(s.kinetic_energy)) << method;
  EXPECT_GT(s.particles, 0);
  if (clamp)
    if (auto* v = dynamic_cast<Vslsph<D>*>(&sim.solver())) *clamp = v->clamp_stats();
  return s;
}

class DamBreak2D : public testing::TestWithParam<const char*> {};
TEST_P(DamBreak2D, RunsToTheEnd) {
  const Scene scene = test::scene_file("scenes/tests/dam_break_2d_tiny.json");
  run_to_end<2>(scene, GetParam(), scene.time.end_s);
}
INSTANTIATE_TEST_SUITE_P(Solvers, DamBreak2D, testing::Values("wcsph", "pcisph", "iisph", "dfsph", "vslsph"));

class DamBreak3D : public testing::TestWithParam<const char*> {};
TEST_P(DamBreak3D, RunsToTheEnd) {
  const Scene scene = test::scene_file("scenes/tests/dam_break_3d_tiny.json");
  run_to_end<3>(scene, GetParam(), scene.time.end_s);
}
INSTANTIATE_TEST_SUITE_P(Solvers, DamBreak3D, testing::Values("wcsph", "pcisph", "iisph", "dfsph", "vslsph"));

// Default reading: no particle sits at the upper clamp for long; the lower
// bound h0 is where every compressed particle is by design (h_update.h), so
// its share is reported, not bounded.
template <int D>
void check_clamps(const char* file) {
  const Scene scene = test::scene_file(file);
  HClampStats c;
  run_to_end<D>(scene, "vslsph", scene.time.end_s, &c);
  ASSERT_GT(c.particle_steps, 0);
  const double upper = double(c.at_upper) / double(c.particle_steps);
  const double lower = double(c.at_lower) / double(c.particle_steps);
  std::printf("%dD tiny dam break, default h update: %ld particle-steps, %.4f%% at h_max, %.1f%% at h_min = h0\n", D,
              c.particle_steps, 100 * upper, 100 * lower);
  EXPECT_EQ(c.at_upper, 0) << "upper clamp hit in " << 100 * upper << "% of particle-steps";
}
TEST(VslsphClamps, TinyDamBreak2D) { check_clamps<2>("scenes/tests/dam_break_2d_tiny.json"); }
TEST(VslsphClamps, TinyDamBreak3D) { check_clamps<3>("scenes/tests/dam_break_3d_tiny.json"); }

// neighbors_var regression: same scene, same initial h, VSLSPH and WCSPH.
// Physics guarantees only that it is finite, non-negative and at most the
// square of the largest count; the comparison is reported (docs/solvers.md).
TEST(NeighborsVar, FiniteAndBounded) {
  const Scene scene = test::scene_file("scenes/tests/dam_break_2d_tiny.json");
  for (const char* method : {"wcsph", "vslsph"}) {
    const FrameStats s = run_to_end<2>(scene, method, 0.4);
    EXPECT_TRUE(std::isfinite(s.neighbors_var)) << method;
    EXPECT_GE(s.neighbors_var, 0) << method;
    EXPECT_LE(s.neighbors_var, double(s.neighbors_max) * double(s.neighbors_max)) << method;
    EXPECT_GT(s.neighbors_mean, 0) << method;
    std::printf("%s: neighbors mean %.2f var %.2f at t = 0.4 s\n", method, s.neighbors_mean, s.neighbors_var);
  }
}

}  // namespace
}  // namespace vslsph
