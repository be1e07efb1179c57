// "vortex": the whole rotor in one 2D discrete-vortex field (issue 17; vortex/rotor.h, README "The
// vortex model"), as a coupled aerodynamics model. Double only: the march (shedding decisions,
// amalgamation, a tree code) is not differentiable, so HHC uses finite differences with it.
//
// Its wake carries the induced flow, so it owns the inflow: RotorModel requires inflow "none". A
// uniform air velocity handed in (RotorModel::revolution at a prescribed inflow) is a free stream
// of the vortex field; a non-uniform field is refused.
//
// Blades: the marched wake is not exactly periodic (at large pitch not at all), so each blade keeps
// its own history (every_blade: RotorModel computes every blade grid) and the hub load is the sum of
// the four, as the vortex core's.
//
// Time steps: the march runs ModelOptions::vortex.steps_per_revolution steps (default 180, 2 deg);
// the rotor's grid (ModelOptions::steps_per_revolution, default 360) must be a multiple of it. The
// pitch of each step is the kinematics table's sample at that azimuth (HHC inputs included); the
// forces come back to the rotor's grid by trigonometric interpolation, which keeps every harmonic
// below half the march's step count (89/Rev at 180) unchanged.
//
// Forces per computed blade grid: f_c the chordwise force (leading-edge suction less lifting-line
// induced drag), f_n the normal force, m_p the moment about the pitch axis (nose-up positive), from
// the unsteady pressure integral. The loads stage then puts Q_z = R f_t (MODEL 4.3): the pitching
// moment is reported (m_p) but, as for every aerodynamics model, not in the shaft torque (the vortex
// core's own hub torque adds it; README).
//
// Trace channels (blade 1): "alpha" and "speed" are the quasi-steady three-quarter-chord flow of the
// kinematics in still air (MODEL 4.1); "cl", "cd" the force resolved about that flow on
// q = rho V^2 c S / 2 (the inverse of MODEL 4.3); "alpha_e" = Gamma_b / (pi c V), the angle whose
// quasi-steady thin-aerofoil circulation is the bound circulation; "lesp" (A0) and "lev" (1 where a
// leading-edge vortex was shed, the last revolution's).
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "cyclo/rotor/registry.h"
#include "cyclo/rotor/vortex/rotor.h"

namespace cyclo::rotor {
namespace {

// The rotor model's default LESP_crit is the vortex module's (rotor.h does not include vortex/rotor.h): tested
// (VortexAerodynamics.DefaultsAreTheVortexModulesOwn), not static_asserted, since VortexModelOptions's std::string
// member keeps it from being a literal type for every compiler (clang 14 refuses it).

// The periodic series `coarse` (n samples) at m n samples by trigonometric interpolation.
std::vector<double> refine(const std::vector<double>& coarse, int m) {
  const int n = static_cast<int>(coarse.size());
  if (m == 1) return coarse;
  const int big = n * m;
  std::vector<double> a(n / 2 + 1, 0.0), b(n / 2 + 1, 0.0);
  for (int k = 0; k <= n / 2; ++k) {
    for (int j = 0; j < n; ++j) {
      const double ang = 2.0 * kPi * k * j / n;
      a[k] += coarse[j] * std::cos(ang), b[k] += coarse[j] * std::sin(ang);
    }
    const double w = (k == 0 || 2 * k == n) ? 1.0 / n : 2.0 / n;
    a[k] *= w, b[k] *= w;
  }
  std::vector<double> out(big, 0.0);
  for (int i = 0; i < big; ++i) {
    double s = 0.0;
    for (int k = 0; k <= n / 2; ++k) {
      const double ang = 2.0 * kPi * k * i / big;
      // The Nyquist term of an even n is its cosine part only (its sine samples to zero).
      s += a[k] * std::cos(ang) + (2 * k == n ? 0.0 : b[k] * std::sin(ang));
    }
    out[i] = s;
  }
  return out;
}

class VortexAerodynamics final : public RotorAerodynamics<double> {
 public:
  explicit VortexAerodynamics(const ModelContext& ctx)
      : rotor_(ctx.performance_case.rotor), air_(ctx.performance_case.air), rpm_(ctx.performance_case.rpm),
        omega_(ctx.omega_rad_s), rho_(ctx.density_kg_m3), flow_(FlowGeometry::of(ctx)) {
    const VortexModelOptions& v = ctx.performance_case.model.vortex;
    const int n = ctx.layout.samples;
    if (n % v.steps_per_revolution != 0)
      throw std::invalid_argument("vortex: steps per revolution (" + std::to_string(n) +
                                  ") must be a multiple of the vortex steps per revolution (" +
                                  std::to_string(v.steps_per_revolution) + ")");
    factor_ = n / v.steps_per_revolution;
    o_.steps_per_revolution = v.steps_per_revolution;
    o_.min_revolutions = v.min_revolutions;
    o_.max_revolutions = v.max_revolutions;
    o_.average_revolutions = v.average_revolutions;
    o_.periodicity_tolerance = v.periodicity_tolerance;
    o_.periodicity = v.periodicity == "standard_error" ? vortex::VortexRotorOptions::Periodicity::kStandardError
                                                       : vortex::VortexRotorOptions::Periodicity::kChange;
    o_.standard_error_tolerance = v.standard_error_tolerance;
    o_.transient_revolutions = v.transient_revolutions;
    o_.lesp_critical = v.lesp_critical;
    o_.leading_edge_shedding = v.leading_edge_shedding;
    o_.finite_span = v.finite_span;
    o_.snapshot_count = v.flow_frames;
    o_.harmonic_count = ctx.performance_case.model.harmonic_count;
    o_.vibration_harmonic_count = ctx.performance_case.model.vibration_harmonic_count;
    std::string why;
    if (!o_.IsValid(&why)) throw std::invalid_argument("vortex: " + why);
  }

  void evaluate(const RotorAeroInput<double>& in, RotorForces<double>* out) const override {
    const BladeLayout& layout = in.layout;
    const int n = layout.samples, nb = static_cast<int>(layout.grids.size());
    if (!in.air.uniform)
      throw std::invalid_argument("vortex: the air velocity must be uniform (a free stream); the model's wake "
                                  "carries the induced flow");
    vortex::VortexRotorOptions o = o_;
    o.free_stream_m_s = {in.air.x, in.air.y};
    if (const MarchObserver* observer = ScopedMarchObserver::current()) o.on_revolution = *observer;
    const auto pitch = [&](int q, int j) {
      const int i = j * factor_;
      const KinematicsSample<double>* k = nullptr;
      if (layout.computed(q)) k = &in.kinematics.grids[q][i];
      else k = &in.kinematics.grids[0][(i + layout.grids[q].shift) % n];
      return PitchState<double>{std::atan2(k->sin_theta, k->cos_theta), k->dtheta_rad_s / omega_, 0.0};
    };
    const vortex::VortexRotorResult r = vortex::run_vortex_rotor(rotor_, air_, rpm_, pitch, o);
    out->grids.assign(nb, {});
    for (int q = 0; q < nb; ++q) {
      if (!layout.computed(q)) continue;
      BladeForces<double>& f = out->grids[q];
      f.f_c = refine(r.blades[q].chordwise_n, factor_);
      f.f_n = refine(r.blades[q].normal_n, factor_);
      f.m_p = refine(r.blades[q].moment_n_m, factor_);
    }
    out->statistics.revolutions = r.convergence.revolutions;
    // The model's own measure: the last change, or the standard error of the phase average.
    out->statistics.periodicity_residual = o_.periodicity == vortex::VortexRotorOptions::Periodicity::kStandardError
                                               ? r.convergence.standard_error
                                               : r.convergence.last_change;
    out->statistics.converged = r.convergence.converged;
    out->statistics.last_change = r.convergence.last_change;
    out->statistics.standard_error = r.convergence.standard_error;
    out->statistics.standard_error_ct = r.convergence.standard_error_ct;
    out->statistics.standard_error_blade_passage = r.convergence.standard_error_blade_passage;
    out->statistics.averaged_revolutions = r.convergence.averaged_revolutions;
    out->statistics.free_vortices = static_cast<long>(r.wake.free_vortices);
    {
      const std::vector<std::uint8_t>& lev = r.blades[0].lev;
      long shed = 0;
      for (std::uint8_t f : lev) shed += f ? 1 : 0;
      out->statistics.lev_fraction = lev.empty() ? 0.0 : static_cast<double>(shed) / static_cast<double>(lev.size());
    }
    if (!r.snapshots.empty())
      out->statistics.flow = std::make_shared<const std::vector<vortex::FlowSnapshot>>(r.snapshots);
    if (!in.trace) return;
    BladeFlow<double> flow;
    blade_flow<double>(flow_, layout, 0, in.kinematics.grids[0], AirField<double>::uniform_field(in.air.x, in.air.y),
                       FlowNeeds{}, &flow);
    const BladeForces<double>& f = out->grids[0];
    const std::vector<double> gamma = refine(r.blades[0].circulation_m2_s, factor_);
    const std::vector<double> lesp = refine(r.blades[0].a0, factor_);
    TraceChannel alpha{"alpha", flow.alpha}, speed{"speed", flow.speed}, cl{"cl", std::vector<double>(n)},
        cd{"cd", std::vector<double>(n)}, ae{"alpha_e", std::vector<double>(n)}, ls{"lesp", lesp},
        lev{"lev", std::vector<double>(n)};
    for (int i = 0; i < n; ++i) {
      const double q = 0.5 * rho_ * flow.speed[i] * flow.speed[i] * rotor_.chord_m * rotor_.span_m;
      cl.values[i] = (f.f_n[i] * flow.cos_alpha[i] + f.f_c[i] * flow.sin_alpha[i]) / q;
      cd.values[i] = (f.f_n[i] * flow.sin_alpha[i] - f.f_c[i] * flow.cos_alpha[i]) / q;
      ae.values[i] = gamma[i] / (kPi * rotor_.chord_m * flow.speed[i]);
      lev.values[i] = r.blades[0].lev[i / factor_];
    }
    out->trace = {std::move(alpha), std::move(speed), std::move(cl), std::move(cd), std::move(ae), std::move(ls),
                  std::move(lev)};
  }

 private:
  RotorGeometry rotor_;
  AirProperties air_;
  double rpm_ = 0, omega_ = 0, rho_ = 0;
  FlowGeometry flow_;
  int factor_ = 1;
  vortex::VortexRotorOptions o_;
};

}  // namespace

void register_vortex_aerodynamics(ModelRegistry& r) {
  r.add_rotor_aerodynamics_double<VortexAerodynamics>(
      "vortex",
      "2D discrete-vortex rotor (LDVM blades, free wake, leading-edge shedding; issue 17); double only, needs "
      "inflow \"none\"",
      {.owns_inflow = true, .every_blade = true});
}

}  // namespace cyclo::rotor
