// "dynamic_stall": OpenFAST UnsteadyAero's UAMod 4 (hgm), 5 (hgm_vortex) or 6 (oye) on the aerofoil table
// (MODEL 11.2; DynamicStallModel in cyclo/rotor/dynamic_stall.h), marched to its periodic state inside one
// evaluate(). Per sample (table_support.h for Re, a0, s, alpha_c):
//
//   inputs    alpha_34 = s (alpha - alpha_c), V, omega = d(alpha_mid)/dt (the rate MODEL 4.2's apparent mass
//             uses), alpha_ac = s (quarter-chord angle, curvature part left out likewise), Re
//   model     the formulation's states with MODEL 4.2's Wagner coefficients (Jones: alpha_E is the attached
//             model's), ModelOptions::dynamic_stall's time constants and f_st construction, the indicial
//             integrator (exact exponential steps, unconditionally stable) and OpenFAST's cutout blend
//   camber    C_L += f a0 alpha_cE (hgm, oye; hgm_vortex: f C_n,alpha alpha_cE cos(alpha_ac)), with alpha_cE the
//             Wagner lag of s alpha_c (oye: s alpha_c, it has no shed wake) and f the separation state
//             (blended towards f_st(alpha_E) with the outputs where the cutout blends)
//   C_D = C_D,model + C_L^2 / (pi AR);  C_M = C_M,model (quarter chord) moved to the pitch axis
//
// Periodic state: hgm and oye take the closed form (DynamicStallModel::periodic_states, 0 revolutions) where it
// is exact, i.e. no sample in the cutout blend (DynamicStallSettings::closed_form, on); otherwise
// periodic_solution() marches from the closed-form start, revolution after revolution until no
// sample's C_L, C_D or C_M changes by more than ModelOptions::dynamic_stall.periodic_tolerance; the
// revolutions and the last change go to the statistics (converged = false at max_revolutions). Jets carry
// their derivatives through the march. With hold_attached and unsteady_drag off, hgm on a linear table is
// "attached" to round-off (MODEL 11.6 invariant 8). Trace channels: "alpha_e", "alpha_table", "f",
// "cl_circulatory", "cl_separated", "cl_vortex", "cl_apparent_mass", "reynolds" (the parts are of C_L; for
// hgm_vortex the C_n parts times cos(alpha_ac), and none of them carry the cutout blend).
#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "cyclo/rotor/dynamic_stall.h"
#include "cyclo/rotor/indicial.h"
#include "cyclo/rotor/registry.h"
#include "table_support.h"

namespace cyclo::rotor {
namespace {

using table_support::TableSetup;

DynamicStallOptions options_of(const DynamicStallSettings& s) {
  DynamicStallOptions o;
  o.formulation = s.formulation;
  o.construction = s.f_st;
  o.integrator = DynamicStallIntegrator::indicial;
  o.T_f0 = s.t_f0, o.T_p = s.t_p, o.T_V0 = s.t_v0, o.T_VL = s.t_vl;
  o.wagner = kJonesWagner;
  o.hold_attached = s.hold_attached;
  o.unsteady_drag = s.unsteady_drag;
  return o;
}

// Shared by every scalar's instance and every model with the same aerofoil, chord and settings.
struct ModelKey {
  double chord_m;
  DynamicStallSettings settings;
  bool operator==(const ModelKey&) const = default;
};
std::shared_ptr<const DynamicStallModel> model_of(const std::shared_ptr<const Aerofoil>& a, double chord_m,
                                                  const DynamicStallSettings& s) {
  static table_support::SharedDerived<DynamicStallModel, ModelKey> cache;
  return cache.get(a, ModelKey{chord_m, s}, [&] { return std::make_shared<const DynamicStallModel>(*a, chord_m, options_of(s)); });
}

template <typename T>
class DynamicStallAerodynamics final : public BladeAerodynamics<T> {
 public:
  explicit DynamicStallAerodynamics(const ModelContext& ctx)
      : setup_(TableSetup::of(ctx)), omega_(ctx.omega_rad_s), settings_(ctx.performance_case.model.dynamic_stall) {
    try {
      model_ = model_of(table_support::aerofoil_of(ctx), setup_.chord_m, settings_);
    } catch (const AerofoilError& e) {
      throw std::invalid_argument(std::string("rotor.aerofoil: ") + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("model.dynamic_stall: ") + e.what());
    }
  }

  FlowNeeds needs() const override {
    return {.mid_chord_rate = true, .pitch_axis_velocity = true, .curvature = setup_.virtual_camber};
  }

  void evaluate(const BladeFlow<T>& f, bool trace, SectionCoefficients<T>* out) const override {
    using std::cos;
    const int n = f.samples;
    const auto form = settings_.formulation;
    // The prepared inputs and the solution (about 100 and 70 kB at 360 samples) in per-thread buffers for
    // double, the inflow iterations' hot path: allocated afresh each call they were mapped and faulted in
    // page by page (a quarter of the time). Jets use their own.
    struct Buffers {
      std::vector<PreparedInput<T>> q;
      PeriodicSolution<T> sol;
    };
    Buffers own;
    Buffers* buffers = &own;
    if constexpr (std::is_same_v<T, double>) {
      thread_local Buffers mine;
      buffers = &mine;
    }
    std::vector<PreparedInput<T>>& q = buffers->q;
    q.clear();
    q.reserve(n);
    std::vector<DynamicStallInput<T>> u(n);
    std::vector<T> scale(n), slope(n), camber_in;
    if (setup_.virtual_camber) camber_in.resize(n);
    for (int j = 0; j < n; ++j) {
      const T re = setup_.reynolds_at(f.speed[j]);
      const UaParametersAt<T> p = model_->tables().parameters(re);
      slope[j] = uses_normal_force(form) ? p.c_nalpha : p.c_lalpha;
      scale[j] = setup_.lifting_line(p.c_lalpha);
      const T a = setup_.virtual_camber ? T(f.alpha[j] - f.alpha_curvature[j]) : f.alpha[j];
      if (setup_.virtual_camber) camber_in[j] = scale[j] * f.alpha_curvature[j];
      u[j].alpha_34_rad = scale[j] * a;
      u[j].speed_m_s = f.speed[j];
      u[j].pitch_rate_rad_s = f.dalpha_mid[j];
      u[j].alpha_ac_rad = scale[j] * table_support::quarter_chord_alpha(f, j, setup_, omega_);
      u[j].reynolds = re;
      q.push_back(model_->prepare(u[j], p));  // the parameters looked up once per sample
    }
    std::vector<T> camber_e;
    if (setup_.virtual_camber) {
      camber_e = camber_in;
      if (form != DynamicStallFormulation::oye) periodic_effective_alpha<T>(camber_in, f.ds, camber_e, kJonesWagner);
    }
    const std::vector<double> dt(n, f.dt_s);
    PeriodicSolution<T>& sol = buffers->sol;
    periodic_solution<T>(*model_, std::span<const PreparedInput<T>>(q), dt,
                         PeriodicOptions{settings_.periodic_tolerance, settings_.max_revolutions, settings_.closed_form},
                         &sol);
    out->cl.resize(n), out->cd.resize(n), out->cm.resize(n);
    std::vector<double> sep_d(n), at_d(n);
    std::vector<T> sep, camber_lift(n, T(0.0)), cosa(n, T(1.0));
    int clamped = 0;
    const double induced = 1.0 / (kPi * setup_.aspect_ratio);
    for (int j = 0; j < n; ++j) {
      const DynamicStallOutput<T>& y = sol.outputs[j];
      if (y.reynolds_clamped != 0) ++clamped;
      if (uses_normal_force(form)) cosa[j] = cos(u[j].alpha_ac_rad);
      T cl = y.cl;
      // The separation the camber lift sees: the state, blended like the outputs where the cutout blends.
      const T fc = settings_.hold_attached ? T(1.0) : T(y.ua_weight * y.f + (1.0 - y.ua_weight) * y.f_st_alpha_e);
      if (setup_.virtual_camber) camber_lift[j] = fc * slope[j] * camber_e[j] * cosa[j], cl += camber_lift[j];
      const T cd = y.cd + induced * cl * cl;
      out->cl[j] = cl;
      out->cd[j] = cd;
      out->cm[j] = y.cm + setup_.moment_arm * (cl * f.cos_alpha[j] + cd * f.sin_alpha[j]);
      sep_d[j] = value(y.f);
      at_d[j] = value(y.alpha_e_rad);
    }
    out->statistics.revolutions = sol.revolutions;
    out->statistics.periodicity_residual = sol.residual;
    out->statistics.converged = sol.converged;
    out->statistics.reynolds_clamped_samples = clamped;
    if (f.grid && f.grid->offset_rad == 0.0) out->statistics.stall = table_support::summarise_stall(f, sep_d, at_d);
    if (trace) {
      using table_support::channel;
      std::vector<T> ae(n), at(n), fv(n), circ(n), separated(n), vortex(n), am(n), re(n);
      for (int j = 0; j < n; ++j) {
        const DynamicStallOutput<T>& y = sol.outputs[j];
        at[j] = y.alpha_e_rad;
        const T ce = setup_.virtual_camber ? camber_e[j] : T(0.0);
        ae[j] = (y.alpha_e_rad + ce) / scale[j];
        fv[j] = y.f;
        circ[j] = y.circulatory * cosa[j] + camber_lift[j];
        separated[j] = y.separated * cosa[j];
        vortex[j] = y.vortex * cosa[j];
        am[j] = y.apparent_mass * cosa[j];
        re[j] = u[j].reynolds;
      }
      out->channels.push_back(channel("alpha_e", ae));
      out->channels.push_back(channel("alpha_table", at));
      out->channels.push_back(channel("f", fv));
      out->channels.push_back(channel("cl_circulatory", circ));
      out->channels.push_back(channel("cl_separated", separated));
      out->channels.push_back(channel("cl_vortex", vortex));
      out->channels.push_back(channel("cl_apparent_mass", am));
      out->channels.push_back(channel("reynolds", re));
    }
  }

 private:
  TableSetup setup_;
  double omega_ = 0.0;
  DynamicStallSettings settings_;
  std::shared_ptr<const DynamicStallModel> model_;
};

}  // namespace

void register_dynamic_stall_aerodynamics(ModelRegistry& r) {
  r.add_blade_aerodynamics<DynamicStallAerodynamics>(
      "dynamic_stall",
      "OpenFAST UnsteadyAero dynamic stall (MODEL 11.2: hgm, hgm_vortex or oye) on the aerofoil table, marched "
      "to its periodic state");
}

}  // namespace cyclo::rotor
