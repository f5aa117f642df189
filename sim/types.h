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

using Index = std::uint32_t;

/// pi, spelled once.
inline constexpr Real kPi = Real(3.14159265358979323846);

}  // namespace vslsph
