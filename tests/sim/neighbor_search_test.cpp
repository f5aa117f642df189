// The grid neighbour search against brute force, with random h per particle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "sim/neighbor_search.h"
#include "sim/sph_ops.h"

namespace vslsph {
namespace {

template <int D>
void random_cloud(std::size_t n, double h_lo, double h_hi, unsigned seed, VecArray<D>* x, std::vector<Real>* h) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 1.0), rad(h_lo, h_hi);
  x->resize(n);
  h->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) (*x)[i][d] = pos(rng);
    (*h)[i] = rad(rng);
  }
}

// Compares neighbour sets particle by particle (order inside a list is free).
void expect_same_sets(const NeighborLists& a, const NeighborLists& b) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::vector<Index> sa(a.begin(i), a.end(i)), sb(b.begin(i), b.end(i));
    std::sort(sa.begin(), sa.end());
    std::sort(sb.begin(), sb.end());
    ASSERT_EQ(sa, sb) << "neighbours of particle " << i << " differ";
    total += sa.size();
  }
  EXPECT_GT(total, a.size()) << "the test cloud should have several neighbours per particle";
}

// find over grid_b (built from xb, hb) gives the brute-force sets.
template <int D>
void expect_find_matches_brute_force(const VecArray<D>& xa, const std::vector<Real>& ha, const CellGrid<D>& grid_b,
                                     const VecArray<D>& xb, const std::vector<Real>& hb, bool same_set) {
  NeighborSearch<D> search;
  NeighborLists fast, slow;
  search.find(xa, ha, grid_b, same_set, &fast);
  find_neighbors_brute_force<D>(xa, ha, xb, hb, same_set, &slow);
  expect_same_sets(fast, slow);
}

template <int D>
void check_against_brute_force(double h_lo, double h_hi, unsigned seed) {
  VecArray<D> x, y;
  std::vector<Real> h, hy;
  random_cloud<D>(D == 2 ? 3000 : 4000, h_lo, h_hi, seed, &x, &h);
  random_cloud<D>(500, h_lo, h_hi, seed + 1, &y, &hy);
  CellGrid<D> grid, grid_y;
  grid.build(x, h);
  grid_y.build(y, hy);
  expect_find_matches_brute_force<D>(x, h, grid, x, h, true);
  // Across two sets: each set's radii matter (the boundary case).
  expect_find_matches_brute_force<D>(x, h, grid_y, y, hy, false);
}

// One h for every point (fixed-h solvers): the grid skips its per-cell table
// of the largest h; queries of a smaller and of a larger radius than the grid's.
template <int D>
void check_uniform_h(unsigned seed) {
  VecArray<D> x, y;
  std::vector<Real> h, hy;
  random_cloud<D>(D == 2 ? 3000 : 4000, 0.05, 0.05, seed, &x, &h);
  random_cloud<D>(800, 0.08, 0.08, seed + 1, &y, &hy);
  CellGrid<D> grid, grid_y;
  grid.build(x, h);
  grid_y.build(y, hy);
  expect_find_matches_brute_force<D>(x, h, grid, x, h, true);
  expect_find_matches_brute_force<D>(x, h, grid_y, y, hy, false);  // r = 0.05 m below the grid's 0.08 m
  expect_find_matches_brute_force<D>(y, hy, grid, x, h, false);   // r = 0.08 m above the grid's 0.05 m
}

TEST(NeighborSearch, UniformHMatchesBruteForce2D) { check_uniform_h<2>(31); }
TEST(NeighborSearch, UniformHMatchesBruteForce3D) { check_uniform_h<3>(32); }

// find and find_with_exact give for_each_near's entries in for_each_near's
// order (the solvers' sums, hence their results, depend on the order), with
// and without a margin, for random and for uniform h.
template <int D>
void check_order(double h_lo, double h_hi, unsigned seed) {
  VecArray<D> x;
  std::vector<Real> h;
  random_cloud<D>(2000, h_lo, h_hi, seed, &x, &h);
  CellGrid<D> grid;
  grid.build(x, h);
  NeighborSearch<D> search;
  for (const Real margin : {Real(0), Real(0.15) * h_hi}) {
    NeighborLists reference, near_reference;
    for (std::size_t i = 0; i < x.size(); ++i) {
      grid.for_each_near(
          x[i], h[i],
          [&](Index j, const Vec<D>&, Real d2) {
            if (j == Index(i)) return;
            reference.index.push_back(j);
            const Real r = std::max(h[i], h[j]);
            if (d2 < r * r) near_reference.index.push_back(j);
          },
          margin);
      reference.offset.push_back(Index(reference.index.size()));
      near_reference.offset.push_back(Index(near_reference.index.size()));
    }
    NeighborLists found, candidates, exact;
    search.find(x, h, grid, true, &found, margin);
    EXPECT_EQ(found.offset, reference.offset);
    EXPECT_EQ(found.index, reference.index);
    search.find_with_exact(x, h, grid, h, true, margin, &candidates, &exact);
    EXPECT_EQ(candidates.index, reference.index);
    EXPECT_EQ(exact.offset, near_reference.offset);
    EXPECT_EQ(exact.index, near_reference.index);
    NeighborLists filtered;
    search.filter(candidates, x, h, x, h, &filtered);
    EXPECT_EQ(filtered.index, near_reference.index);
    EXPECT_GT(near_reference.index.size(), x.size());
  }
}

TEST(NeighborSearch, ListsKeepForEachNearOrder2D) { check_order<2>(0.02, 0.06, 41); }
TEST(NeighborSearch, ListsKeepForEachNearOrder3D) { check_order<3>(0.06, 0.12, 42); }
TEST(NeighborSearch, ListsKeepForEachNearOrderUniformH3D) { check_order<3>(0.1, 0.1, 43); }

TEST(NeighborSearch, MatchesBruteForce2D) { check_against_brute_force<2>(0.01, 0.06, 1); }
TEST(NeighborSearch, MatchesBruteForce3D) { check_against_brute_force<3>(0.02, 0.12, 2); }
TEST(NeighborSearch, MatchesBruteForceWideRange2D) { check_against_brute_force<2>(0.001, 0.2, 3); }
TEST(NeighborSearch, MatchesBruteForceWideRange3D) { check_against_brute_force<3>(0.005, 0.3, 4); }

// One isolated particle with a large h (issue 14): queries reach by the h
// near them, so the particles around the big one must still list it, and
// candidate lists with a margin (inside and beyond the dilated one) too.
template <int D>
void check_one_big_h(unsigned seed) {
  VecArray<D> x, y;
  std::vector<Real> h, hy;
  const double h_lo = D == 2 ? 0.04 : 0.09, h_hi = D == 2 ? 0.05 : 0.11;
  random_cloud<D>(D == 2 ? 2500 : 4000, h_lo, h_hi, seed, &x, &h);
  random_cloud<D>(D == 2 ? 400 : 1500, h_lo, h_hi, seed + 1, &y, &hy);
  h[17] = 4 * h_hi;
  hy[5] = 3 * h_hi;
  for (int d = 0; d < D; ++d) y[7][d] = 1.6;  // a boundary point outside the fluid's box
  hy[7] = 0.8;
  CellGrid<D> grid, grid_y;
  grid.build(x, h);
  grid_y.build(y, hy);
  NeighborSearch<D> search;
  NeighborLists fast, slow;
  for (Real margin : {Real(0), Real(0.01), Real(0.1)}) {
    std::vector<Real> hm(h), hym(hy);
    for (Real& v : hm) v += margin;
    for (Real& v : hym) v += margin;
    // With every h grown by the margin, brute force gives exactly the candidates.
    search.find(x, h, grid, true, &fast, margin);
    find_neighbors_brute_force<D>(x, hm, x, hm, true, &slow);
    expect_same_sets(fast, slow);
    search.find(x, h, grid_y, false, &fast, margin);
    find_neighbors_brute_force<D>(x, hm, y, hym, false, &slow);
    expect_same_sets(fast, slow);
    search.find(y, hy, grid, false, &fast, margin);
    find_neighbors_brute_force<D>(y, hym, x, hm, false, &slow);
    expect_same_sets(fast, slow);
  }
}
TEST(NeighborSearch, OneBigHMatchesBruteForce2D) { check_one_big_h<2>(21); }
TEST(NeighborSearch, OneBigHMatchesBruteForce3D) { check_one_big_h<3>(22); }

// Candidate lists with a skin per particle (update_neighbors): a grid built
// with skins s and queries with their own skins list exactly the pairs with
// |x_i - x_j| < max(h_i, h_j) + s_i + s_j (walls: + s_i only), and the exact
// lists of the same pass are brute force's; skins of every size up to the
// largest update_neighbors gives, some zero, and one point with a big h.
template <int D>
void check_per_particle_skins(unsigned seed) {
  VecArray<D> x, y;
  std::vector<Real> h, hy;
  const double h_lo = D == 2 ? 0.02 : 0.06, h_hi = D == 2 ? 0.05 : 0.11;
  random_cloud<D>(D == 2 ? 2500 : 4000, h_lo, h_hi, seed, &x, &h);
  random_cloud<D>(D == 2 ? 400 : 1200, h_lo, h_hi, seed + 1, &y, &hy);
  h[9] = 3 * h_hi;
  std::mt19937 rng(seed + 2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Real> skin(x.size());
  for (Real& s : skin) s = unit(rng) < 0.1 ? 0.0 : Real(0.1) * h[9] * unit(rng);
  skin[9] = Real(0.1) * h[9];
  CellGrid<D> grid, grid_y;
  grid.build(x, h, 0, &skin);
  grid_y.build(y, hy);
  NeighborSearch<D> search;
  NeighborLists candidates, exact, slow;
  const auto brute_candidates = [&](const VecArray<D>& xb, const std::vector<Real>& hb, const Real* sb,
                                    bool same_set) {
    slow.offset.assign(1, 0);
    slow.index.clear();
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t j = 0; j < xb.size(); ++j) {
        if (same_set && i == j) continue;
        const Real reach = std::max(h[i], hb[j]) + skin[i] + (sb ? sb[j] : Real(0));
        if ((x[i] - xb[j]).squaredNorm() < reach * reach) slow.index.push_back(Index(j));
      }
      slow.offset.push_back(Index(slow.index.size()));
    }
  };
  search.find_with_exact(x, h, grid, h, true, 0, &candidates, &exact, &skin);
  brute_candidates(x, h, skin.data(), true);
  expect_same_sets(candidates, slow);
  find_neighbors_brute_force<D>(x, h, x, h, true, &slow);
  expect_same_sets(exact, slow);
  EXPECT_GT(candidates.total(), exact.total());
  NeighborLists wall_candidates, wall_exact;
  search.find_with_exact(x, h, grid_y, hy, false, 0, &wall_candidates, &wall_exact, &skin);
  brute_candidates(y, hy, nullptr, false);
  expect_same_sets(wall_candidates, slow);
  find_neighbors_brute_force<D>(x, h, y, hy, false, &slow);
  expect_same_sets(wall_exact, slow);

  // Each point moved by less than its own skin, in a random direction: the
  // candidates still hold every pair, so filtering them gives brute force's
  // lists at the new positions (update_neighbors' argument, walls included).
  VecArray<D> moved = x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    Vec<D> direction;
    for (int d = 0; d < D; ++d) direction[d] = unit(rng) - 0.5;
    moved[i] += Real(0.9) * skin[i] * unit(rng) * direction.normalized();
  }
  NeighborLists fluid_out, wall_out;
  search.filter(candidates, moved, h, moved, h, &fluid_out);
  search.filter(wall_candidates, moved, h, y, hy, &wall_out);
  find_neighbors_brute_force<D>(moved, h, moved, h, true, &slow);
  expect_same_sets(fluid_out, slow);
  find_neighbors_brute_force<D>(moved, h, y, hy, false, &slow);
  expect_same_sets(wall_out, slow);
}
TEST(NeighborSearch, PerParticleSkinsMatchBruteForce2D) { check_per_particle_skins<2>(61); }
TEST(NeighborSearch, PerParticleSkinsMatchBruteForce3D) { check_per_particle_skins<3>(62); }

// A grid with its boxes counted (count_boxes, as the walls' grid is) skips
// queries whose box holds no point; the lists must not change. The walls are
// the shell of a box around the queries, so most queries fall inside the
// grid with no wall in their box, some reach the shell, and some lie beyond
// it. A rebuild over other points drops the table.
template <int D>
void check_counted_boxes(unsigned seed) {
  VecArray<D> x, walls;
  std::vector<Real> h, hw;
  random_cloud<D>(D == 2 ? 2000 : 4000, 0.03, 0.08, seed, &x, &h);
  random_cloud<D>(D == 2 ? 800 : 8000, 0.03, 0.05, seed + 1, &walls, &hw);
  for (std::size_t b = 0; b < walls.size(); ++b) {
    // Each wall point pushed onto one face of [0, 1]^D, 0.05 thick.
    const int axis = int(b % D);
    walls[b][axis] = (b / D) % 2 == 0 ? Real(0.05) * walls[b][axis] : 1 - Real(0.05) * walls[b][axis];
  }
  for (Vec<D>& p : x) p = Real(1.2) * p - Vec<D>::Constant(Real(0.1));  // some queries beyond the shell
  CellGrid<D> grid;
  grid.build(walls, hw);
  NeighborSearch<D> search;
  NeighborLists scanned, counted, candidates, exact, counted_candidates, counted_exact, slow;
  std::vector<Real> skin(x.size(), Real(0.005));
  search.find(x, h, grid, false, &scanned);
  search.find_with_exact(x, h, grid, hw, false, 0, &candidates, &exact, &skin);
  const std::size_t bytes_scanned = grid.heap_bytes();
  grid.count_boxes();
  EXPECT_GT(grid.heap_bytes(), bytes_scanned);
  search.find(x, h, grid, false, &counted);
  find_neighbors_brute_force<D>(x, h, walls, hw, false, &slow);
  expect_same_sets(counted, slow);
  EXPECT_EQ(counted.offset, scanned.offset);
  EXPECT_EQ(counted.index, scanned.index);
  search.find_with_exact(x, h, grid, hw, false, 0, &counted_candidates, &counted_exact, &skin);
  EXPECT_EQ(counted_candidates.index, candidates.index);
  EXPECT_EQ(counted_exact.index, exact.index);
  NeighborLists visited;  // for_each_near's, in its order
  for (std::size_t i = 0; i < x.size(); ++i) {
    grid.for_each_near(x[i], h[i], [&](Index j, const Vec<D>&, Real) { visited.index.push_back(j); });
    visited.offset.push_back(Index(visited.index.size()));
  }
  EXPECT_EQ(visited.offset, scanned.offset);
  EXPECT_EQ(visited.index, scanned.index);
  // Queries inside the shell, farther than 0.25 from every face, have empty boxes.
  std::size_t inner = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const bool deep = (x[i].array() > 0.25).all() && (x[i].array() < 0.75).all();
    inner += deep;
    if (deep) {
      EXPECT_EQ(counted.count(i), 0u) << i;
    }
  }
  EXPECT_GT(inner, x.size() / 20);  // (0.5 / 1.2)^D of them: 17 % in 2D, 7 % in 3D
  // A rebuild over fewer, shifted points (another grid shape) drops the table.
  VecArray<D> moved(walls.begin(), walls.begin() + std::ptrdiff_t(walls.size() / 2));
  std::vector<Real> hm(hw.begin(), hw.begin() + std::ptrdiff_t(hw.size() / 2));
  for (Vec<D>& p : moved) p *= Real(0.7);
  grid.build(moved, hm);
  search.find(x, h, grid, false, &counted);
  find_neighbors_brute_force<D>(x, h, moved, hm, false, &slow);
  expect_same_sets(counted, slow);
}
TEST(NeighborSearch, CountedBoxesMatchBruteForce2D) { check_counted_boxes<2>(71); }
TEST(NeighborSearch, CountedBoxesMatchBruteForce3D) { check_counted_boxes<3>(72); }

// The cell edge is half the smallest h, at least a quarter of the largest: a
// set whose h varies by 1.2x gets cells of its smallest h / 2, one whose h
// varies 5x cells of max h / 4; the lists are brute force's either way, the
// larger-h points reaching past their cells.
// (Dense enough that the grid keeps those cells: it grows them past 4 cells a point.)
template <int D>
void check_cells_follow_smallest_h(unsigned seed) {
  for (const auto& [h_lo, h_hi] : {std::pair<double, double>{0.10, 0.12}, {0.04, 0.20}}) {
    VecArray<D> x;
    std::vector<Real> h;
    random_cloud<D>(D == 2 ? 1500 : 3000, h_lo, h_hi, seed, &x, &h);
    const Real smallest = *std::min_element(h.begin(), h.end()), largest = *std::max_element(h.begin(), h.end());
    CellGrid<D> grid;
    grid.build(x, h);
    EXPECT_DOUBLE_EQ(grid.cell_size(), std::max(smallest / 2, largest / 4)) << "h in " << h_lo << "-" << h_hi;
    EXPECT_LT(grid.cell_size(), largest / 2 * 0.99) << "cells below half the largest h";
    NeighborSearch<D> search;
    NeighborLists fast, slow;
    search.find(x, h, grid, true, &fast);
    find_neighbors_brute_force<D>(x, h, x, h, true, &slow);
    expect_same_sets(fast, slow);
  }
}
TEST(NeighborSearch, CellsFollowTheSmallestH2D) { check_cells_follow_smallest_h<2>(81); }
TEST(NeighborSearch, CellsFollowTheSmallestH3D) { check_cells_follow_smallest_h<3>(82); }

TEST(NeighborSearch, RelationIsSymmetric) {
  VecArray<3> x;
  std::vector<Real> h;
  random_cloud<3>(2000, 0.02, 0.15, 7, &x, &h);
  CellGrid<3> grid;
  grid.build(x, h);
  NeighborSearch<3> search;
  NeighborLists lists;
  search.find(x, h, grid, true, &lists);
  for (std::size_t i = 0; i < lists.size(); ++i)
    for (const Index* j = lists.begin(i); j != lists.end(i); ++j) {
      ASSERT_NE(*j, Index(i)) << "a particle is listed as its own neighbour";
      ASSERT_TRUE(std::find(lists.begin(*j), lists.end(*j), Index(i)) != lists.end(*j))
          << i << " lists " << *j << " but not the reverse";
    }
}

TEST(NeighborSearch, RejectsNonFinitePositions) {
  VecArray<2> x(3, Vec<2>::Zero());
  x[1][0] = std::numeric_limits<double>::quiet_NaN();
  std::vector<Real> h(3, 0.1);
  CellGrid<2> grid;
  EXPECT_THROW(grid.build(x, h), std::runtime_error);
}

}  // namespace
}  // namespace vslsph

namespace vslsph {
namespace {

// The world of the update_neighbors tests: n fluid particles in a 0.5 m box, h
// 0.05 m +-20 % (the caller draws them), over 200 wall particles on z = 0.
void add_random_floor(std::mt19937* rng, World<3>* w) {
  std::uniform_real_distribution<double> pos(0.0, 0.5);
  for (int k = 0; k < 200; ++k) w->boundary.x.push_back(Vec<3>(pos(*rng), pos(*rng), 0.0));
  w->boundary.h.assign(w->boundary.x.size(), 0.05);
  w->boundary_grid.build(w->boundary.x, w->boundary.h);
}
void seed_random_world(std::mt19937* rng, std::size_t n, World<3>* w) {
  std::uniform_real_distribution<double> pos(0.0, 0.5), unit(-1.0, 1.0);
  w->fluid.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) w->fluid.x[i][d] = pos(*rng);
    w->fluid.h[i] = 0.05 * (1 + 0.2 * unit(*rng));
  }
  add_random_floor(rng, w);
}

// The step's fluid lists are brute force's sets, and its wall lists as many.
void expect_brute_force_lists(const World<3>& w, int step) {
  NeighborLists slow;
  find_neighbors_brute_force<3>(w.fluid.x, w.fluid.h, w.fluid.x, w.fluid.h, true, &slow);
  expect_same_sets(w.fluid_neighbors, slow);
  find_neighbors_brute_force<3>(w.fluid.x, w.fluid.h, w.boundary.x, w.boundary.h, false, &slow);
  ASSERT_EQ(w.boundary_neighbors.total(), slow.total()) << "step " << step;
}

// update_neighbors keeps Verlet candidate lists and filters them each step:
// after random motions and changes of h the lists must still equal brute force.
TEST(NeighborSearch, CandidateListsStayExactUnderMotion) {
  World<3> w;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::size_t n = 1500;
  seed_random_world(&rng, n, &w);
  for (int step = 0; step < 40; ++step) {
    update_neighbors(w);
    ASSERT_NO_FATAL_FAILURE(expect_brute_force_lists(w, step));
    // Move every particle by up to 0.4 mm and let h drift, as a solver step would.
    for (std::size_t i = 0; i < n; ++i) {
      w.fluid.x[i] += 4e-4 * Vec<3>(unit(rng), unit(rng), unit(rng));
      w.fluid.h[i] *= 1 + 0.002 * unit(rng);
    }
  }
  EXPECT_GT(w.neighbor_rebuilds, 1u) << "the skin should have been crossed at least once";
  EXPECT_LT(w.neighbor_rebuilds, 40u) << "most steps should only filter";
}

// A few fast particles among slow ones (a splash over a pool): each skin
// follows its own particle's pace, so the lists stay exact step after step,
// serve several steps each, and the slow majority's candidates stay few (one
// skin of 0.15 max h for all, the former design, would list about
// (1 + 0.15 * 0.06 / 0.05)^3 = 1.6 candidates an exact pair here).
TEST(NeighborSearch, CandidateListsStayExactWithFewFastParticles) {
  World<3> w;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> pos(0.0, 0.5), unit(-1.0, 1.0);
  const std::size_t n = 1500;
  w.fluid.resize(n);
  const Real dt = 1e-3;  // s
  w.dt_growth_ref_s = dt;
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) w.fluid.x[i][d] = pos(rng);
    w.fluid.h[i] = 0.05 * (1 + 0.2 * unit(rng));
    // One in fifty at 1 m/s (1 mm a step: its skin is the largest, 6 mm), the rest at 0.05 m/s.
    const Real speed = i % 50 == 0 ? 1.0 : 0.05;
    w.fluid.v[i] = speed * Vec<3>(unit(rng), unit(rng), unit(rng)).normalized();
  }
  add_random_floor(&rng, &w);
  const int steps = 60;
  double candidates = 0, exact = 0;
  for (int step = 0; step < steps; ++step) {
    update_neighbors(w);
    candidates += double(w.candidates.fluid.total());
    exact += double(w.fluid_neighbors.total());
    ASSERT_NO_FATAL_FAILURE(expect_brute_force_lists(w, step));
    for (std::size_t i = 0; i < n; ++i) {
      w.fluid.x[i] += dt * w.fluid.v[i];
      w.fluid.h[i] *= 1 + 0.001 * unit(rng);
    }
  }
  // The fast particles' skins last 6 steps.
  EXPECT_LE(w.neighbor_rebuilds, std::uint64_t(steps / 5)) << "most steps should only filter";
  EXPECT_GT(w.neighbor_rebuilds, 1u);
  EXPECT_LT(candidates / exact, 1.25);
  std::printf("[ skins    ] %llu builds in %d steps, %.3f candidates an exact fluid pair\n",
              static_cast<unsigned long long>(w.neighbor_rebuilds), steps, candidates / exact);
}

// With no skin (World::skin_fraction 0) every step searches the grid for the
// exact lists and keeps nothing of the candidates: not the lists of an earlier
// build with skins, nor the reference positions and h.
TEST(NeighborSearch, NoSkinKeepsNoCandidates) {
  World<3> w;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::size_t n = 1500;
  seed_random_world(&rng, n, &w);
  update_neighbors(w);  // with the default skins: candidates and their reference state
  ASSERT_GT(w.candidates.fluid.total(), w.fluid_neighbors.total());
  ASSERT_EQ(w.candidates.x_ref.size(), n);
  w.skin_fraction = 0;
  ++w.storage_generation;  // as a re-sort does: the lists built with skins end here
  for (int step = 0; step < 5; ++step) {
    for (std::size_t i = 0; i < n; ++i) w.fluid.x[i] += 1e-5 * Vec<3>(unit(rng), unit(rng), unit(rng));
    const std::uint64_t before = w.neighbor_rebuilds;
    update_neighbors(w);
    EXPECT_EQ(w.neighbor_rebuilds, before + 1) << "no skin: every step is a grid search";
    ASSERT_NO_FATAL_FAILURE(expect_brute_force_lists(w, step));
    EXPECT_EQ(w.candidates.fluid.index.capacity() + w.candidates.boundary.index.capacity(), 0u);
    EXPECT_EQ(w.candidates.x_ref.capacity() + w.candidates.h_ref.capacity() + w.candidates.skin.capacity(), 0u);
  }
}

// The lists are written into their own storage, in slices guessed from the
// last build: one search and one output reused across builds whose counts jump
// up (a slice overflows: the spill path), fall, and whose point count changes
// must give the brute-force sets every time, and keep no buffer between builds.
TEST(NeighborSearch, ReusedListsStayExactWhenCountsJump) {
  NeighborSearch<3> search;
  NeighborLists fast, exact, slow;
  const struct { std::size_t n; double h_lo, h_hi; } builds[] = {
      {3000, 0.08, 0.15}, {3000, 0.08, 0.15}, {3000, 0.15, 0.3}, {3000, 0.06, 0.1}, {1200, 0.1, 0.2}, {4000, 0.08, 0.15}};
  unsigned seed = 50;
  for (const auto& b : builds) {
    VecArray<3> x;
    std::vector<Real> h;
    random_cloud<3>(b.n, b.h_lo, b.h_hi, seed++, &x, &h);
    CellGrid<3> grid;
    grid.build(x, h);
    search.find_with_exact(x, h, grid, h, true, 0.01, &fast, &exact);
    find_neighbors_brute_force<3>(x, h, x, h, true, &slow);
    expect_same_sets(exact, slow);
    EXPECT_GT(fast.total(), exact.total());
    EXPECT_LE(search.heap_bytes(), 1024u) << "a spilled buffer must be freed after its build";
  }
}

}  // namespace
}  // namespace vslsph
