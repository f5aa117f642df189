// The 3D shear-wave checks of the viscosity models (2D in tests/effects/viscosity_test.cpp): 32^3 particles,
// too slow for the fast set. Label slow: `cd build && ctest -L slow -R Viscosity3D`.
#include <gtest/gtest.h>

#include "tests/effects/viscosity_checks.h"

namespace vslsph {
namespace {

using namespace viscosity_checks;

TEST(Viscosity3D, StandardShearWaveDecaysAtNu) { check_standard<3>(32); }
TEST(Viscosity3D, Weiler2018ShearWaveDecaysAtNu) { check_weiler<3>(32); }
TEST(Viscosity3D, XsphShearWaveDecaysAtItsEffectiveNu) { check_xsph<3>(0.05, 2e-3, 32); }

}  // namespace
}  // namespace vslsph
