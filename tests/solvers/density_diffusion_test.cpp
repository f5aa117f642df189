// Density diffusion (sim/density_diffusion.h): the pair terms are exactly
// antisymmetric, so the volume-weighted sum sum_i V_i D_i vanishes to round-off
// (mass, the volume integral of density, is conserved) also with variable h;
// particle masses never change in a run; and diffusion lowers the density
// variance of a sloshing tank against the same continuity density without it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/density_diffusion.h"
#include "tests/solvers/solver_test_util.h"

namespace vslsph {
namespace {

TEST(DensityDiffusion, VolumeWeightedSumVanishesWithVariableH) {
  for (auto model : {DensityDiffusion::Model::kMolteni, DensityDiffusion::Model::kFourtakas}) {
    World<2> w = test::random_cloud<2>(400, 0.3, 0.01, 1.0, 1.5);
    w.gravity = Vec<2>(0.3, -9.81);
    update_neighbors(w);
    compute_density(w);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(990, 1010);
    for (Real& rho : w.fluid.rho) rho = u(rng);
    std::vector<Real> rate(w.fluid.size(), 0);
    add_density_diffusion(w, DensityDiffusion{model, 0.1}, 25, &rate);
    double sum = 0, magnitude = 0;
    for (std::size_t i = 0; i < rate.size(); ++i) {
      const double v = w.fluid.mass[i] / w.fluid.rho[i];
      sum += v * rate[i];
      magnitude += std::abs(v * rate[i]);
    }
    ASSERT_GT(magnitude, 0) << "no diffusion at all: the test would test nothing";
    EXPECT_LT(std::abs(sum), 1e-12 * magnitude) << "sum V_i D_i = " << sum << " of sum |V_i D_i| = " << magnitude;
  }
}

TEST(DensityDiffusion, FourtakasLeavesHydrostaticDensityAlone) {
  // rho_i = rho0 (1 + g (H - y_i) / c^2), the linear-EOS hydrostatic profile: the
  // dynamic part is zero, so Fourtakas' term vanishes; Molteni's does not.
  World<2> w = test::random_cloud<2>(400, 0.3, 0.01, 1.0, 1.0);
  w.gravity = Vec<2>(0, -9.81);
  update_neighbors(w);
  compute_density(w);
  const Real c = 20;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) w.fluid.rho[i] = 1000 * (1 + 9.81 * (0.3 - w.fluid.x[i][1]) / (c * c));
  std::vector<Real> fourtakas(w.fluid.size(), 0), molteni(w.fluid.size(), 0);
  add_density_diffusion(w, DensityDiffusion{DensityDiffusion::Model::kFourtakas, 0.1}, c, &fourtakas);
  add_density_diffusion(w, DensityDiffusion{DensityDiffusion::Model::kMolteni, 0.1}, c, &molteni);
  double f = 0, m = 0;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    f = std::max(f, std::abs(fourtakas[i]));
    m = std::max(m, std::abs(molteni[i]));
  }
  EXPECT_GT(m, 1e-3) << "Molteni's term should act on the hydrostatic profile, kg/(m^2 s)";
  EXPECT_LT(f, 1e-9 * m) << "Fourtakas' term on a hydrostatic profile, kg/(m^2 s)";
}

struct SloshResult {
  double variance = 0;  // mean over frames of var_i(rho_i / rho0)
  double mass_change = 0;
};

// A 2D dam break into a 0.8 m tank, 1.2 s, sampled every 0.1 s after 0.3 s.
SloshResult slosh(const std::string& solver_json) {
  const std::string text = R"({"dimension": 2, "particle_radius": 0.01, "gravity": [0, -9.81],
      "domain": {"min": [0, 0], "max": [0.8, 0.5]},
      "fluid": [{"box": {"min": [0, 0], "max": [0.3, 0.3]}}],
      "time": {"end": 1.2, "fps": 10, "dt_max": 0.002}, "solver": )" + solver_json + R"(,
      "effects": {"viscosity": {"nu": 1e-3}}})";
  Simulation<2> sim(parse_scene(text, "slosh.json"));
  double mass0 = 0;
  for (Real m : sim.world().fluid.mass) mass0 += m;
  SloshResult r;
  int frames = 0;
  for (int k = 1; k <= 12; ++k) {
    FrameAccumulator acc;
    sim.advance_to(0.1 * k, &acc);
    if (k < 3) continue;
    const auto& rho = sim.world().fluid.rho;
    double s = 0, s2 = 0;
    for (Real x : rho) {
      s += x / 1000;
      s2 += (x / 1000) * (x / 1000);
    }
    const double n = double(rho.size());
    r.variance += s2 / n - (s / n) * (s / n);
    ++frames;
  }
  r.variance /= frames;
  double mass = 0;
  for (Real m : sim.world().fluid.mass) mass += m;
  r.mass_change = mass - mass0;
  EXPECT_EQ(sim.removed(), 0);
  return r;
}

TEST(DensityDiffusion, LowersDensityVarianceOfSloshingTank) {
  for (const char* method : {"wcsph", "vslsph"}) {
    // VSLSPH integrates the density only under its averaged-kernel forces.
    const std::string force = std::string(method) == "vslsph" ? R"(, "pressure_force": "symmetric")" : "";
    const std::string base = std::string(R"({"method": ")") + method + "\"" + force +
                             R"(, "boundary_pressure": "adami", "density": "continuity")";
    const SloshResult none = slosh(base + "}");
    const SloshResult molteni = slosh(base + R"(, "density_diffusion": {"model": "molteni"}})");
    const SloshResult fourtakas = slosh(base + R"(, "density_diffusion": {"model": "fourtakas"}})");
    std::printf("%s continuity: density variance none %.3e, molteni %.3e, fourtakas %.3e\n", method, none.variance,
                molteni.variance, fourtakas.variance);
    EXPECT_LT(molteni.variance, none.variance) << method;
    EXPECT_LT(fourtakas.variance, none.variance) << method;
    EXPECT_EQ(none.mass_change, 0);
    EXPECT_EQ(molteni.mass_change, 0) << "particle masses must never change";
    EXPECT_EQ(fourtakas.mass_change, 0);
  }
}

// A resting tank under continuity density, with and without diffusion, on
// Adami's walls settles within tests/solvers/resting_tank_test.cpp's bounds,
// and the wall layer stays off the wall faces: the safety net that puts a
// particle back on a face never acts. With Akinci's walls diffusion sank the
// first layer onto the faces (141540 moves in 2 s, WCSPH + Fourtakas, and a
// particle at 0.118 m/s), which is why diffusion now needs Adami's walls.
TEST(DensityDiffusion, ContinuityTankSettlesOnAdamiWalls) {
  for (const char* method : {"wcsph", "vslsph"}) {
    for (const char* model : {"none", "molteni", "fourtakas"}) {
      const std::string force = std::string(method) == "vslsph" ? R"(, "pressure_force": "symmetric")" : "";
      const std::string json = std::string(R"({"method": ")") + method + "\"" + force +
                               R"(, "boundary_pressure": "adami", "density": "continuity")" +
                               (std::string(model) == "none"
                                    ? std::string("}")
                                    : std::string(R"(, "density_diffusion": {"model": ")") + model + "\"}}");
      Simulation<2> sim(test::tank_scene_2d(json, 0.4, 0.3, 0.01, 2.0));
      FrameAccumulator acc;
      sim.advance_to(2.0, &acc);
      const World<2>& w = sim.world();
      double mean = 0;
      for (const auto& v : w.fluid.v) mean += v.norm() / double(w.fluid.size());
      std::printf("%s %s: max speed %.3g m/s, mean %.3g m/s, compression error %.3g %%, wall moves %ld\n", method,
                  model, max_speed(w), mean, 100 * mean_compression_error(w.fluid.rho, w.rest_density),
                  sim.wall_corrections());
      EXPECT_LT(max_speed(w), 0.1) << method << " " << model << ": the tank did not settle (m/s)";
      EXPECT_LT(mean_compression_error(w.fluid.rho, w.rest_density), 0.01) << method << " " << model;
      EXPECT_EQ(sim.wall_corrections(), 0) << method << " " << model << ": particles sank onto the wall faces";
      EXPECT_EQ(sim.removed(), 0);
    }
  }
}

TEST(DensityDiffusion, BadKeysAreRefused) {
  std::string message;
  auto field = [&message](const std::string& solver) {
    message.clear();
    try {
      test::tank_scene_2d(solver, 0.2, 0.1, 0.01, 0.1);
      Simulation<2> sim(test::tank_scene_2d(solver, 0.2, 0.1, 0.01, 0.1));
    } catch (const InputError& e) {
      message = e.what();
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field(R"({"method": "wcsph", "boundary_pressure": "adami", "density_diffusion": {"model": "molteni"}})"),
            "solver.density_diffusion");
  EXPECT_NE(message.find("\"continuity\""), std::string::npos) << message;
  EXPECT_EQ(field(R"({"method": "vslsph", "pressure_force": "symmetric", "boundary_pressure": "adami",
                      "density": "continuity", "density_diffusion": {"model": "x"}})"),
            "solver.density_diffusion.model");
  EXPECT_EQ(field(R"({"method": "wcsph", "boundary_pressure": "adami", "density": "continuity",
                      "density_diffusion": {"delta": 2}})"),
            "solver.density_diffusion.delta");
  EXPECT_EQ(field(R"({"method": "wcsph", "density": "sum"})"), "solver.density");
  EXPECT_EQ(field(R"({"method": "wcsph", "boundary_pressure": "mirror"})"), "solver.boundary_pressure");
  // Diffusion drains the density Akinci's wall layer needs (sim/density_diffusion.h).
  EXPECT_EQ(field(R"({"method": "wcsph", "density": "continuity", "density_diffusion": {}})"),
            "solver.density_diffusion");
  EXPECT_NE(message.find("\"adami\""), std::string::npos) << message;
  EXPECT_EQ(field(R"({"method": "vslsph", "pressure_force": "symmetric", "density": "continuity",
                      "density_diffusion": {}})"),
            "solver.density_diffusion");
  EXPECT_EQ(field(R"({"method": "wcsph", "density": "continuity"})"), "no error");
  EXPECT_EQ(field(R"({"method": "wcsph", "boundary_pressure": "adami", "density": "continuity",
                      "density_diffusion": {}})"),
            "no error");
}

}  // namespace
}  // namespace vslsph
