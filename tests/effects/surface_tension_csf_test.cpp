// Surface tension as a continuum surface force (sim/effects/surface_tension_csf.h):
// a flat face has no curvature and unit area weight, a drop at rest has
// curvature 1/R and Laplace's pressure, and a squeezed drop oscillates at
// Rayleigh's period, and a square (cube) rounds, in 2D and 3D (issue 13).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/effects/surface_tension_csf.h"
#include "sim/scene.h"
#include "sim/simulation.h"

namespace vslsph {
namespace {

constexpr double kRho0 = 1000;  // kg/m^D

constexpr const char* kWcsph = R"({"method": "wcsph", "speed_of_sound": 3})";

/// A cube (square) of `edge` m of r = 2.5 mm particles without gravity or
/// walls, under `solver` (default WCSPH, c = 3 m/s), the CSF surface tension
/// `sigma` (N/m, 2D: N) and the standard viscosity `nu` (m^2/s).
std::string drop_scene(int dim, double edge, double sigma, double nu, const std::string& solver = kWcsph) {
  const bool d2 = dim == 2;
  const std::string e = std::to_string(edge);
  return R"({"dimension": )" + std::to_string(dim) + R"(, "particle_radius": 0.0025, "gravity": )" +
         (d2 ? "[0, 0]" : "[0, 0, 0]") + R"(, "domain": {"min": )" + (d2 ? "[-1, -1]" : "[-1, -1, -1]") +
         R"(, "max": )" + (d2 ? "[1, 1]" : "[1, 1, 1]") + R"(, "walls": false}, "fluid": [{"box": {"min": )" +
         (d2 ? "[0, 0]" : "[0, 0, 0]") + R"(, "max": )" + (d2 ? "[" + e + ", " + e + "]" : "[" + e + ", " + e + ", " + e + "]") +
         R"(}}], "time": {"end": 100, "fps": 20, "dt_max": 0.001}, "solver": )" + solver +
         R"(, "effects": {"surface_tension": {"model": "csf", "sigma": )" + std::to_string(sigma) +
         R"(}, "viscosity": {"nu": )" + std::to_string(nu) + "}}}";
}

template <int D>
Vec<D> centre(const World<D>& w) {
  Vec<D> c = Vec<D>::Zero();
  for (const Vec<D>& x : w.fluid.x) c += x;
  return c / double(w.fluid.size());
}

/// The radius of the disc (ball) of the fluid's rest area (volume), m.
template <int D>
double drop_radius(const World<D>& w) {
  const double volume = double(w.fluid.size()) * std::pow(w.spacing(), D);
  return D == 2 ? std::sqrt(volume / kPi) : std::cbrt(3 * volume / (4 * kPi));
}

/// Rayleigh's period of the n = 2 mode of an inviscid drop, s: omega^2 =
/// n (n^2 - 1) sigma / (rho R^3) in 2D, n (n - 1) (n + 2) sigma / (rho R^3) in 3D.
template <int D>
double rayleigh_period(double sigma, double radius) {
  return 2 * kPi / std::sqrt((D == 2 ? 6 : 8) * sigma / (kRho0 * std::pow(radius, 3)));
}

template <int D>
const SurfaceTensionCsf<D>& csf_of(const World<D>& w) {
  return dynamic_cast<const SurfaceTensionCsf<D>&>(*w.effects.at(0));
}

/// The scene's block cut to the inscribed disc (ball), as a simulation.
template <int D>
struct Drop {
  Scene scene;
  Simulation<D> sim;
  FrameAccumulator acc;
  Drop(double edge, double sigma, double nu, const std::string& solver = kWcsph)
      : scene(parse_scene(drop_scene(D, edge, sigma, nu, solver), "drop.json")), sim(scene) {
    World<D>& w = sim.world();
    std::vector<char> keep(w.fluid.size());
    for (std::size_t i = 0; i < keep.size(); ++i)
      keep[i] = (w.fluid.x[i] - Vec<D>::Constant(edge / 2)).norm() < edge / 2;
    w.fluid.compact(keep);
    ++w.storage_generation;
  }
  World<D>& world() { return sim.world(); }
  void advance_to(double t) { sim.advance_to(t, &acc); }
};

// The outer row of a straight lattice face: no curvature, and the force's
// area weight 2 (m / rho0) |g| sums to the face's length (a spacing per particle).
TEST(SurfaceTensionCsf, FlatFaceHasNoCurvatureAndUnitArea2D) {
  const Scene scene = parse_scene(drop_scene(2, 0.1, 2, 1e-3), "square.json");
  Simulation<2> sim(scene);
  FrameAccumulator acc;
  sim.advance_to(1e-4, &acc);
  const World<2>& w = sim.world();
  const SurfaceTensionCsf<2>& csf = csf_of(w);
  int row = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Vec<2> x = w.fluid.x[i];
    if (std::abs(x[0] - 0.05) > 0.02 || x[1] > 0.01) continue;  // the bottom face's middle, two rows
    if (!csf.on_surface(i)) {
      EXPECT_GT(x[1], 0.005) << "a particle of the outer row is not on the surface";
      continue;
    }
    ++row;
    EXPECT_LT(x[1], 0.005) << "a particle below the outer row is on the surface";
    EXPECT_NEAR(csf.curvature()[i], 0, 1e-6) << "at x " << x[0];
    EXPECT_NEAR(2 * w.fluid.mass[i] / w.rest_density * csf.colour_gradient()[i].norm(), w.spacing(), 0.02 * w.spacing())
        << "at x " << x[0];
  }
  EXPECT_EQ(row, 8);
}

// A disc of radius 10 spacings relaxed for 1 s: its surface particles'
// curvature is 1/R and its centre carries Laplace's pressure sigma / R.
TEST(SurfaceTensionCsf, DropAtRestHasCurvatureOneOverRAndLaplacesPressure2D) {
  const double sigma = 2;  // N
  Drop<2> drop(0.1, sigma, 1e-3);
  drop.advance_to(1.0);
  const World<2>& w = drop.world();
  const SurfaceTensionCsf<2>& csf = csf_of(w);
  const double radius = drop_radius(w);
  const Vec<2> c = centre(w);
  double kappa = 0, pressure = 0, farthest = 0;
  int surface = 0, inside = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const double r = (w.fluid.x[i] - c).norm();
    farthest = std::max(farthest, r);
    if (r < radius / 2) {
      pressure += w.fluid.p[i];
      ++inside;
    }
    if (!csf.on_surface(i)) continue;
    kappa += csf.curvature()[i];
    ++surface;
  }
  kappa /= surface;
  pressure /= inside;
  std::printf("R %.4f m: %d surface particles, mean kappa R %.3f, p within R/2 %.2f N/m (sigma / R %.2f)\n", radius,
              surface, kappa * radius, pressure, sigma / radius);
  EXPECT_NEAR(kappa * radius, 1, 0.05);
  EXPECT_NEAR(pressure / (sigma / radius), 1, 0.25);
  EXPECT_LT(farthest, radius) << "a particle left the drop";
}

/// A drop cut from a block of `edge` m, relaxed for 0.5 s, squeezed by
/// v += A (x, -y, 0) to about 3 % of R, then sampled 200 times in 5 Rayleigh
/// periods: the period from the sign changes of sum (x^2 - y^2) / N (s; 0 if
/// under 3 were seen), the largest and last-quarter mean anisotropy (m^2).
struct Oscillation {
  double radius = 0, rayleigh = 0, period = 0, peak = 0, late = 0, farthest = 0;
};

template <int D>
Oscillation oscillate(double edge, double sigma, double nu, const std::string& solver) {
  Drop<D> drop(edge, sigma, nu, solver);
  World<D>& w = drop.world();
  Oscillation o;
  o.radius = drop_radius(w);
  o.rayleigh = rayleigh_period<D>(sigma, o.radius);
  drop.advance_to(0.5);
  auto anisotropy = [&] {
    const Vec<D> c = centre(w);
    double q = 0;
    for (const Vec<D>& x : w.fluid.x) q += (x - c)[0] * (x - c)[0] - (x - c)[1] * (x - c)[1];
    return q / double(w.fluid.size());
  };
  const double strain = 0.03 * 2 * kPi / o.rayleigh;  // 1/s: deforms by about strain / omega
  const Vec<D> c = centre(w);
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    Vec<D> r = w.fluid.x[i] - c;
    r[1] = -r[1];
    if (D == 3) r[2] = 0;
    w.fluid.v[i] += strain * r;
  }
  const double t0 = w.time_s, sample = o.rayleigh / 40;
  std::vector<double> changes;
  double last = anisotropy();
  for (int k = 1; k <= 200; ++k) {
    drop.advance_to(t0 + k * sample);
    const double now = anisotropy();
    o.peak = std::max(o.peak, std::abs(now));
    if (k > 150) o.late += std::abs(now) / 50;
    if ((last < 0) != (now < 0)) changes.push_back(t0 + (k - 1 + last / (last - now)) * sample);
    last = now;
  }
  if (changes.size() >= 3) o.period = 2 * (changes.back() - changes.front()) / double(changes.size() - 1);
  const Vec<D> end = centre(w);
  for (const Vec<D>& x : w.fluid.x) o.farthest = std::max(o.farthest, (x - end).norm());
  std::printf("%s: %dD drop R %.4f m (%zu particles): period %.4f s, Rayleigh %.4f s, ratio %.3f; anisotropy peak %.3g, "
              "last quarter %.3g m^2; farthest particle %.3f R\n",
              solver.c_str(), D, o.radius, w.fluid.size(), o.period, o.rayleigh, o.period / o.rayleigh, o.peak, o.late,
              o.farthest / o.radius);
  return o;
}

/// `decay`: the largest last-quarter anisotropy allowed, as a fraction of the peak.
template <int D>
void expect_rayleigh(double big_edge, double small_edge, double sigma, const std::string& solver = kWcsph,
                     double decay = 0.15) {
  const Oscillation big = oscillate<D>(big_edge, sigma, 1e-3, solver),
                    small = oscillate<D>(small_edge, sigma, 1e-3, solver);
  for (const Oscillation& o : {big, small}) {
    ASSERT_GT(o.period, 0) << solver << ", R " << o.radius << " m: no oscillation seen";
    EXPECT_NEAR(o.period / o.rayleigh, 1, 0.2) << solver << ", R " << o.radius << " m";
    EXPECT_LT(o.late, decay * o.peak) << solver << ", R " << o.radius << " m: the oscillation did not decay";
    EXPECT_LT(o.farthest, 1.2 * o.radius) << "R " << o.radius << " m: a particle left the drop";
  }
  // Rayleigh's law: T ~ R^1.5.
  const double ratio = big.period / small.period, expected = std::pow(big.radius / small.radius, 1.5);
  std::printf("period ratio %.3f, Rayleigh's (R1 / R2)^1.5 %.3f\n", ratio, expected);
  EXPECT_NEAR(ratio / expected, 1, 0.1) << solver;
}

// Disc radii 10 and 6 spacings (316 and 112 particles), sigma 2 N, nu 1e-3 m^2/s.
TEST(SurfaceTensionCsf, DropletOscillatesAtRayleighsPeriod2D) { expect_rayleigh<2>(0.1, 0.06, 2); }

// The same drops under the four other solvers (measured 2026-12-25: periods 0.94-1.03 of Rayleigh's, VSLSPH
// with its variable h). The decay bound is the WCSPH test's 0.15 for all but DFSPH, whose bigger drop keeps
// 0.159 of its peak in the last quarter (less damping than WCSPH's 0.074): 0.3 there, still a decaying ring.
TEST(SurfaceTensionCsf, DropletOscillatesAtRayleighsPeriodUnderEverySolver2D) {
  expect_rayleigh<2>(0.1, 0.06, 2, R"({"method": "vslsph", "speed_of_sound": 3})");
  expect_rayleigh<2>(0.1, 0.06, 2, R"({"method": "dfsph"})", 0.3);
  expect_rayleigh<2>(0.1, 0.06, 2, R"({"method": "iisph"})");
  expect_rayleigh<2>(0.1, 0.06, 2, R"({"method": "pcisph"})");
}

// Ball radii 9 and 7 spacings (3112 and 1472 particles); one of 5 spacings
// (552) oscillated at 2.5 times Rayleigh's period: too few particles.
TEST(SurfaceTensionCsf, DropletOscillatesAtRayleighsPeriod3D) { expect_rayleigh<3>(0.09, 0.07, 2); }

/// Mean squared distance from the centre of mass over that of the disc (ball)
/// of the fluid's rest area (volume): 1 for a disc (ball), pi / 3 for a square.
template <int D>
double gyration_ratio(const World<D>& w) {
  const Vec<D> c = centre(w);
  double r2 = 0;
  for (const Vec<D>& x : w.fluid.x) r2 += (x - c).squaredNorm();
  r2 /= double(w.fluid.size());
  const double radius = drop_radius(w);
  return r2 / ((D == 2 ? 0.5 : 0.6) * radius * radius);
}

// A square (cube) of fluid relaxes toward a disc (ball): the gyration ratio
// falls from pi / 3 (1.072 for 10^3 particle centres) below 1 (the outer
// particles' centres sit inside the rest radius) without rising by more than
// 0.005 between samples, and no particle leaves. At nu 1e-3 m^2/s (Ohnesorge
// about 0.1): below it the corners' rebound jets shed particles
// (docs/scene-format.md).
template <int D>
void expect_block_rounds(double edge, double end_s) {
  const Scene scene = parse_scene(drop_scene(D, edge, 2, 1e-3), "block.json");
  Simulation<D> sim(scene);
  FrameAccumulator acc;
  std::vector<double> m{gyration_ratio(sim.world())};
  std::string trace = std::to_string(m.back());
  for (int k = 1; k <= 10; ++k) {
    sim.advance_to(end_s * k / 10, &acc);
    m.push_back(gyration_ratio(sim.world()));
    trace += " " + std::to_string(m.back());
    EXPECT_LE(m[k], m[k - 1] + 0.005) << "rose at sample " << k << ": " << trace;
  }
  std::printf("%dD gyration ratio: %s\n", D, trace.c_str());
  EXPECT_LT(m.back(), 1.0) << trace;
  const World<D>& w = sim.world();
  const Vec<D> c = centre(w);
  for (const Vec<D>& x : w.fluid.x) ASSERT_LT((x - c).norm(), 1.2 * drop_radius(w)) << "a particle left the drop";
}

// 20^2 particles (0.1 m) for 1 s; 10^3 (0.05 m) for 0.5 s.
TEST(SurfaceTensionCsf, SquareRelaxesTowardDisc2D) { expect_block_rounds<2>(0.1, 1.0); }
TEST(SurfaceTensionCsf, CubeRelaxesTowardSphere3D) { expect_block_rounds<3>(0.05, 0.5); }

// A pool at rest between walls (0.3 m wide, 0.1 m deep, r = 5 mm) under each
// kind of solver: only its top rows are surface. Under WCSPH the bottom row
// sits nearer the floor than a spacing, and the wall's share of the colour
// gradient then overshoots the fluid's deficit; counted as surface, that row
// got curvatures to -92 1/m at the corners (a review's probe, 2026-12-25).
TEST(SurfaceTensionCsf, WallsMakeNoSurface2D) {
  for (const char* solver : {R"({"method": "wcsph", "speed_of_sound": 10})", R"({"method": "dfsph"})",
                             R"({"method": "vslsph"})"}) {
    const Scene scene = parse_scene(R"({"dimension": 2, "particle_radius": 0.005, "gravity": [0, -9.81],
      "domain": {"min": [0, 0], "max": [0.3, 0.3]}, "fluid": [{"box": {"min": [0, 0], "max": [0.3, 0.1]}}],
      "time": {"end": 1, "fps": 50, "dt_max": 0.001}, "solver": )" + std::string(solver) +
                                        R"(, "effects": {"surface_tension": {"model": "csf", "sigma": 0.0728},
      "viscosity": {"nu": 1e-3}}})",
                                    "pool.json");
    Simulation<2> sim(scene);
    FrameAccumulator acc;
    sim.advance_to(0.3, &acc);
    const World<2>& w = sim.world();
    const SurfaceTensionCsf<2>& csf = csf_of(w);
    int top = 0;
    for (std::size_t i = 0; i < w.fluid.size(); ++i) {
      ASSERT_TRUE(std::isfinite(csf.curvature()[i]) && w.fluid.a[i].allFinite()) << solver;
      if (!csf.on_surface(i)) continue;
      EXPECT_GT(w.fluid.x[i][1], 0.08) << solver << ": a particle at " << w.fluid.x[i].transpose() << " is surface";
      ++top;
    }
    EXPECT_GE(top, 25) << solver << ": the pool's top row is not surface";
  }
}

}  // namespace
}  // namespace vslsph
