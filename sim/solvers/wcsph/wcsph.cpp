#include "sim/solvers/wcsph/wcsph.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "sim/sph_ops.h"

namespace vslsph {

Real reference_speed(const Scene& scene) {
  const std::size_t dims = scene.gravity.size();
  Real g2 = 0;
  for (Real g : scene.gravity) g2 += g * g;
  const Real g_norm = std::sqrt(g2);
  // Height above the domain's lowest point, measured against gravity, whichever
  // axis it points along (up = -g / |g|).
  auto up_of = [&](const std::vector<Real>& x) {
    Real h = 0;
    for (std::size_t d = 0; d < dims; ++d) h -= x[d] * scene.gravity[d] / g_norm;
    return h;
  };
  auto lowest_corner = [&](const BoxDesc& box) {
    std::vector<Real> c(dims);
    for (std::size_t d = 0; d < dims; ++d) c[d] = scene.gravity[d] < 0 ? box.min[d] : box.max[d];
    return c;
  };
  auto highest_corner = [&](const BoxDesc& box) {
    std::vector<Real> c(dims);
    for (std::size_t d = 0; d < dims; ++d) c[d] = scene.gravity[d] < 0 ? box.max[d] : box.min[d];
    return c;
  };
  auto speed = [](const std::vector<Real>& v) {
    Real v2 = 0;
    for (Real c : v) v2 += c * c;
    return std::sqrt(v2);
  };
  Real height = 0, v_max = 0;
  const Real floor = g_norm > 0 ? up_of(lowest_corner(scene.domain)) : 0;
  for (const FluidBlockDesc& block : scene.fluid) {
    if (g_norm > 0) height = std::max(height, up_of(highest_corner(block.box)) - floor);
    v_max = std::max(v_max, speed(block.velocity));
  }
  for (const EmitterDesc& e : scene.emitters) {
    if (g_norm > 0) height = std::max(height, up_of(e.position) - floor);
    v_max = std::max(v_max, e.speed_m_s);
  }
  // The fastest flow: free fall from the highest fluid, or an initial or inflow speed.
  return std::max(std::sqrt(2 * g_norm * height), v_max);
}

Real default_speed_of_sound(const Scene& scene) { return std::max(Real(10) * reference_speed(scene), Real(1)); }

namespace {
Real unclamped_pressure(const EquationOfState& eos, Real rho) {
  const Real ratio = rho / eos.rest_density;
  return eos.kind == EquationOfState::Kind::kTait ? eos.stiffness * (std::pow(ratio, eos.exponent) - 1)
                                                  : eos.stiffness * (ratio - 1);
}
}  // namespace

Real EquationOfState::pressure(Real rho) const { return clamp(unclamped_pressure(*this, rho)); }

Real EquationOfState::pressure(Real rho, Real spacing_ratio) const {
  const Real p = unclamped_pressure(*this, rho);
  if (tension_form == TensionForm::kUniform || !clamp_negative || p >= 0) return clamp(p);
  // Tension only for stretching the spacing shows: none for a particle whose two nearest
  // neighbours are at or inside the rest spacing on average, however low its kernel sum;
  // a ramp, not a step, so that a spacing jittering about s does not switch the whole limit
  // on and off from step to step (measured to pump energy into the pouring tank's pool).
  const Real share = std::clamp((spacing_ratio - 1) / tension_stretch, Real(0), Real(1));
  return std::max(p, -tension_limit * share);
}

template <int D>
void compute_pressures(World<D>& w, const EquationOfState& eos) {
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  if (eos.tension_form == EquationOfState::TensionForm::kUniform) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) f.p[i] = eos.pressure(f.rho[i]);
    return;
  }
  if (w.near_spacing_m.size() != f.size())
    throw std::logic_error("compute_pressures: \"stretched\" needs the density pass's near spacings");
  const Real* spacing = w.near_spacing_m.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) f.p[i] = eos.pressure(f.rho[i], spacing[i] / eos.rest_spacing);
}

Real EquationOfState::clamp(Real p) const { return clamp_negative ? std::max(p, Real(0) - tension_limit) : p; }

Real EquationOfState::density(Real p) const {
  if (kind == Kind::kTait) return rest_density * std::pow(std::max(p / stiffness + 1, Real(0)), 1 / exponent);
  return rest_density * (1 + p / stiffness);
}

BoundaryPressure read_boundary_pressure(JsonObject& params) {
  return params.choice("boundary_pressure", "akinci", {"akinci", "adami"}) == "adami" ? BoundaryPressure::kAdami
                                                                                      : BoundaryPressure::kAkinci;
}

template <int D>
void adami_boundary_term(const World<D>& w, const EquationOfState& eos, std::vector<Real>* term) {
  const FluidParticles<D>& f = w.fluid;
  const BoundaryParticles<D>& b = w.boundary;
  std::vector<Real> num(b.size(), Real(0)), den(b.size(), Real(0));
  const NeighborLists& nb = w.boundary_neighbors;
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Index k = nb.index[e];
      const Vec<D> x_bf = b.x[k] - f.x[i];
      const Real wk = w.kernel.pair_value(x_bf.norm(), f.h[i], b.h[k]);
      num[k] += wk * (f.p[i] + f.rho[i] * w.gravity.dot(x_bf));
      den[k] += wk;
    }
  }
  term->assign(b.size(), Real(0));
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!(den[k] > 0)) continue;
    // The same bound as the fluid's EOS: a wall pulls no harder than fluid would.
    const Real p = eos.clamp(num[k] / den[k]);
    const Real rho = eos.density(p);
    (*term)[k] = rho > 0 ? p / (rho * rho) : Real(0);
  }
}

Real tension_pressure_scale(const Scene& scene) {
  const Real u = reference_speed(scene);
  return Real(0.5) * scene.rest_density * u * u;
}

namespace {

// "tension_limit": a number in Pa, or {"fraction": f}, f times tension_pressure_scale.
Real read_tension_limit(JsonObject& params, const Scene& scene) {
  if (!params.has("tension_limit")) return 0;
  const nlohmann::json& v = params.raw("tension_limit");
  if (v.is_number()) return params.positive("tension_limit", 0, true);
  if (!v.is_object())
    params.fail("tension_limit", "expected a number >= 0 (Pa) or {\"fraction\": f} (f >= 0, of rho0 U^2 / 2), got " +
                                     json_type_name(v));
  JsonObject o = params.object("tension_limit");
  if (!o.has("fraction"))
    o.fail("fraction", "missing (expected a number >= 0: the limit as a fraction of rho0 U^2 / 2, U the scene's "
                       "reference speed)");
  const Real fraction = o.positive("fraction", 0, true);
  o.finish();
  const Real scale = tension_pressure_scale(scene);
  if (fraction > 0 && !(scale > 0))
    o.fail("fraction", "the scene has no flow speed to scale by (no gravity, no initial or inflow speed); "
                       "give tension_limit in Pa");
  const Real limit = fraction * scale;
  if (!std::isfinite(limit)) o.fail("fraction", "too large: fraction x rho0 U^2 / 2 is not a finite pressure");
  return limit;
}

}  // namespace

EquationOfState EquationOfState::read(JsonObject& params, const Scene& scene, const char* default_kind) {
  EquationOfState eos;
  eos.rest_density = scene.rest_density;
  eos.rest_spacing = scene.spacing();
  eos.kind = params.choice("eos", default_kind, {"tait", "linear"}) == "tait" ? Kind::kTait : Kind::kLinear;
  eos.exponent = params.positive("exponent", 7);
  if (eos.kind == Kind::kLinear) {
    if (params.has("exponent")) params.fail("exponent", "only the Tait equation of state has an exponent");
    eos.exponent = 1;
  }
  eos.clamp_negative = params.boolean("clamp_negative_pressure", true);
  eos.tension_limit = read_tension_limit(params, scene);
  eos.tension_form = params.choice("tension_form", "uniform", {"uniform", "stretched"}) == "stretched"
                         ? TensionForm::kStretched
                         : TensionForm::kUniform;
  if (params.has("tension_stretch") && eos.tension_form != TensionForm::kStretched)
    params.fail("tension_stretch", "only \"tension_form\": \"stretched\" has a stretch");
  eos.tension_stretch = params.positive("tension_stretch", 1);
  if (!(eos.tension_stretch > 0)) params.fail("tension_stretch", "expected a number > 0 (a stretch d / s - 1)");
  if (!eos.clamp_negative && eos.tension_limit > 0)
    params.fail("tension_limit", "bounds the clamp; it needs \"clamp_negative_pressure\": true");
  if (params.has("stiffness") && params.has("speed_of_sound"))
    params.fail("stiffness", "give either stiffness (Pa) or speed_of_sound (m/s), not both");
  // dp/drho at rest = stiffness * exponent / rho0 = c^2.
  if (params.has("stiffness")) {
    eos.stiffness = params.required_positive("stiffness");
    eos.speed_of_sound = std::sqrt(eos.stiffness * eos.exponent / eos.rest_density);
  } else {
    eos.speed_of_sound = params.positive("speed_of_sound", default_speed_of_sound(scene));
    eos.stiffness = eos.rest_density * eos.speed_of_sound * eos.speed_of_sound / eos.exponent;
  }
  return eos;
}

template <int D>
void add_pressure_acceleration(World<D>& w, const std::vector<Real>* boundary_term) {
  FluidParticles<D>& f = w.fluid;
  const std::ptrdiff_t n = std::ptrdiff_t(f.size());
  std::vector<Real>& dp = w.scratch;
  dp.resize(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) dp[i] = f.p[i] / (f.rho[i] * f.rho[i]);
  // Kernel gradients come from the factors compute_density cached for this step.
  assert(!w.fluid_factors_derived && "after compute_density only: read fluid_grad_factors otherwise");
  const PairFactor* fluid_factor = w.fluid_grad_factor.data();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec<D> ai = Vec<D>::Zero();
    const Vec<D> xi = f.x[i];
    for (Index e = w.fluid_neighbors.offset[i]; e < w.fluid_neighbors.offset[i + 1]; ++e) {
      const Index j = w.fluid_neighbors.index[e];
      ai -= (f.mass[j] * (dp[i] + dp[j]) * fluid_factor[e]) * (xi - f.x[j]);
    }
    if (boundary_term) {
      const NeighborLists& nb = w.boundary_neighbors;
      for (Index e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
        const Index k = nb.index[e];
        ai -= (w.rest_density * w.boundary.volume[k] * (dp[i] + (*boundary_term)[k]) * w.boundary_grad_factor[e]) *
              (xi - w.boundary.x[k]);
      }
    } else if (dp[i] != 0) {
      ai -= (w.rest_density * dp[i]) * boundary_volume_gradient(w, std::size_t(i));
    }
    f.a[i] += ai;
  }
}

template <int D>
Wcsph<D>::Wcsph(JsonObject& params, const Scene& scene)
    : eos_(EquationOfState::read(params, scene, "tait")),
      boundary_pressure_(read_boundary_pressure(params)),
      density_(DensityScheme::read(params, boundary_pressure_ == BoundaryPressure::kAdami)) {
  this->variable_h_ = VariableSmoothingLength<D>::read_optional(params);
  // The integrated density is already at the new positions: nothing to predict.
  if (this->variable_h_ && density_.scheme().continuity) this->variable_h_->read_current_density();
}

template <int D>
StepReport Wcsph<D>::step(World<D>& w, Real dt_limit_s) {
  if (this->variable_h_) this->variable_h_->update(w);
  update_neighbors(w);
  w.track_near_spacing = eos_.tension_form == EquationOfState::TensionForm::kStretched;
  density_.save(w);
  compute_density(w);
  density_.restore(w);
  compute_pressures(w, eos_);
  compute_nonpressure_acceleration(w);
  const bool adami = boundary_pressure_ == BoundaryPressure::kAdami;
  if (adami) adami_boundary_term(w, eos_, &boundary_term_);
  add_pressure_acceleration(w, adami ? &boundary_term_ : nullptr);
  StepReport report;
  report.dt_s = cfl_time_step(w, eos_.speed_of_sound, dt_limit_s);
  density_.advance(w, report.dt_s, eos_.speed_of_sound);
  if (this->variable_h_) this->variable_h_->predict_density(w, report.dt_s);
  integrate_symplectic_euler(w, report.dt_s);
  return report;
}

template void compute_pressures<2>(World<2>&, const EquationOfState&);
template void compute_pressures<3>(World<3>&, const EquationOfState&);
template void add_pressure_acceleration<2>(World<2>&, const std::vector<Real>*);
template void add_pressure_acceleration<3>(World<3>&, const std::vector<Real>*);
template void adami_boundary_term<2>(const World<2>&, const EquationOfState&, std::vector<Real>*);
template void adami_boundary_term<3>(const World<3>&, const EquationOfState&, std::vector<Real>*);
template class Wcsph<2>;
template class Wcsph<3>;

}  // namespace vslsph
