// Surface tension (Akinci et al. 2013): pair forces cancel with variable h,
// and a square (cube) of fluid without gravity relaxes toward a disc (sphere):
// its perimeter (surface area) falls toward that of the disc (sphere) of the
// same area (volume).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/effects/surface_tension_akinci2013.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "sim/sph_ops.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

TEST(SurfaceTensionAkinci2013, KernelsMatchThePaper) {
  const Real h = 0.04;
  // Eq. 2: C peaks at r = h/2 with value 32/(pi h^9) h^6/64 and is negative near 0.
  EXPECT_NEAR(akinci_cohesion_kernel<3>(h / 2, h), 32 / (kPi * std::pow(h, 9)) * std::pow(h, 6) / 64, 1e-9);
  EXPECT_LT(akinci_cohesion_kernel<3>(0.05 * h, h), 0);
  EXPECT_EQ(akinci_cohesion_kernel<3>(h, h), 0);
  // Eq. 8: A vanishes outside (h/2, h) and peaks at r = 3h/4.
  EXPECT_EQ(akinci_adhesion_kernel<3>(0.4 * h, h), 0);
  EXPECT_GT(akinci_adhesion_kernel<3>(0.75 * h, h), akinci_adhesion_kernel<3>(0.6 * h, h));
  // 2D constants: the integral over the disc equals the 3D one over the ball.
  for (auto kernel : {+[](Real r, Real hh, int d) { return d == 2 ? akinci_cohesion_kernel<2>(r, hh)
                                                                     : akinci_cohesion_kernel<3>(r, hh); },
                      +[](Real r, Real hh, int d) { return d == 2 ? akinci_adhesion_kernel<2>(r, hh)
                                                                     : akinci_adhesion_kernel<3>(r, hh); }}) {
    double i2 = 0, i3 = 0;
    const int steps = 200000;
    for (int k = 0; k < steps; ++k) {
      const double r = (k + 0.5) / steps * h;
      i2 += kernel(r, h, 2) * 2 * kPi * r * h / steps;
      i3 += kernel(r, h, 3) * 4 * kPi * r * r * h / steps;
    }
    EXPECT_NEAR(i2, i3, 1e-4 * std::abs(i3)) << "2D and 3D integrals differ";
  }
}

// Random cloud with random h near a wall-free origin: the fluid-fluid forces
// of the effect sum to zero (equal and opposite pairs).
template <int D>
void check_pair_forces_cancel() {
  World<D> w = test::random_cloud<D>(D == 2 ? 300 : 600, D == 2 ? 0.25 : 0.15, 0.01, 0.8, 1.4);
  for (std::size_t i = 0; i < w.fluid.size(); i += 3) w.fluid.mass[i] *= 1.5;  // unequal masses too
  update_neighbors(w);
  compute_density(w);
  std::fill(w.fluid.a.begin(), w.fluid.a.end(), Vec<D>::Zero());
  SurfaceTensionAkinci2013<D>(0.5, 0).add_acceleration(w);
  test::expect_zero_net_force(w);
}
TEST(SurfaceTensionAkinci2013, PairForcesCancel2D) { check_pair_forces_cancel<2>(); }
TEST(SurfaceTensionAkinci2013, PairForcesCancel3D) { check_pair_forces_cancel<3>(); }

/// Mean squared distance from the centre of mass, divided by that of the
/// disc (sphere) of the fluid's rest area (volume) N (2 r)^D: 1 for a disc
/// (sphere) at rest density, pi / 3 = 1.047 for a square, 1.083 for a cube.
template <int D>
double gyration_ratio(const World<D>& w) {
  Vec<D> c = Vec<D>::Zero();
  for (const Vec<D>& x : w.fluid.x) c += x;
  c /= double(w.fluid.size());
  double r2 = 0;
  for (const Vec<D>& x : w.fluid.x) r2 += (x - c).squaredNorm();
  r2 /= double(w.fluid.size());
  const double volume = double(w.fluid.size()) * std::pow(w.spacing(), D);
  const double radius = D == 2 ? std::sqrt(volume / kPi) : std::cbrt(3 * volume / (4 * kPi));
  return r2 / ((D == 2 ? 0.5 : 0.6) * radius * radius);
}

/// Isoperimetric quotient P^2 / (4 pi A) of the convex hull of the particle
/// centres (2D): 4 / pi for a square, 1 for a disc.
double hull_quotient(const VecArray<2>& x) {
  std::vector<Vec<2>> p(x.begin(), x.end());
  std::sort(p.begin(), p.end(), [](const Vec<2>& a, const Vec<2>& b) { return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]); });
  auto cross = [](const Vec<2>& o, const Vec<2>& a, const Vec<2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<Vec<2>> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i - 1]) <= 0) --k;
    hull[k++] = p[i - 1];
  }
  hull.resize(k - 1);
  double perimeter = 0, area = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec<2>& a = hull[i];
    const Vec<2>& b = hull[(i + 1) % hull.size()];
    perimeter += (b - a).norm();
    area += 0.5 * (a[0] * b[1] - a[1] * b[0]);
  }
  return perimeter * perimeter / (4 * kPi * area);
}

std::string blob_scene(int dim, double edge, double r, double gamma, double end_s, const std::string& solver) {
  const std::string lo = dim == 2 ? "[-1, -1]" : "[-1, -1, -1]", hi = dim == 2 ? "[1, 1]" : "[1, 1, 1]";
  const std::string e = std::to_string(edge);
  const std::string box_hi = dim == 2 ? "[" + e + ", " + e + "]" : "[" + e + ", " + e + ", " + e + "]";
  return R"({"dimension": )" + std::to_string(dim) + R"(, "particle_radius": )" + std::to_string(r) +
         R"(, "gravity": )" + (dim == 2 ? "[0, 0]" : "[0, 0, 0]") + R"(, "domain": {"min": )" + lo +
         R"(, "max": )" + hi + R"(, "walls": false}, "fluid": [{"box": {"min": )" +
         (dim == 2 ? "[0, 0]" : "[0, 0, 0]") + R"(, "max": )" + box_hi + R"(}}], "time": {"end": )" +
         std::to_string(end_s) + R"(, "fps": 20, "dt_max": 0.001}, "solver": )" + solver +
         R"(, "effects": {"surface_tension": {"gamma": )" + std::to_string(gamma) +
         R"(}, "viscosity": {"nu": 2e-4}}})";
}

/// The measure (gyration_ratio, or the hull quotient in 2D with `hull`) at
/// t = 0 and after each of `samples` equal parts of the scene's duration.
template <int D>
std::vector<double> relax(const Scene& scene, int samples, bool hull) {
  Simulation<D> sim(scene);
  auto measure = [&] {
    if constexpr (D == 2)
      if (hull) return hull_quotient(sim.world().fluid.x);
    return gyration_ratio(sim.world());
  };
  std::vector<double> out{measure()};
  FrameAccumulator acc;
  for (int k = 1; k <= samples; ++k) {
    sim.advance_to(scene.time.end_s * k / samples, &acc);
    out.push_back(measure());
  }
  return out;
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += std::to_string(x) + " ";
  return s;
}

/// The measure falls from `initial` toward the round shape's value: each
/// sample at most `noise` above the one before, the last below `final_max`.
void expect_relaxes(const std::vector<double>& m, double initial, double final_max, double noise,
                    const std::string& what) {
  ASSERT_GE(m.size(), 3u);
  EXPECT_NEAR(m.front(), initial, 0.01) << what << ": " << join(m);
  for (std::size_t k = 1; k < m.size(); ++k)
    EXPECT_LE(m[k], m[k - 1] + noise) << what << " rose at sample " << k << ": " << join(m);
  EXPECT_LT(m.back(), final_max) << what << ": " << join(m);
  std::printf("%s: %s\n", what.c_str(), join(m).c_str());
}

// 20 x 20 particles (0.1 m, r = 2.5 mm) for 1 s under DFSPH with nu = 2e-4 m^2/s.
TEST(SurfaceTensionAkinci2013, SquareRelaxesTowardDisc2D) {
  const Scene scene = parse_scene(blob_scene(2, 0.1, 0.0025, 0.5, 1.0, R"({"method": "dfsph"})"), "square.json");
  // Hull quotient P^2 / (4 pi A): 4/pi for the square, 1 for a disc (a disc of
  // 400 particle centres measures about 1.03: its hull is a polygon).
  expect_relaxes(relax<2>(scene, 10, true), 4 / kPi, 1.05, 0.01, "2D hull quotient");
  expect_relaxes(relax<2>(scene, 10, false), kPi / 3, 1.01, 0.005, "2D gyration ratio");
}

// 10^3 particles (0.05 m, r = 2.5 mm) for 0.5 s.
TEST(SurfaceTensionAkinci2013, CubeRelaxesTowardSphere3D) {
  const Scene scene = parse_scene(blob_scene(3, 0.05, 0.0025, 0.5, 0.5, R"({"method": "dfsph"})"), "cube.json");
  // A cube of 10^3 particle centres: 1.072 (1.083 for the solid cube less the half-spacing rim).
  expect_relaxes(relax<3>(scene, 10, false), 1.072, 1.01, 0.005, "3D gyration ratio");
}

// Rayleigh's n = 2 mode of a 2D drop: omega^2 = n (n^2 - 1) sigma / (rho R^3). gamma is not sigma (the
// header), so sigma is measured by Laplace's law on two drops at rest: the mean WCSPH pressure within R/2 of
// the centre is p_in = p_bulk + sigma / R (2D), where p_bulk balances the cohesion's attraction inside the
// bulk, so sigma = (p_1 - p_2) / (1 / R_1 - 1 / R_2). Each drop (a square relaxed to a disc) is then
// squeezed by v += A (x, -y) and its period, from the sign changes of Ixx - Iyy, is compared with Rayleigh's.
struct Drop {
  double radius = 0, p_in = 0, rho_in = 0;  // m, Pa (2D: N/m), kg/m^2
  double period = 0;                        // s, measured; 0 if under 3 sign changes were seen
  double p_cut = 0;        // Pa (2D: N/m): mechanical pressure across the centre, time-averaged (with `cut`)
  double p_cut_parts[3] = {0, 0, 0};  // its WCSPH pressure, surface tension and viscosity parts
  double peak_q = 0;       // m^2: largest change of the anisotropy Ixx - Iyy per particle after the squeeze
  double final_q = 0;      // m^2: the change's mean over the last quarter of the sampled window
  double force_check = 0;  // max |sum_j f_ij - m_i a_i| / max |f_ij| of the pair forces p_cut sums
};

/// The mechanical pressure of a WCSPH drop under the scene's Akinci surface tension (gamma) and standard
/// viscosity (nu) at rest: the normal force that the pairs whose segment crosses one of the two diametral
/// cuts through `c` within R/2 of it transmit, per length (Pa, 2D: N/m; positive when it pushes the halves
/// apart). Laplace's law for a liquid drop says p = sigma / R here. Called at the end of a step of size dt
/// (a step observer), it takes the positions and velocities the step's forces were computed at back from
/// symplectic Euler (x - v dt, v - a dt), so that the step's pressures, densities, lists and kernel factors
/// belong to them. parts[0..2] get the WCSPH pressure, surface tension and viscosity shares of p. *check
/// gets how far the pair forces summed over each particle's neighbours are from m_i a_i of the step,
/// relative to the largest pair force: the decomposition must be the solver's for p to mean anything.
double cut_pressure(const World<2>& after, double dt, double radius, double gamma, double nu, double* parts,
                    double* check) {
  World<2> w;  // the fields the forces read, at the step's start
  w.rest_density = after.rest_density;
  w.fluid = after.fluid;
  w.fluid_neighbors = after.fluid_neighbors;
  w.fluid_grad_factor = after.fluid_grad_factor;
  w.fluid_factors_derived = after.fluid_factors_derived;
  w.fluid_own_factor = after.fluid_own_factor;
  w.fluid_other_factor = after.fluid_other_factor;
  FluidParticles<2>& f = w.fluid;
  Vec<2> c = Vec<2>::Zero();
  for (std::size_t i = 0; i < f.size(); ++i) {
    f.x[i] -= f.v[i] * dt;
    f.v[i] -= f.a[i] * dt;
    c += f.x[i];
  }
  c /= double(f.size());
  VecArray<2> normal;
  compute_akinci_normals(w, &normal);
  const FluidGradFactors factor = fluid_grad_factors(w);
  const double eps = 0.01 * w.spacing() * w.spacing();
  // The pair force on i from j = index[e], by part: WCSPH pressure, surface tension, viscosity.
  auto pair_force = [&](std::size_t i, Index e, Vec<2>* part) {
    const Index j = w.fluid_neighbors.index[e];
    const Vec<2> xij = f.x[i] - f.x[j];
    const double r = xij.norm();
    const double dpi = f.p[i] / (f.rho[i] * f.rho[i]), dpj = f.p[j] / (f.rho[j] * f.rho[j]);
    part[0] = -f.mass[i] * f.mass[j] * (dpi + dpj) * factor[e] * xij;
    const double k_ij = 2 * w.rest_density / (f.rho[i] + f.rho[j]);
    part[1] = gamma * k_ij *
              (-0.5 * (f.mass[i] + f.mass[j]) * (normal[i] - normal[j]) -
               f.mass[i] * f.mass[j] * akinci_cohesion_kernel<2>(r, f.h[i]) / r * xij);
    const double rho_ij = 0.5 * (f.rho[i] + f.rho[j]);
    part[2] = (2 * 4 * nu * f.mass[i] * f.mass[j] * (f.v[i] - f.v[j]).dot(xij) * factor[e] /
               (rho_ij * (xij.squaredNorm() + eps))) * xij;
  };
  double worst = 0, largest = 0, push[3] = {0, 0, 0};
  for (std::size_t i = 0; i < f.size(); ++i) {
    Vec<2> sum = Vec<2>::Zero();
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      Vec<2> part[3];
      pair_force(i, e, part);
      const Vec<2> fij = part[0] + part[1] + part[2];
      sum += fij;
      largest = std::max(largest, fij.norm());
      const Vec<2> xj = f.x[w.fluid_neighbors.index[e]];
      for (int axis = 0; axis < 2; ++axis) {
        if (f.x[i][axis] <= c[axis] || xj[axis] > c[axis]) continue;  // i beyond the cut, j before it
        const double t = (f.x[i][axis] - c[axis]) / (f.x[i][axis] - xj[axis]);
        if (std::abs((f.x[i] + t * (xj - f.x[i]))[1 - axis] - c[1 - axis]) > 0.5 * radius) continue;
        for (int k = 0; k < 3; ++k) push[k] += part[k][axis];
      }
    }
    worst = std::max(worst, (sum - f.mass[i] * f.a[i]).norm());
  }
  *check = worst / largest;
  for (int k = 0; k < 3; ++k) parts[k] = push[k] / (2 * radius);  // two cuts, each R long
  return parts[0] + parts[1] + parts[2];
}

/// A 2D drop relaxed from a square of `edge` m (r = 2.5 mm) for 1.5 s, squeezed by v += A (x, -y) with A
/// chosen so that the deformation is about `amplitude` (relative), then sampled 200 times at
/// expected_period / 40. With `cut`, the mechanical pressure (cut_pressure) is averaged over 0.8 s first.
Drop oscillate_drop(double edge, double expected_period, double speed_of_sound = 3, double amplitude = 0.03,
                    bool cut = false) {
  const Scene scene = parse_scene(blob_scene(2, edge, 0.0025, 0.5, 4.0,
                                             R"({"method": "wcsph", "speed_of_sound": )" +
                                                 std::to_string(speed_of_sound) + "}"),
                                  "drop.json");
  Simulation<2> sim(scene);
  World<2>& w = sim.world();
  FrameAccumulator acc;
  sim.advance_to(1.5, &acc);
  auto centre = [&] {
    Vec<2> c = Vec<2>::Zero();
    for (const Vec<2>& x : w.fluid.x) c += x;
    return Vec<2>(c / double(w.fluid.size()));
  };
  const double n = double(w.fluid.size());
  Drop d;
  d.radius = std::sqrt(n * w.spacing() * w.spacing() / kPi);
  const Vec<2> c = centre();
  int inside = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i)
    if ((w.fluid.x[i] - c).norm() < 0.5 * d.radius) {
      d.p_in += w.fluid.p[i];
      d.rho_in += w.fluid.rho[i];
      ++inside;
    }
  if (inside == 0) return d;
  d.p_in /= inside;
  d.rho_in /= inside;
  if (cut) {
    // At the first step of each of 40 intervals of 0.02 s.
    const double t_relaxed = w.time_s;
    const int samples = 40;
    bool sample_next = false;
    sim.set_step_observer([&](const World<2>& world, Real dt) {
      if (!sample_next) return;
      sample_next = false;
      double check = 0, parts[3];
      d.p_cut += cut_pressure(world, dt, d.radius, 0.5, 2e-4, parts, &check) / samples;
      for (int p = 0; p < 3; ++p) d.p_cut_parts[p] += parts[p] / samples;
      d.force_check = std::max(d.force_check, check);
    });
    for (int k = 1; k <= samples; ++k) {
      sample_next = true;
      sim.advance_to(t_relaxed + 0.02 * k, &acc);
    }
    sim.set_step_observer(nullptr);
  }
  auto anisotropy = [&] {
    const Vec<2> cc = centre();
    double q = 0;
    for (const Vec<2>& x : w.fluid.x) q += (x - cc)[0] * (x - cc)[0] - (x - cc)[1] * (x - cc)[1];
    return q / n;
  };
  // A strain rate A deforms the drop by about A / omega (relative).
  const double strain = amplitude * 2 * kPi / expected_period;
  const Vec<2> squeeze_centre = centre();
  const double q_at_rest = anisotropy();
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    const Vec<2> r = w.fluid.x[i] - squeeze_centre;
    w.fluid.v[i] += strain * Vec<2>(r[0], -r[1]);
  }
  const double t0 = w.time_s, sample = expected_period / 40;
  const int samples = cut ? 200 : 0;  // the diagnostic samples the whole window
  std::vector<double> changes;
  double last = anisotropy();
  for (int k = 1; k <= 200 && (k <= samples || changes.size() < 4); ++k) {
    sim.advance_to(t0 + k * sample, &acc);
    const double now = anisotropy();
    d.peak_q = std::max(d.peak_q, std::abs(now - q_at_rest));
    if (k > 150) d.final_q += (now - q_at_rest) / 50;
    if (std::getenv("VSLSPH_PRINT_DROP")) std::printf("t %.4f q %.4g\n", t0 + k * sample, now);
    if ((last < 0) != (now < 0)) changes.push_back(t0 + (k - 1 + last / (last - now)) * sample);
    last = now;
  }
  if (changes.size() >= 3) d.period = 2 * (changes.back() - changes.front()) / double(changes.size() - 1);
  return d;
}

// Why the test below fails: a diagnostic, not a check (it prints; docs/scene-format.md quotes it). For
// drops of 8^2 to 32^2 particles it prints the period of a 3 % squeeze, the surface tension sigma_T that
// Rayleigh's law would need for it, the time-averaged mechanical pressure p_cut across the centre (a
// liquid's is Laplace's sigma / R) with its parts and the mean WCSPH pressure within R/2 (p_eos_in), and how
// much of a 10 % squeeze's anisotropy is left over the last quarter of the window of 5 guessed periods (a
// liquid returns to round: 0). The drops are squeezed at 2.3 s (1.5 s of relaxing, 0.8 s of pressure
// averaging), and the period counts every sign change of the anisotropy in the window, so the figures differ
// from the test below's. Run with --gtest_also_run_disabled_tests --gtest_filter='*Elastic*'.
TEST(SurfaceTensionAkinci2013, DISABLED_DropIsElasticNotCapillary2D) {
  std::printf("%6s %8s %8s %9s %9s %10s %8s %8s %8s %8s %8s %10s %8s\n", "edge", "R (m)", "T (s)", "T/R^1.5",
              "sigma_T", "sigma_T/R", "p_cut", "p_wcsph", "p_tens", "p_visc", "p_eos_in", "left/peak", "check");
  for (double edge : {0.04, 0.06, 0.08, 0.1, 0.16}) {
    const double guess = 0.5 * std::pow(edge / 0.1, 1.5);
    const Drop small = oscillate_drop(edge, guess, 3, 0.03, true), large = oscillate_drop(edge, guess, 3, 0.1, true);
    const double sigma_t = small.period > 0 ? 4 * kPi * kPi * 1000 * std::pow(small.radius, 3) / (6 * small.period * small.period) : 0;
    std::printf("%6.3f %8.4f %8.4f %9.2f %9.3f %10.2f %8.2f %8.1f %8.1f %8.2f %8.1f %10.2f %8.4f\n", edge,
                small.radius, small.period, small.period / std::pow(small.radius, 1.5), sigma_t,
                sigma_t / small.radius, small.p_cut, small.p_cut_parts[0], small.p_cut_parts[1],
                small.p_cut_parts[2], small.p_in, large.final_q / large.peak_q,
                std::max(small.force_check, large.force_check));
    EXPECT_LT(std::max(small.force_check, large.force_check), 0.01) << "the cut's pair forces are not the solver's";
  }
}

// Fails (docs/scene-format.md): the drops oscillate, but their periods scale about as R^1.06 here (R^0.85
// over 12^2-20^2 in the diagnostic above), not Rayleigh's R^1.5, and the diagnostic above shows why: under this model a drop is not a capillary liquid
// (its centre carries far less than Laplace's pressure, and a squeeze leaves a lasting set). Kept disabled
// as the record of that: the model without bulk cohesion, "model": "csf", passes the same check
// (tests/effects/surface_tension_csf_test.cpp). Run with
// --gtest_also_run_disabled_tests --gtest_filter='SurfaceTensionAkinci2013.*Rayleigh*'.
TEST(SurfaceTensionAkinci2013, DISABLED_DropletOscillatesAtRayleighsPeriod2D) {
  const double c = std::getenv("VSLSPH_DROP_C") ? std::atof(std::getenv("VSLSPH_DROP_C")) : 3.0;  // m/s
  // 20 x 20 and 12 x 12 particles; 0.5 s is a first guess of the period, for the sampling only.
  const Drop big = oscillate_drop(0.1, 0.5, c), small = oscillate_drop(0.06, 0.5 * std::pow(0.6, 1.5), c);
  const double sigma = (big.p_in - small.p_in) / (1 / big.radius - 1 / small.radius);
  ASSERT_GT(sigma, 0) << "the smaller drop's pressure is not higher: p " << big.p_in << ", " << small.p_in;
  for (const Drop& d : {big, small}) {
    const double rayleigh = 2 * kPi / std::sqrt(6 * sigma / (1000 * std::pow(d.radius, 3)));
    std::printf("drop R %.4f m: p_in %.4g N/m, rho_in %.4f rho0, period %.4f s, Rayleigh %.4f s (sigma %.4g N)\n",
                d.radius, d.p_in, d.rho_in / 1000, d.period, rayleigh, sigma);
    ASSERT_GT(d.period, 0) << "R " << d.radius << " m: no oscillation seen";
    EXPECT_NEAR(d.period / rayleigh, 1, 0.2) << "R " << d.radius << " m: measured " << d.period << " s, Rayleigh "
                                             << rayleigh << " s";
  }
  const double scaling = big.period / small.period, expected = std::pow(big.radius / small.radius, 1.5);
  std::printf("period ratio %.3f, Rayleigh's (R1 / R2)^1.5 %.3f\n", scaling, expected);
  EXPECT_NEAR(scaling / expected, 1, 0.2);
}

}  // namespace
}  // namespace vslsph
