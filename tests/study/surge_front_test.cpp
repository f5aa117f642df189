// Surge-front extraction (study/surge_front.h) on synthetic particle sets with and without spray.
#include "study/surge_front.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include "tests/temp_dir.h"

namespace vslsph::study {
namespace {

constexpr double kR = 0.01;  // particle radius, m; spacing 2 r

// A 2D surge: a column of height 0.4 m over x in [0, 0.3] and a tongue along
// the floor whose height falls linearly to two particles at x = x_front.
std::vector<std::array<float, 3>> surge_2d(double x_front) {
  std::vector<std::array<float, 3>> p;
  const double s = 2 * kR;
  for (double x = kR; x <= x_front + 1e-9; x += s) {
    const double height = x < 0.3 ? 0.4 : 0.1 * (x_front - x) / (x_front - 0.3) + 2 * s;
    for (double y = kR; y < height; y += s) p.push_back({float(x), float(y), 0.f});
  }
  return p;
}

FrontOptions options() {
  FrontOptions o;
  o.bin_m = 2 * kR;
  return o;
}

double last_x(const std::vector<std::array<float, 3>>& p) {
  double m = 0;
  for (const auto& q : p) m = std::max(m, double(q[0]));
  return m;
}

TEST(SurgeFront, CleanTongueReachesItsTip) {
  const auto p = surge_2d(1.0);
  EXPECT_NEAR(surge_front(p, options()), last_x(p), 1e-6);
  EXPECT_NEAR(surge_front(p, options()), 1.0, 2 * kR);
}

TEST(SurgeFront, DetachedSprayBeyondAGapIsIgnored) {
  auto p = surge_2d(1.0);
  const double tip = last_x(p);
  // A dense blob of 5 x 5 particles 10 spacings ahead, and single droplets farther on.
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) p.push_back({float(tip + 0.2 + 2 * kR * i), float(0.05 + 2 * kR * j), 0.f});
  for (int k = 0; k < 10; ++k) p.push_back({float(tip + 0.4 + 0.05 * k), float(0.1 + 0.01 * k), 0.f});
  EXPECT_NEAR(surge_front(p, options()), tip, 1e-6);
}

TEST(SurgeFront, ThinTrailOfDropletsBelowTheDensityThresholdIsIgnored) {
  auto p = surge_2d(1.0);
  const double tip = last_x(p);
  // Droplets one per bin, touching the tongue, at mid height: too sparse to count as fluid
  // when the fullest bin holds 20 particles and the share is 10 %.
  for (int k = 1; k <= 20; ++k) p.push_back({float(tip + 2 * kR * k), 0.15f, 0.f});
  FrontOptions o = options();
  o.min_fraction = 0.1;
  EXPECT_NEAR(surge_front(p, o), tip, 1e-6);
  // With the threshold at one particle the trail is fluid: the option is what decides.
  o.min_fraction = 0.01;
  EXPECT_NEAR(surge_front(p, o), tip + 2 * kR * 20, 1e-6);
}

// One particle flung 1e30 m away (a blown-up run's frame) is spray like any other, and costs no memory:
// the bins are sparse (a dense vector up to it would ask for 5e31 bins).
TEST(SurgeFront, AFarParticleNeedsNoBinsUpToIt) {
  auto p = surge_2d(1.0);
  const double tip = last_x(p);
  p.push_back({1e30f, 0.1f, 0.f});
  EXPECT_NEAR(surge_front(p, options()), tip, 1e-6);
}

TEST(SurgeFront, AOneBinHoleIsBridgedAWiderGapIsNot) {
  auto p = surge_2d(1.0);
  const double tip = last_x(p);
  auto with_piece = [&](int empty_bins) {
    auto q = p;
    const double x0 = tip + 2 * kR * (empty_bins + 1);
    for (int i = 0; i < 3; ++i) q.push_back({float(x0 + 2 * kR * i), float(kR), 0.f}), q.push_back({float(x0 + 2 * kR * i), float(3 * kR), 0.f});
    return std::make_pair(q, x0 + 4 * kR);
  };
  const auto [near, near_tip] = with_piece(1);
  EXPECT_NEAR(surge_front(near, options()), near_tip, 1e-6);
  const auto [far, far_tip] = with_piece(2);
  (void)far_tip;
  EXPECT_NEAR(surge_front(far, options()), tip, 1e-6);
}

TEST(SurgeFront, ThreeDimensionalSlabWithSpray) {
  std::vector<std::array<float, 3>> p;
  const double s = 2 * kR;
  for (double x = kR; x < 0.8; x += s)
    for (double z = kR; z < 0.2; z += s) {
      const double height = x < 0.2 ? 0.2 : 2 * s;
      for (double y = kR; y < height; y += s) p.push_back({float(x), float(y), float(z)});
    }
  const double tip = last_x(p);
  for (int k = 0; k < 30; ++k) p.push_back({float(tip + 0.1 + 0.003 * k), 0.1f, float(0.005 * k)});
  EXPECT_NEAR(surge_front(p, options()), tip, 1e-6);
}

TEST(SurgeFront, ParticlesBehindTheOriginAndEmptySets) {
  FrontOptions o = options();
  o.origin_m = 0.5;
  EXPECT_EQ(surge_front({}, o), 0.5);
  EXPECT_EQ(surge_front({{0.1f, 0.f, 0.f}}, o), 0.5);
}

TEST(FrontComparison, ExactRitterFrontHasZeroErrorAndAShiftIsABias) {
  // Z = 1 + 2T (Ritter's shallow-water front) sampled at frames, compared with the same law.
  const double a = 0.4, g = 9.81, scale = std::sqrt(g / a);
  std::vector<double> t, x;
  for (int k = 1; k <= 20; ++k) {
    t.push_back(0.04 * k);
    x.push_back(a * (1 + 2 * scale * 0.04 * k));
  }
  std::vector<FrontPoint> data;
  int inside = 0;
  for (double T = 0.3; T < 6; T += 0.25) {
    data.push_back({T, 1 + 2 * T});
    inside += T / scale <= t.back();
  }
  FrontComparison c = compare_front(t, x, 0, a, 1, g, 100, data);
  EXPECT_EQ(c.points, inside);  // points after the last frame are not compared
  EXPECT_LT(inside, int(data.size()));
  EXPECT_NEAR(c.rms, 0, 1e-9);
  for (double& xi : x) xi += 0.1 * a;  // 0.1 a ahead everywhere except the t = 0 anchor
  c = compare_front(t, x, 0, a, 1, g, 100, data);
  EXPECT_NEAR(c.bias, 0.1, 0.02);
  EXPECT_NEAR(c.rms, 0.1, 0.02);
  // Points past the far wall (Z >= z_limit) are not compared.
  int below = 0;
  for (const FrontPoint& p : data) below += p.T / scale <= t.back() && p.Z < 3.0;
  EXPECT_EQ(compare_front(t, x, 0, a, 1, g, 3.0, data).points, below);
  EXPECT_LT(below, inside);
}

TEST(FrontData, ReadsTheMartinMoyceFileAndRejectsBadOnes) {
  const auto d = read_front_data(std::string(VSLSPH_SOURCE_DIR) + "/scenes/studies/data/mm1952_square_n2eq1_front_jaxsph.csv");
  ASSERT_EQ(d.size(), 20u);
  EXPECT_DOUBLE_EQ(d[0].T, 0.43);
  EXPECT_DOUBLE_EQ(d[0].Z, 1.11);
  const std::string bad = vslsph::test::temp_path("front_bad.csv").string();
  std::ofstream(bad) << "# x\nA,B\n1,2\n";
  EXPECT_THROW(read_front_data(bad), std::runtime_error);
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace vslsph::study
