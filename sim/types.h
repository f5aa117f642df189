#pragma once
// Basic numeric types shared by the whole simulator. SI units everywhere:
// metres, seconds, kilograms, kg/m^3 (kg/m^2 in 2D), pascals.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vslsph {

/// The one floating-point type of the simulator. Double keeps resumed runs and
/// conservation tests exact to round-off; no fast-math anywhere in sim/.
using Real = double;

/// A point or vector in D dimensions (D = 2 or 3).
template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;

template <int D>
using VecArray = std::vector<Vec<D>>;

/// The coordinates of a VecArray as one array, D Reals per point (Vec<D> has
/// no padding), for loops that gather by index; null when it is empty (a fluid
/// before its emitter starts: data()->data() would call through null).
template <int D>
const Real* coordinates(const VecArray<D>& v) {
  return v.empty() ? nullptr : v.data()->data();
}

using Index = std::uint32_t;

/// Heap bytes a vector keeps (its capacity, not its size): what it holds
/// resident after its largest use, for the memory accounts (Simulation::memory_use).
template <typename T, typename Allocator>
std::size_t heap_bytes(const std::vector<T, Allocator>& values) {
  return values.capacity() * sizeof(T);
}

/// Resizes values to n; when that must grow the capacity, to n plus an eighth,
/// not to twice the old size as std::vector's own growth does. For the arrays
/// sized by the neighbour count, which creep up by a few per cent in a splash:
/// doubling would keep up to half of a large array unused.
template <typename T, typename Allocator>
void resize_with_slack(std::vector<T, Allocator>& values, std::size_t n) {
  if (n > values.capacity()) values.reserve(n + n / 8);
  values.resize(n);
}

/// pi, spelled once.
inline constexpr Real kPi = Real(3.14159265358979323846);


}  // namespace vslsph
