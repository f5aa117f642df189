// Vorticity confinement (Macklin & Mueller 2013): the curl estimate is right
// for a rigid rotation, and the enstrophy of a stirred box (a Taylor-Green
// cell in a closed 2D tank, WCSPH with viscosity) decays slower with the
// effect than without.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sim/effects/vorticity_confinement_macklin2013.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "tests/effects/shear_wave.h"

namespace vslsph {
namespace {

// v = Omega e_z x (x - c): curl v = 2 Omega e_z, on interior particles of a lattice jittered by 0.15
// spacings: their mean within 5 %, each within 25 % (the uncorrected SPH gradient's error on a jittered set).
TEST(VorticityConfinement, CurlOfARigidRotation) {
  shear_wave::Lattice<2> l = shear_wave::make_lattice<2>(30, 0.3, 0.15);
  World<2>& w = l.world;
  const double omega = 3;  // 1/s
  const Vec<2> c = Vec<2>::Constant(0.5 * l.edge);
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Vec<2> r = w.fluid.x[i] - c;
    w.fluid.v[i] = omega * Vec<2>(-r[1], r[0]);
  }
  update_neighbors(w);
  compute_density(w);
  std::vector<Vec<3>> curl;
  compute_vorticity(w, &curl);
  int checked = 0;
  double mean = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    if ((w.fluid.x[i] - c).norm() > 0.3 * l.edge) continue;
    EXPECT_NEAR(curl[i][2], 2 * omega, 0.25 * 2 * omega) << "particle " << i;
    EXPECT_EQ(curl[i][0], 0);
    mean += curl[i][2];
    ++checked;
  }
  ASSERT_GT(checked, 100);
  mean /= checked;
  EXPECT_NEAR(mean, 2 * omega, 0.05 * 2 * omega);
  std::printf("curl of a rigid rotation: mean %.4g 1/s, exact %.4g 1/s\n", mean, 2 * omega);
}

std::string stirred_box(bool confinement) {
  return std::string(R"({"name": "stirred", "dimension": 2, "particle_radius": 0.004, "gravity": [0, 0],
    "domain": {"min": [0, 0], "max": [0.2, 0.2]},
    "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
    "time": {"end": 1.0, "fps": 10, "cfl": 0.4, "dt_max": 0.002},
    "solver": {"method": "wcsph", "speed_of_sound": 4},
    "effects": {"viscosity": {"nu": 1e-3})") +
         (confinement ? R"(, "vorticity": {"epsilon": 0.02}})" : "}") + "}";
}

double enstrophy(const World<2>& w) {
  std::vector<Vec<3>> curl;
  compute_vorticity(w, &curl);
  double e = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) e += w.fluid.mass[i] * curl[i].squaredNorm();
  return e;
}

/// Enstrophy sum_i m_i |omega_i|^2 after `t_s` over its value after the first step.
double enstrophy_ratio(bool confinement, double t_s) {
  Simulation<2> sim(parse_scene(stirred_box(confinement), "stirred.json"));
  World<2>& w = sim.world();
  const double l = 0.2, u = 0.2;  // m, m/s
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Vec<2> x = w.fluid.x[i] / l;
    w.fluid.v[i] = u * Vec<2>(std::sin(kPi * x[0]) * std::cos(kPi * x[1]), -std::cos(kPi * x[0]) * std::sin(kPi * x[1]));
  }
  FrameAccumulator acc;
  sim.advance_to(0.01, &acc);
  const double e0 = enstrophy(w);
  sim.advance_to(t_s, &acc);
  return enstrophy(w) / e0;
}

TEST(VorticityConfinement, StirredBoxKeepsItsEnstrophyLonger) {
  const double t = 0.6;  // s
  const double without = enstrophy_ratio(false, t), with = enstrophy_ratio(true, t);
  std::printf("stirred box, enstrophy after %.2f s / after 0.01 s: %.3f without, %.3f with confinement\n", t,
              without, with);
  EXPECT_LT(without, 0.95) << "the box did not lose enstrophy without the effect: the test shows nothing";
  EXPECT_GT(with, without * 1.05) << "without " << without << ", with " << with;
}

}  // namespace
}  // namespace vslsph
