// Table 1 rows (study/run_table.h): sums and means from stats.csv frames, stability, speedups.
#include "study/run_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vslsph::study {
namespace {

FrameRow frame(int k, double wall, long steps, double err, double e_kin, double e_pot) {
  FrameRow f;
  f.frame = k;
  f.time_s = 0.04 * k;
  f.wall_s = wall;
  f.ns_s = wall / 4;
  f.steps = steps;
  f.particles = 100;
  f.density_err_mean = err;
  f.density_err_max = 10 * err;
  f.neighbors_var = k;
  f.kinetic_energy = e_kin;
  f.potential_energy = e_pot;
  f.iterations = 2;
  return f;
}

TEST(RunTable, SumsMeansDriftAndStability) {
  RunResult r;
  summarize({frame(1, 1.0, 100, 0.001, 0, 10), frame(2, 3.0, 300, 0.003, 2, 6)}, 0.08, 25, &r);
  EXPECT_TRUE(r.stable) << r.reason;
  EXPECT_EQ(r.steps, 400);
  EXPECT_DOUBLE_EQ(r.wall_s, 4.0);
  EXPECT_DOUBLE_EQ(r.ms_per_step, 10.0);
  EXPECT_DOUBLE_EQ(r.wall_s_per_sim_s, 4.0 / 0.08);
  EXPECT_DOUBLE_EQ(r.ns_share, 0.25);
  EXPECT_DOUBLE_EQ(r.density_err_mean, 0.002);
  EXPECT_DOUBLE_EQ(r.density_err_max, 0.03);
  EXPECT_DOUBLE_EQ(r.neighbors_var, 1.5);
  EXPECT_DOUBLE_EQ(r.iterations_mean, 2.0);
  EXPECT_DOUBLE_EQ(r.energy_drift, (8.0 - 10.0) / 10.0);

  RunResult short_run;  // stopped after one of three frames: unstable, and no drift to measure
  summarize({frame(1, 1.0, 100, 0.001, 0, 10)}, 0.12, 25, &short_run);
  EXPECT_FALSE(short_run.stable);
  EXPECT_NE(short_run.reason.find("stopped at t = 0.04"), std::string::npos) << short_run.reason;
  EXPECT_TRUE(std::isnan(short_run.energy_drift));

  RunResult nan_run;
  summarize({frame(1, 1.0, 100, NAN, 0, 10), frame(2, 1.0, 100, 0.001, 0, 10)}, 0.08, 25, &nan_run);
  EXPECT_FALSE(nan_run.stable);
}

TEST(RunTable, SpeedupAgainstTheFastestStableReferenceAtTheSameRadius) {
  auto row = [](const std::string& method, double radius, double cost, bool stable) {
    RunResult r;
    r.spec.method = method;
    r.spec.particle_radius = radius;
    r.wall_s_per_sim_s = cost;
    r.stable = stable;
    return r;
  };
  std::vector<RunResult> rows = {row("wcsph", 0.01, 50, true), row("wcsph", 0.01, 20, false),
                                 row("wcsph", 0.01, 150, true), row("vslsph", 0.01, 5, true),
                                 row("vslsph", 0.01, 2, false), row("dfsph", 0.02, 5, true)};
  apply_speedups(rows, "wcsph");
  EXPECT_DOUBLE_EQ(rows[0].speedup_vs_wcsph, 1.0);
  EXPECT_DOUBLE_EQ(rows[2].speedup_vs_wcsph, 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(rows[3].speedup_vs_wcsph, 10.0);
  EXPECT_TRUE(std::isnan(rows[4].speedup_vs_wcsph));  // unstable
  EXPECT_TRUE(std::isnan(rows[5].speedup_vs_wcsph));  // no WCSPH run at r = 0.02
}

}  // namespace
}  // namespace vslsph::study
