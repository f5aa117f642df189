#include "sim/mesh/mesh_query.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vslsph {
namespace {

// Grid index of a coordinate given in cells, clamped to [0, hi] before the
// conversion: a float-to-integer cast out of range (or of NaN) is undefined,
// and a mesh of absurd proportions (a scale like [1e300, 1e-300, 1e-300]) or
// a query point far from a tiny grid reaches it. Truncation is floor here, q > 0.
long cell_index(Real q, long hi) {
  if (!(q > 0)) return 0;
  return q < Real(hi) ? long(q) : hi;
}

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const Real denom = va + vb + vc;
  if (!(denom > 0)) return a;  // degenerate triangle
  return a + ab * (vb / denom) + ac * (vc / denom);
}

MeshQuery::MeshQuery(const TriMesh& mesh) : mesh_(&mesh) {
  lower_ = mesh.lower();
  upper_ = mesh.upper();
  const Real size = std::max((upper_ - lower_).norm(), Real(1e-12));
  perturb_ = Real(1e-7) * size;
  for (int a = 0; a < 3; ++a) build_grid2(&rays_[a], a);
  build_grid3();
}

void MeshQuery::build_grid2(Grid2* g, int axis) {
  g->axis = axis;
  g->u = (axis + 1) % 3;
  g->v = (axis + 2) % 3;
  const Real eu = upper_[g->u] - lower_[g->u], ev = upper_[g->v] - lower_[g->v];
  const Real n = std::max<Real>(1, Real(mesh_->triangle_count()));
  // About one cell per triangle over the projected box.
  g->cell = std::max(std::sqrt(std::max(eu * ev, Real(1e-24)) / n), std::max(eu, ev) / 2048);
  if (!(g->cell > 0)) g->cell = 1;
  g->origin_u = lower_[g->u] - g->cell;
  g->origin_v = lower_[g->v] - g->cell;
  g->nu = cell_index(eu / g->cell, 2048) + 3;  // at most 2048 by the choice of cell
  g->nv = cell_index(ev / g->cell, 2048) + 3;
  std::vector<Index> count(std::size_t(g->nu * g->nv) + 1, 0);
  auto cell_range = [&](const std::array<Index, 3>& t, long* u0, long* u1, long* v0, long* v1) {
    Real lu = std::numeric_limits<Real>::max(), hu = -lu, lv = lu, hv = -lu;
    for (Index k : t) {
      const Vec3& p = mesh_->vertices[k];
      lu = std::min(lu, p[g->u]);
      hu = std::max(hu, p[g->u]);
      lv = std::min(lv, p[g->v]);
      hv = std::max(hv, p[g->v]);
    }
    *u0 = cell_index((lu - perturb_ - g->origin_u) / g->cell, g->nu - 1);
    *u1 = cell_index((hu + perturb_ - g->origin_u) / g->cell, g->nu - 1);
    *v0 = cell_index((lv - perturb_ - g->origin_v) / g->cell, g->nv - 1);
    *v1 = cell_index((hv + perturb_ - g->origin_v) / g->cell, g->nv - 1);
  };
  for (const auto& t : mesh_->triangles) {
    long u0, u1, v0, v1;
    cell_range(t, &u0, &u1, &v0, &v1);
    for (long v = v0; v <= v1; ++v)
      for (long u = u0; u <= u1; ++u) ++count[std::size_t(v * g->nu + u) + 1];
  }
  for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  g->start = count;
  g->items.resize(count.back());
  std::vector<Index> fill(count.begin(), count.end() - 1);
  for (std::size_t ti = 0; ti < mesh_->triangles.size(); ++ti) {
    long u0, u1, v0, v1;
    cell_range(mesh_->triangles[ti], &u0, &u1, &v0, &v1);
    for (long v = v0; v <= v1; ++v)
      for (long u = u0; u <= u1; ++u) g->items[fill[std::size_t(v * g->nu + u)]++] = Index(ti);
  }
}

void MeshQuery::build_grid3() {
  const Vec3 ext = (upper_ - lower_).cwiseMax(Vec3::Constant(1e-12));
  const Real n = std::max<Real>(1, Real(mesh_->triangle_count()));
  // About one triangle per cell on the surface: cell ~ sqrt(area / n), at least
  // 1/256 of the largest extent.
  cell3_ = std::max(std::sqrt(std::max(mesh_->area(), Real(1e-24)) / n), ext.maxCoeff() / 256);
  origin3_ = lower_ - Vec3::Constant(cell3_);
  for (int d = 0; d < 3; ++d)
    dims3_[d] = cell_index(ext[d] / cell3_, 256) + 3;  // at most 256 by the choice of cell
  std::vector<Index> count(std::size_t(dims3_.prod()) + 1, 0);
  auto range = [&](const std::array<Index, 3>& t, Eigen::Matrix<long, 3, 1>* lo, Eigen::Matrix<long, 3, 1>* hi) {
    Vec3 a = mesh_->vertices[t[0]], b = a;
    for (Index k : t) {
      a = a.cwiseMin(mesh_->vertices[k]);
      b = b.cwiseMax(mesh_->vertices[k]);
    }
    for (int d = 0; d < 3; ++d) {
      (*lo)[d] = cell_index((a[d] - origin3_[d]) / cell3_, dims3_[d] - 1);
      (*hi)[d] = cell_index((b[d] - origin3_[d]) / cell3_, dims3_[d] - 1);
    }
  };
  auto each_cell = [&](const std::array<Index, 3>& t, auto&& f) {
    Eigen::Matrix<long, 3, 1> lo, hi;
    range(t, &lo, &hi);
    for (long z = lo[2]; z <= hi[2]; ++z)
      for (long y = lo[1]; y <= hi[1]; ++y)
        for (long x = lo[0]; x <= hi[0]; ++x) f(std::size_t((z * dims3_[1] + y) * dims3_[0] + x));
  };
  for (const auto& t : mesh_->triangles) each_cell(t, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  start3_ = count;
  items3_.resize(count.back());
  std::vector<Index> fill(count.begin(), count.end() - 1);
  for (std::size_t ti = 0; ti < mesh_->triangles.size(); ++ti)
    each_cell(mesh_->triangles[ti], [&](std::size_t c) { items3_[fill[c]++] = Index(ti); });
}

bool MeshQuery::ray_parity(const Vec3& x, int axis) const {
  const Grid2& g = rays_[axis];
  // Fixed transverse perturbation (see the header).
  const Real qu = x[g.u] + perturb_ * Real(0.5773502691896258);
  const Real qv = x[g.v] + perturb_ * Real(0.3141592653589793);
  const Real fu = std::floor((qu - g.origin_u) / g.cell), fv = std::floor((qv - g.origin_v) / g.cell);
  if (!(fu >= 0 && fv >= 0 && fu < Real(g.nu) && fv < Real(g.nv)))
    return false;  // before the cast: see cell_index
  const long cu = long(fu), cv = long(fv);
  const std::size_t c = std::size_t(cv * g.nu + cu);
  bool odd = false;
  for (Index k = g.start[c]; k < g.start[c + 1]; ++k) {
    const auto& t = mesh_->triangles[g.items[k]];
    const Vec3& p0 = mesh_->vertices[t[0]];
    const Vec3& p1 = mesh_->vertices[t[1]];
    const Vec3& p2 = mesh_->vertices[t[2]];
    auto edge = [&](const Vec3& a, const Vec3& b) {
      return (b[g.u] - a[g.u]) * (qv - a[g.v]) - (b[g.v] - a[g.v]) * (qu - a[g.u]);
    };
    const Real w0 = edge(p1, p2), w1 = edge(p2, p0), w2 = edge(p0, p1);
    const bool pos = w0 > 0 && w1 > 0 && w2 > 0;
    const bool neg = w0 < 0 && w1 < 0 && w2 < 0;
    if (!pos && !neg) continue;
    const Real area = w0 + w1 + w2;
    const Real hit = (w0 * p0[axis] + w1 * p1[axis] + w2 * p2[axis]) / area;
    if (hit > x[axis]) odd = !odd;
  }
  return odd;
}

bool MeshQuery::inside(const Vec3& x) const {
  if ((x.array() < lower_.array()).any() || (x.array() > upper_.array()).any()) return false;
  const int votes = int(ray_parity(x, 0)) + int(ray_parity(x, 1)) + int(ray_parity(x, 2));
  return votes >= 2;
}

bool MeshQuery::closest_point(const Vec3& x, Real max_distance, Vec3* out, std::size_t* triangle) const {
  Eigen::Matrix<long, 3, 1> lo, hi;
  for (int d = 0; d < 3; ++d) {
    const Real a = (x[d] - max_distance - origin3_[d]) / cell3_;
    const Real b = (x[d] + max_distance - origin3_[d]) / cell3_;
    if (b < 0 || a >= Real(dims3_[d])) return false;
    lo[d] = cell_index(a, dims3_[d] - 1);
    hi[d] = cell_index(b, dims3_[d] - 1);
  }
  Real best = max_distance * max_distance;
  bool found = false;
  for (long z = lo[2]; z <= hi[2]; ++z)
    for (long y = lo[1]; y <= hi[1]; ++y)
      for (long xc = lo[0]; xc <= hi[0]; ++xc) {
        const std::size_t c = std::size_t((z * dims3_[1] + y) * dims3_[0] + xc);
        for (Index k = start3_[c]; k < start3_[c + 1]; ++k) {
          const auto& t = mesh_->triangles[items3_[k]];
          const Vec3 q = closest_point_on_triangle(x, mesh_->vertices[t[0]], mesh_->vertices[t[1]],
                                                   mesh_->vertices[t[2]]);
          const Real d2 = (q - x).squaredNorm();
          if (d2 < best) {
            best = d2;
            *out = q;
            if (triangle) *triangle = items3_[k];
            found = true;
          }
        }
      }
  return found;
}

bool MeshQuery::segment_hit(const Vec3& a, const Vec3& b, Real* t_out, Vec3* normal) const {
  const Vec3 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  if ((hi.array() < lower_.array()).any() || (lo.array() > upper_.array()).any()) return false;
  Eigen::Matrix<long, 3, 1> c0, c1;
  for (int d = 0; d < 3; ++d) {
    c0[d] = cell_index((lo[d] - origin3_[d]) / cell3_, dims3_[d] - 1);
    c1[d] = cell_index((hi[d] - origin3_[d]) / cell3_, dims3_[d] - 1);
  }
  const Vec3 dir = b - a;
  Real best = std::numeric_limits<Real>::infinity();
  for (long z = c0[2]; z <= c1[2]; ++z)
    for (long y = c0[1]; y <= c1[1]; ++y)
      for (long x = c0[0]; x <= c1[0]; ++x) {
        const std::size_t c = std::size_t((z * dims3_[1] + y) * dims3_[0] + x);
        for (Index k = start3_[c]; k < start3_[c + 1]; ++k) {
          // Moller and Trumbore 1997, two-sided.
          const auto& tri = mesh_->triangles[items3_[k]];
          const Vec3& p0 = mesh_->vertices[tri[0]];
          const Vec3 e1 = mesh_->vertices[tri[1]] - p0, e2 = mesh_->vertices[tri[2]] - p0;
          const Vec3 pv = dir.cross(e2);
          const Real det = e1.dot(pv);
          if (std::abs(det) < Real(1e-300)) continue;
          const Real inv = 1 / det;
          const Vec3 tv = a - p0;
          const Real u = tv.dot(pv) * inv;
          if (u < 0 || u > 1) continue;
          const Vec3 qv = tv.cross(e1);
          const Real v = dir.dot(qv) * inv;
          if (v < 0 || u + v > 1) continue;
          const Real t = e2.dot(qv) * inv;
          if (t < 0 || t > 1 || t >= best) continue;
          best = t;
          *normal = e1.cross(e2).normalized();
        }
      }
  if (!std::isfinite(best)) return false;
  *t_out = best;
  return true;
}

Real MeshQuery::distance(const Vec3& x, Real max_distance) const {
  Vec3 q;
  return closest_point(x, max_distance, &q) ? (q - x).norm() : max_distance;
}

}  // namespace vslsph
