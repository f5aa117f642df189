// The CFL step: bounded by dt_max and the frame end, and never clamped up to
// dt_min: a stable step shorter than dt_min stops the run with a diagnosis.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>
#include <string>

#include "sim/solvers/wcsph/wcsph.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

TEST(TimeStep, FollowsTheFastestParticle) {
  World<2> w = test::random_cloud<2>(200, 0.2, 0.005, 1, 1);
  for (auto& v : w.fluid.v) v.setZero();
  w.fluid.v[17] = Vec<2>(3, 4);  // 5 m/s
  // No acoustic bound; the acceleration bound (a = 0 here) does not apply.
  for (auto& a : w.fluid.a) a.setZero();
  const Real expected = w.time.cfl * w.spacing() / 5;
  EXPECT_DOUBLE_EQ(cfl_time_step(w, 0, 1.0), expected);
  EXPECT_DOUBLE_EQ(cfl_time_step(w, 0, expected / 2), expected / 2) << "the frame end bounds the step";
  // One to two steps from a frame end: two equal steps, never a full step and a sliver.
  // Any other limit is only a bound.
  EXPECT_DOUBLE_EQ(cfl_time_step(w, 0, 1.1 * expected), expected);
  w.limit_is_frame_end = true;
  EXPECT_DOUBLE_EQ(cfl_time_step(w, 0, 1.1 * expected), 0.55 * expected);
  EXPECT_DOUBLE_EQ(cfl_time_step(w, 0, 1.9 * expected), 0.95 * expected);
  EXPECT_DOUBLE_EQ(cfl_time_step(w, 0, 2 * expected), expected);
}

// Through the time loop: a run that crosses many frame ends takes no sliver of a step
// (the shortest is at least a third of the longest: steps grow at most 1.1 times per
// step, and a frame's last stretch is split, not sliced), and a split does not hold
// the steps back: each frame starts again at the full step.
TEST(TimeStep, FrameEndsLeaveNoSliver) {
  // A tank at rest steps at dt_max = 2 ms; frames of 4.2 ms are 2, 1.1 and 1.1 ms
  // (2, 2 and a sliver of 0.2 ms without the split).
  Scene scene = test::tank_scene_2d(R"({"method": "dfsph"})", 0.4, 0.3, 0.01, 0.3);
  scene.time.fps = 1 / 0.0042;
  Simulation<2> sim(scene);
  std::vector<Real> steps, first_of_frame;
  bool first = true;
  int frame = 0;
  sim.set_step_observer([&](const World<2>&, Real dt) {
    steps.push_back(dt);
    if (first && frame > 10) first_of_frame.push_back(dt);
    first = false;
  });
  for (frame = 1; frame <= 60; ++frame) {
    first = true;
    FrameAccumulator acc;
    sim.advance_to(Real(frame) / scene.time.fps, &acc);
  }
  ASSERT_GT(first_of_frame.size(), 40u);
  const Real longest = *std::max_element(steps.begin(), steps.end());
  const Real shortest = *std::min_element(steps.begin() + 10, steps.end());  // after the growth from rest
  EXPECT_GT(shortest, longest / 3) << "a frame end left a sliver of " << shortest << " s (longest " << longest << " s)";
  for (Real dt : first_of_frame) EXPECT_DOUBLE_EQ(dt, scene.time.dt_max_s) << "a split held the next frame's step back";
}

TEST(TimeStep, StepBelowDtMinIsRefusedNotClamped) {
  World<2> w = test::random_cloud<2>(200, 0.2, 0.005, 1, 1);
  for (auto& a : w.fluid.a) a.setZero();
  w.time.dt_min_s = 1e-6;
  w.fluid.v[17] = Vec<2>(0, 1e4);  // CFL step 0.4 * 0.01 / 1e4 = 4e-7 s < dt_min
  try {
    const Real dt = cfl_time_step(w, 0, 1.0);
    FAIL() << "a step of " << dt << " s was returned although the CFL limit is 4e-7 s and dt_min 1e-6 s";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("time.dt_min"), std::string::npos) << what;
    EXPECT_NE(what.find("10000"), std::string::npos) << "the message should name the fastest speed: " << what;
  }
}

// The default speed of sound reads the fall height against gravity, whichever
// axis it points along: the same column under g along -y and along -z.
TEST(TimeStep, DefaultSpeedOfSoundFollowsGravity) {
  auto scene = [](const std::string& gravity, const std::string& fluid_max,
                  const std::string& fluid_min = "[0, 0, 0]") {
    return parse_scene(R"({"dimension": 3, "particle_radius": 0.01, "gravity": )" + gravity +
                           R"(, "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
        "fluid": [{"box": {"min": )" + fluid_min + R"(, "max": )" + fluid_max + R"(}}], "time": {"end": 1}, "solver": {"method": "wcsph"}})",
                       "c.json");
  };
  const Real expected = 10 * std::sqrt(2 * 9.81 * 0.5);
  EXPECT_NEAR(default_speed_of_sound(scene("[0, -9.81, 0]", "[0.2, 0.5, 0.2]")), expected, 1e-9);
  EXPECT_NEAR(default_speed_of_sound(scene("[0, 0, -9.81]", "[0.2, 0.2, 0.5]")), expected, 1e-9)
      << "a scene with z up gets the height along y";
  EXPECT_NEAR(default_speed_of_sound(scene("[9.81, 0, 0]", "[1, 0.2, 0.2]", "[0.5, 0, 0]")), expected, 1e-9)
      << "gravity along +x: the fluid's top is its low-x face, the floor x = 1";
}

// A density solve that stops at its iteration cap is not accepted silently:
// the step is retried from the same state at half the length, three times.
TEST(TimeStep, IterationCapRetriesTheStepAtHalfLength) {
  // The CFL step is chosen before the iterations: the same for both set-ups.
  auto first_step = [](const std::string& control) {
    Simulation<2> sim(test::tank_scene_2d(R"({"method": "pcisph", )" + control + "}", 0.2, 0.1, 0.005, 0.1));
    return sim.step(1.0);
  };
  const StepReport free = first_step(R"("max_error_percent": 0.1, "max_iterations": 100)");
  EXPECT_EQ(free.cap_hits + free.retries, 0) << "0.1 % must be reachable in 100 iterations from rest";
  const StepReport capped = first_step(R"("max_error_percent": 1e-9, "min_iterations": 1, "max_iterations": 1)");
  EXPECT_EQ(capped.retries, 3);
  EXPECT_EQ(capped.cap_hits, 4) << "each attempt at 1 iteration misses 1e-9 %";
  EXPECT_DOUBLE_EQ(capped.dt_s, free.dt_s / 8);
}

}  // namespace
}  // namespace vslsph
