// Probes (sim/probes/probes.h): a probe in a uniform field reads the field,
// one outside the fluid reads zero and says so, a wall sensor reads a linear
// hydrostatic field exactly, a height gauge finds a block's top, bad probe
// keys are refused, and probes.csv of a resumed run equals an uninterrupted run's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/io/probes_csv.h"
#include "sim/probes/probes.h"
#include "sim/run.h"
#include "sim/simulation.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {
namespace fs = std::filesystem;

// A 0.4 x 0.3 m block of radius-1 cm particles in a 0.4 x 0.5 m box.
std::string block_scene(const std::string& gravity, bool walls, const std::string& probes) {
  return R"({"dimension": 2, "particle_radius": 0.01, "gravity": )" + gravity +
         R"(, "domain": {"min": [0, 0], "max": [0.4, 0.5], "walls": )" + (walls ? "true" : "false") +
         R"(}, "fluid": [{"box": {"min": [0, 0], "max": [0.4, 0.3]}}],
      "time": {"end": 0.08, "fps": 25, "dt_max": 0.002}, "solver": {"method": "wcsph"},
      "effects": {"viscosity": {"nu": 1e-3}})" +
         (probes.empty() ? "" : ", \"probes\": " + probes) + "}";
}

PressureProbeDesc point(std::vector<Real> x, Real radius = 0) {
  PressureProbeDesc p;
  p.name = "p";
  p.position = std::move(x);
  p.radius_m = radius;
  return p;
}

TEST(Probes, UniformFieldReadsItsValue) {
  Simulation<2> sim(parse_scene(block_scene("[0, 0]", false, ""), "uniform.json"));
  World<2>& w = sim.world();
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    w.fluid.rho[i] = 1000;
    w.fluid.p[i] = 1234.5;
    w.fluid.v[i] = Vec<2>(0.5, -0.25);
  }
  for (Real radius : {0.0, 0.03}) {
    const PressureSample<2> s = sample_pressure(w, point({0.2013, 0.1507}, radius));
    EXPECT_TRUE(s.inside) << "radius " << radius;
    EXPECT_NEAR(s.pressure_pa, 1234.5, 1e-9) << "radius " << radius;
    EXPECT_NEAR(s.velocity[0], 0.5, 1e-12);
    EXPECT_NEAR(s.velocity[1], -0.25, 1e-12);
    // Deep inside a lattice the fluid fills the kernel: S_f about 1.
    EXPECT_NEAR(s.fluid_fraction, 1, 0.05) << "radius " << radius;
  }
}

TEST(Probes, OutsideTheFluidReadsZeroAndSaysSo) {
  Simulation<2> sim(parse_scene(block_scene("[0, -9.81]", true, ""), "outside.json"));
  World<2>& w = sim.world();
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    w.fluid.p[i] = 500;
    w.fluid.v[i] = Vec<2>(1, 1);
  }
  for (Real radius : {0.0, 0.03}) {
    // 0.1 m above the surface, and half a kernel above it (fluid fills under half).
    for (Real y : {0.4, 0.3 + 0.03}) {
      const PressureSample<2> s = sample_pressure(w, point({0.2, y}, radius));
      EXPECT_FALSE(s.inside) << "y " << y << " radius " << radius << " S_f " << s.fluid_fraction;
      EXPECT_EQ(s.pressure_pa, 0);
      EXPECT_EQ(s.velocity.norm(), 0);
    }
  }
  // A dry sensor on the left wall face, above the water.
  const PressureSample<2> dry = sample_pressure(w, point({0.0, 0.45}));
  EXPECT_FALSE(dry.inside) << "S_f " << dry.fluid_fraction << " S_b " << dry.wall_fraction;
  EXPECT_GT(dry.wall_fraction, 0.1) << "the sensor should sit on the wall";
}

TEST(Probes, WallSensorReadsLinearHydrostaticFieldExactly) {
  // p_j = rho0 g (H - y_j) on a lattice: the hydrostatic term makes the
  // interpolation exact at any point, also on the floor and a side wall
  // where the fluid is all on one side. Without it the floor sensor would
  // read the pressure about 1.5 r above the floor (5 % low here).
  Simulation<2> sim(parse_scene(block_scene("[0, -9.81]", true, ""), "linear.json"));
  World<2>& w = sim.world();
  const Real H = 0.3, rg = 1000 * 9.81;
  for (std::size_t i = 0; i < w.fluid.size(); ++i) {
    w.fluid.rho[i] = 1000;
    w.fluid.p[i] = rg * (H - w.fluid.x[i][1]);
  }
  for (Real radius : {0.0, 0.03}) {
    for (const auto& x : {std::vector<Real>{0.2, 0.0}, std::vector<Real>{0.0, 0.1}, std::vector<Real>{0.4, 0.003}}) {
      const PressureSample<2> s = sample_pressure(w, point(x, radius));
      EXPECT_TRUE(s.inside) << "(" << x[0] << ", " << x[1] << ") S_f " << s.fluid_fraction << " S_b "
                            << s.wall_fraction;
      EXPECT_NEAR(s.pressure_pa, rg * (H - x[1]), 1e-9 * rg * H) << "(" << x[0] << ", " << x[1] << ")";
    }
  }
}

TEST(Probes, HeightGaugeFindsTheBlockTop) {
  Simulation<2> sim(parse_scene(block_scene("[0, -9.81]", true, ""), "height.json"));
  World<2>& w = sim.world();
  for (Real& rho : w.fluid.rho) rho = 1000;
  HeightProbeDesc gauge;
  gauge.name = "h";
  gauge.position = {0.2};
  const HeightSample s = sample_height(w, gauge);
  ASSERT_TRUE(s.wet);
  // The block's face is at 0.3 m (top layer r below it); the half-fill level
  // of a lattice's kernel sum lies within a quarter spacing of it.
  EXPECT_NEAR(s.height_m, 0.3, 0.5 * w.particle_radius) << "gauge height " << s.height_m << " m";
  gauge.position = {0.5};  // outside the domain's fluid: dry
  EXPECT_FALSE(sample_height(w, gauge).wet);
}

TEST(Probes, LowPassFollowsFirstOrderResponse) {
  LowPass f{0.1};
  EXPECT_EQ(f(0, 0.01), 0);
  Real y = 0;
  for (int k = 0; k < 10; ++k) y = f(1, 0.01);  // 0.1 s of a unit step
  EXPECT_NEAR(y, 1 - std::exp(-1.0), 1e-12);
}

TEST(Probes, BadKeysAreRefused) {
  auto error = [](const std::string& probes) {
    try {
      parse_scene(block_scene("[0, -9.81]", true, probes), "bad.json");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(R"({"points": [{"name": "a", "position": [0.1, 0.6]}]})"), "probes.points[0].position");
  EXPECT_EQ(error(R"({"points": [{"name": "a", "position": [0.1]}]})"), "probes.points[0].position");
  EXPECT_EQ(error(R"({"points": [{"position": [0.1, 0.1]}]})"), "probes.points[0].name");
  EXPECT_EQ(error(R"({"points": [{"name": "a", "position": [0.1, 0.1], "radius": -1}]})"),
            "probes.points[0].radius");
  EXPECT_EQ(error(R"({"points": [{"name": "a", "position": [0.1, 0.1], "filtr": 0.1}]})"),
            "probes.points[0].filtr");
  EXPECT_EQ(error(R"({"points": [{"name": "a", "position": [0.1, 0.1]}], "heights": [{"name": "a", "position": [0.1]}]})"),
            "probes.heights[0].name");
  EXPECT_EQ(error(R"({"output": "often", "points": [{"name": "a", "position": [0.1, 0.1]}]})"), "probes.output");
  EXPECT_EQ(error(R"({})"), "probes.points");
  const Scene ok = parse_scene(block_scene("[0, -9.81]", true,
                                           R"({"output": "frame", "points": [{"name": "a", "position": [0.1, 0.1],
                                                "radius": 0.02, "filter": 0.01}], "heights": [{"name": "g", "position": [0.2]}]})"),
                               "ok.json");
  EXPECT_FALSE(ok.probes.every_step);
  ASSERT_EQ(ok.probes.points.size(), 1u);
  EXPECT_EQ(ok.probes.points[0].radius_m, 0.02);
  EXPECT_EQ(ok.probes.points[0].filter_s, 0.01);
  ASSERT_EQ(ok.probes.heights.size(), 1u);
}

TEST(ProbesCsv, RowsRoundTripAndHalfLinesAreDropped) {
  const fs::path dir = vslsph::test::temp_path("probes_csv");
  fs::create_directories(dir);
  const std::string path = (dir / "probes.csv").string();
  const std::string header = probes_csv_header({"a_p", "a_inside"});
  const std::vector<Real> v1 = {0.1 + 0.2, 1}, v2 = {1.0 / 3.0, 0};
  write_probes_csv(path, header, {probes_csv_row(0.01, 1, v1)});
  append_probes_csv(path, {probes_csv_row(0.02, 2, v2), probes_csv_row(0.03, 3, v2)});
  std::ofstream(path, std::ios::app) << "0.04,4,1.2";  // a killed run's half line
  const auto rows = read_probe_rows(path, header, 0.02);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(parse_probe_values(rows[0]), v1) << "values must round-trip exactly";
  EXPECT_EQ(parse_probe_values(rows[1]), v2);
  EXPECT_EQ(read_probe_rows(path, header, 1.0).size(), 3u) << "the half line must be dropped";
  EXPECT_TRUE(read_probe_rows(path, probes_csv_header({"b_p"}), 1.0).empty()) << "another header";
  fs::remove_all(dir);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ProbesCsv, ResumedRunEqualsUninterruptedRun) {
  const std::string probes = R"({"points": [{"name": "floor", "position": [0.2, 0.0], "filter": 0.01},
      {"name": "mid", "position": [0.1, 0.15], "radius": 0.03}, {"name": "air", "position": [0.2, 0.45]}],
      "heights": [{"name": "gauge", "position": [0.3], "filter": 0.005}]})";
  const Scene scene = parse_scene(block_scene("[0, -9.81]", true, probes), "resume.json");
  const fs::path base = vslsph::test::temp_path("probes_resume");
  fs::remove_all(base);
  SimulateOptions a;
  a.out_dir = (base / "straight").string();
  simulate(scene, a, nullptr);
  SimulateOptions b;
  b.out_dir = (base / "resumed").string();
  b.last_frame = 1;
  simulate(scene, b, nullptr);
  // A killed run may have appended rows after its last checkpoint: the resume drops them.
  std::ofstream(base / "resumed" / "probes.csv", std::ios::app) << "0.05,999,1,2,3,4,5,6,7,8,9,10,11,12,13,14\n0.06,1";
  b.last_frame = -1;
  simulate(scene, b, nullptr);
  const std::string straight = slurp(base / "straight" / "probes.csv");
  EXPECT_EQ(slurp(base / "resumed" / "probes.csv"), straight);
  // One row per step, and the columns say what they are.
  std::istringstream lines(straight);
  std::string header, row, last;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "time,step,floor_p,floor_vx,floor_vy,floor_inside,mid_p,mid_vx,mid_vy,mid_inside,air_p,air_vx,air_vy,"
            "air_inside,gauge_h,gauge_wet");
  long count = 0;
  while (std::getline(lines, row)) {
    ++count;
    last = row;
  }
  const std::vector<Real> v = parse_probe_values(last);
  ASSERT_EQ(v.size(), 14u);
  EXPECT_GT(count, 10);
  EXPECT_EQ(v[3], 1) << "floor sensor inside";
  EXPECT_EQ(v[11], 0) << "air sensor outside";
  EXPECT_EQ(v[8], 0) << "outside reads zero";
  EXPECT_EQ(v[13], 1) << "gauge wet";
  EXPECT_NEAR(v[12], 0.3, 0.03) << "gauge height, m";
  fs::remove_all(base);
}

}  // namespace
}  // namespace vslsph
