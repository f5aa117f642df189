#include "sim/kernels.h"

namespace vslsph {

bool parse_kernel_kind(std::string_view name, KernelKind* out) {
  if (name == "cubic_spline") {
    *out = KernelKind::kCubicSpline;
    return true;
  }
  if (name == "wendland_c2") {
    *out = KernelKind::kWendlandC2;
    return true;
  }
  return false;
}

const char* kernel_kind_name(KernelKind kind) {
  return kind == KernelKind::kCubicSpline ? "cubic_spline" : "wendland_c2";
}

}  // namespace vslsph
