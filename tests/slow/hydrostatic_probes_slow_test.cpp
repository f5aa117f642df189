// Issue 17's wall-pressure target met (label slow): Adami et al. 2012's wall
// pressure on the continuity density with Fourtakas et al. 2019's density
// diffusion. The diffusion removes the static row-to-row pressure pattern
// that the summation density leaves (tests/sim/hydrostatic_probes_test.cpp);
// what remains is within 2 % once the column has settled 6 s (after 2 s the
// acoustic ringing still adds about 0.5 %). Floor sensor within 2 % of
// rho0 g H, the wall sensors at y = 0.05-0.2 m within 2 % of rho0 g (H - y),
// averaged over every step of 1 s. Measured figures: docs/solvers.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/sim/hydrostatic_column.h"

namespace vslsph {
namespace {

TEST(HydrostaticProbesSlow, AdamiWallsWithFourtakasDiffusionWithinTwoPercent) {
  const char* diffusion = R"("boundary_pressure": "adami", "density": "continuity",
                             "density_diffusion": {"model": "fourtakas", "delta": 0.1})";
  for (const std::string& solver : {std::string(R"({"method": "wcsph", )") + diffusion + "}",
                                   std::string(R"({"method": "vslsph", "pressure_force": "symmetric", )") +
                                       diffusion + "}"}) {
    const hydrostatic_column::Reading r = hydrostatic_column::read(solver, 6.0, 1.0);
    std::printf("%s\n  floor error %+.2f %%, worst wall error %.2f %% (y = %.2f m), max speed %.4f m/s\n",
                solver.c_str(), 100 * r.floor_error, 100 * r.worst_wall_error, r.worst_wall_y, r.speed);
    EXPECT_LT(std::abs(r.floor_error), 0.02) << solver << " floor sensor error " << 100 * r.floor_error << " %";
    EXPECT_LT(r.worst_wall_error, 0.02) << solver << " wall sensor error " << 100 * r.worst_wall_error
                                        << " % at y = " << r.worst_wall_y << " m";
    EXPECT_LT(r.speed, 0.1) << solver << ": the column did not settle (m/s)";
  }
}

// The cause of the summation density's 5-7 % (docs/solvers.md): a static
// pattern of particle pressure alternating from row to row, which Fourtakas'
// diffusion smooths away. Same column, 2 s / 0.2 s, WCSPH with Adami's walls.
TEST(HydrostaticProbesSlow, FourtakasDiffusionRemovesTheRowPattern) {
  const hydrostatic_column::Reading summation =
      hydrostatic_column::read(R"({"method": "wcsph", "boundary_pressure": "adami"})");
  const hydrostatic_column::Reading diffused = hydrostatic_column::read(
      R"({"method": "wcsph", "boundary_pressure": "adami", "density": "continuity",
          "density_diffusion": {"model": "fourtakas", "delta": 0.1}})");
  std::printf("row-to-row pressure pattern, mean |p_k - (p_k-1 + p_k+1)/2| / (rho0 g H): summation %.2f %%, "
              "continuity + fourtakas %.2f %%\n",
              100 * summation.row_alternation, 100 * diffused.row_alternation);
  EXPECT_GT(summation.row_alternation, 0.01) << "the summation density's row pattern is gone: update docs/solvers.md";
  EXPECT_LT(3 * diffused.row_alternation, summation.row_alternation);
}

}  // namespace
}  // namespace vslsph
