// RotorModel: the stages of one revolution put together, and the evaluation (MODEL.md 3-7).
#include "cyclo/rotor/model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "cyclo/rotor/registry.h"
#include "cyclo/rotor/vibration.h"

namespace cyclo::rotor {
namespace {

using std::cos;
using std::sin;

}  // namespace

RotorModel::RotorModel(PerformanceCase c) : case_(std::move(c)) {
  if (auto issue = case_.validate()) throw InvalidField(std::move(*issue));
  const auto& g = case_.rotor;
  const auto& opt = case_.model;
  omega_ = case_.omega_rad_s();
  rho_ = case_.air.density_kg_m3();
  const int n = opt.steps_per_revolution;
  force_ref_ = rho_ * g.planform_area_m2() * std::pow(omega_ * g.radius_m, 2);
  power_ref_ = force_ref_ * omega_ * g.radius_m;
  trig_ = TrigTable(n);
  end_plate_power_ = opt.end_plates ? rotor::end_plate_power_w(g, case_.air, omega_) : 0.0;

  // The selected models, for every scalar each supports.
  const ModelRegistry& registry = model_registry();
  const auto aero = registry.aerodynamics(opt.aerodynamics);
  // Kinematics stage, baseline part: the blade grids and the eccentric's schedule on them.
  const PitchSchedule schedule(EccentricLinkage(g), case_.eccentricity_m, case_.eccentric_rotation_rad);
  layout_.samples = n;
  layout_.dt_s = 2.0 * kPi / (omega_ * n);
  layout_.grids.resize(g.blade_count);
  baseline_.resize(g.blade_count);
  for (int q = 0; q < g.blade_count; ++q) {
    BladeGrid& b = layout_.grids[q];
    b.offset_rad = 2.0 * kPi * q / g.blade_count;
    if (!aero->every_blade && (static_cast<long>(n) * q) % g.blade_count == 0) {
      b.shift = static_cast<int>(static_cast<long>(n) * q / g.blade_count);
      if (q > 0) continue;  // reuses blade 1's series
    }
    b.psi.resize(n), b.cos_psi.resize(n), b.sin_psi.resize(n), baseline_[q].resize(n);
    for (int j = 0; j < n; ++j) {
      const double psi = 2.0 * kPi * j / n + b.offset_rad;
      b.psi[j] = psi;
      b.cos_psi[j] = std::cos(psi);
      b.sin_psi[j] = std::sin(psi);
      baseline_[q][j] = schedule.baseline(psi);
    }
  }


  const auto inflow = registry.inflow(opt.inflow);
  if (aero->owns_inflow && opt.inflow != "none")
    throw std::invalid_argument("aerodynamics model '" + aero->name +
                                "' carries the induced flow in its own wake: the inflow model must be \"none\", got \"" +
                                opt.inflow + "\"");
  std::vector<std::shared_ptr<const LoadEntry>> extra;
  for (const auto& name : opt.extra_loads) extra.push_back(registry.load_contribution(name));
  exact_ = aero->scalars == ScalarSupport::kDoubleAndJets && inflow->scalars == ScalarSupport::kDoubleAndJets;
  for (const auto& e : extra) exact_ = exact_ && e->scalars == ScalarSupport::kDoubleAndJets;
  extra_load_names_ = opt.extra_loads;
  const ModelContext ctx{case_, layout_, omega_, rho_, force_ref_};
  auto built = [](auto p, const std::string& what) {
    if (!p) throw std::logic_error(what + " factory returned no model");
    return p;
  };
  for_each_model_scalar([&]<typename T>(std::type_identity<T>) {
    if (aero->coupled) {
      if (const auto& f = aero->rotor.get<T>()) aero_.get<T>() = built(f(ctx), "aerodynamics '" + aero->name + "'");
    } else if (const auto& f = aero->blade.get<T>()) {
      aero_.get<T>() = std::make_shared<const BladeElementRotor<T>>(ctx, f(ctx));
    }
    if (const auto& f = inflow->make.get<T>()) inflow_.get<T>() = built(f(ctx), "inflow '" + inflow->name + "'");
    // Up to the first contribution that does not support T (loads<T>() names it).
    LoadPtrs<T>& loads = extra_loads_.get<T>();
    for (const auto& e : extra) {
      const auto& f = e->make.get<T>();
      if (!f) break;
      loads.push_back(built(f(ctx), "load contribution '" + e->name + "'"));
    }
  });
}

template <typename T>
Kinematics<T> RotorModel::kinematics(std::span<const HarmonicInputT<T>> harmonics) const {
  const double w = omega_;
  Kinematics<T> k;
  k.grids.resize(layout_.grids.size());
  for (std::size_t q = 0; q < layout_.grids.size(); ++q) {
    if (!layout_.computed(q)) continue;
    const BladeGrid& b = layout_.grids[q];
    auto& out = k.grids[q];
    out.resize(b.psi.size());
    for (std::size_t j = 0; j < b.psi.size(); ++j) {
      const PitchState<T> p = add_harmonics<T>(baseline_[q][j], b.psi[j], harmonics);
      out[j] = {sin(p.theta), cos(p.theta), p.dtheta_dpsi * w, p.d2theta_dpsi2 * (w * w)};
    }
  }
  return k;
}

template <typename T>
const RotorAerodynamics<T>& RotorModel::aerodynamics_model() const {
  const auto& p = aero_.get<T>();
  if (!p) throw UnsupportedScalarError("aerodynamics", case_.model.aerodynamics, scalar_name<T>());
  return *p;
}

template <typename T>
const InflowModel<T>& RotorModel::inflow_model() const {
  const auto& p = inflow_.get<T>();
  if (!p) throw UnsupportedScalarError("inflow", case_.model.inflow, scalar_name<T>());
  return *p;
}

template <typename T>
void RotorModel::add_extra_loads(const Kinematics<T>& kin, RotorLoads<T>* out) const {
  const LoadPtrs<T>& extra = extra_loads_.get<T>();
  if (extra.size() != extra_load_names_.size())
    throw UnsupportedScalarError("load contribution", extra_load_names_[extra.size()], scalar_name<T>());
  out->contributions.resize(1);
  out->contributions.resize(1 + extra.size());
  for (std::size_t i = 0; i < extra.size(); ++i) {
    HubContribution<T>& c = out->contributions[1 + i];
    c.name = extra_load_names_[i];
    c.blades.resize(layout_.grids.size());
    extra[i]->evaluate({layout_, kin, out->forces}, &c.blades);
    c.hub = sum_over_blades<T>(layout_, c.blades);
  }
  if (out->contributions.size() > 1) out->total = sum_hubs<T>(out->contributions);
}

template <typename T>
RotorLoads<T> RotorModel::aerodynamic_loads(const Kinematics<T>& kin, const AirField<T>& air, TimeHistory* trace) const {
  const RotorAerodynamics<T>& aero = aerodynamics_model<T>();
  RotorLoads<T> out;
  aero.evaluate({layout_, kin, air, trace != nullptr}, &out.forces);
  out.contributions.resize(1);
  HubContribution<T>& a = out.contributions[0];
  a.name = "aerodynamic";
  aerodynamic_blade_loads<T>(layout_, kin, case_.rotor.radius_m, out.forces, &a.blades);
  a.hub = sum_over_blades<T>(layout_, a.blades);
  if (trace) {  // blade 1
    const int n = layout_.samples;
    auto channel = [&](const std::string& name) -> const std::vector<double>* {
      for (const auto& c : out.forces.trace)
        if (c.name == name) return &c.values;
      return nullptr;
    };
    auto values = [n](const std::vector<T>& v) {
      std::vector<double> d(n);
      for (int j = 0; j < n; ++j) d[j] = value(v[j]);
      return d;
    };
    trace->dtheta_rad_s.resize(n);
    for (int j = 0; j < n; ++j) trace->dtheta_rad_s[j] = value(kin.grids[0][j].dtheta_rad_s);
    // A coupled model that does not report one of these leaves NaN there (same length as the rest).
    for (auto [name, dst] : {std::pair{"alpha", &trace->alpha_rad}, {"cl", &trace->cl}, {"cd", &trace->cd},
                             {"speed", &trace->speed_m_s}}) {
      const auto* v = channel(name);
      *dst = v && v->size() == static_cast<std::size_t>(n) ? *v : std::vector<double>(n, std::nan(""));
    }
    const auto* ae = channel("alpha_e");
    trace->alpha_e_rad = ae && ae->size() == static_cast<std::size_t>(n) ? *ae : trace->alpha_rad;
    trace->blade_fx_n = values(a.blades[0].fx);
    trace->blade_fy_n = values(a.blades[0].fy);
    const auto& mp = out.forces.grids[0].m_p;
    trace->blade_moment_n_m = mp.size() == static_cast<std::size_t>(n) ? values(mp) : std::vector<double>(n, 0.0);
    trace->channels = out.forces.trace;
  }
  return out;
}

template <typename T>
HubRevolution<T> RotorModel::revolution(const Kinematics<T>& kin, const T& vix, const T& viy,
                                        TimeHistory* trace) const {
  RotorLoads<T> l = loads<T>(kin, AirField<T>::uniform_field(vix, viy), trace);
  if (case_.model.hub_loads == HubLoads::kTotal && l.contributions.size() > 1) return std::move(l.total);
  return std::move(l.contributions.front().hub);
}

template <typename T>
std::vector<T> RotorModel::vibration_vector(const HubRevolution<T>& hub) const {
  const int nb = case_.rotor.blade_count;
  std::vector<T> z;
  z.reserve(4 * case_.model.vibration_harmonic_count);
  for (int k = 1; k <= case_.model.vibration_harmonic_count; ++k) {
    T s, c;
    fourier_component<T>(hub.fx, k * nb, &s, &c, trig_);
    z.push_back(s / force_ref_), z.push_back(c / force_ref_);
    fourier_component<T>(hub.fy, k * nb, &s, &c, trig_);
    z.push_back(s / force_ref_), z.push_back(c / force_ref_);
  }
  return z;
}

std::vector<std::string> RotorModel::vibration_labels() const {
  return rotor::vibration_labels(case_.rotor.blade_count, case_.model.vibration_harmonic_count);
}

void RotorModel::require_exact_derivatives() const {
  if (exact_) return;
  const std::string jet = scalar_name<Jet<4>>();
  if (!aero_.get<Jet<4>>()) throw UnsupportedScalarError("aerodynamics", case_.model.aerodynamics, jet);
  if (!inflow_.get<Jet<4>>()) throw UnsupportedScalarError("inflow", case_.model.inflow, jet);
  const auto& extra = extra_loads_.get<Jet<4>>();
  throw UnsupportedScalarError("load contribution", extra_load_names_.at(extra.size()), jet);
}

InflowSolution RotorModel::solve(const Kinematics<double>& kin, const InflowState* start) const {
  const InflowProblem problem(*this, kin);
  InflowSolution s = inflow_model<double>().solve(problem, start);
  add_extra_loads<double>(kin, &s.loads);  // the iterations ran on the aerodynamic contribution alone
  return s;
}

InflowState RotorModel::solve_inflow(const Kinematics<double>& kin, HubRevolution<double>* hub,
                                     const InflowState* start) const {
  InflowSolution s = solve(kin, start);
  if (hub) {
    if (case_.model.hub_loads == HubLoads::kTotal && s.loads.contributions.size() > 1) *hub = std::move(s.loads.total);
    else *hub = std::move(s.loads.contributions.front().hub);
  }
  return std::move(s.state);
}

PerformanceResult RotorModel::evaluate(std::span<const HarmonicInput> harmonics, const InflowState* start) const {
  const auto& g = case_.rotor;
  const auto& opt = case_.model;
  PerformanceResult r;
  r.omega_rad_s = omega_;
  r.tip_speed_m_s = omega_ * g.radius_m;
  r.density_kg_m3 = rho_;
  r.eccentricity_m = case_.eccentricity_m;
  r.eccentric_rotation_rad = case_.eccentric_rotation_rad;
  const PitchSchedule schedule(EccentricLinkage(g), case_.eccentricity_m, case_.eccentric_rotation_rad,
                               std::vector<HarmonicInput>(harmonics.begin(), harmonics.end()));
  std::tie(r.peak, r.trough) = schedule.extrema();

  const Kinematics<double> kin = kinematics<double>(harmonics);
  const int n = opt.steps_per_revolution;
  RotorLoads<double> loads;
  // The air the blades see along the orbit, for the time history (blade 1's grid).
  const auto trace_inflow = [&](const AirField<double>& air) {
    for (int j = 0; j < n; ++j) {
      r.history.inflow_x_m_s.push_back(air.uniform ? air.x : air.grid_x[0][j]);
      r.history.inflow_y_m_s.push_back(air.uniform ? air.y : air.grid_y[0][j]);
    }
  };
  if (opt.time_history && inflow_model<double>().state_size() == 0) {
    // No inflow unknowns: the solution is the one revolution at the model's air field, so it is run
    // once with the trace on (a marched model, "vortex", would otherwise be marched twice).
    AirField<double> air;
    inflow_model<double>().air_velocity({}, layout_, &air);
    loads = this->loads<double>(kin, air, &r.history);
    trace_inflow(air);
    r.inflow.iterations = 1;
    r.inflow.converged = true;
  } else {
    InflowSolution sol = solve(kin, start);
    r.inflow = std::move(sol.state);
    loads = std::move(sol.loads);
    if (opt.time_history) {  // re-run the converged revolution with the trace on
      AirField<double> air;
      inflow_model<double>().air_velocity(r.inflow.state, layout_, &air);
      loads = this->loads<double>(kin, air, &r.history);
      trace_inflow(air);
    }
  }
  const HubRevolution<double>& aero = loads.aerodynamic();
  const HubRevolution<double>& hub = loads.hub(opt.hub_loads);
  r.aerodynamics = loads.forces.statistics;
  if (opt.time_history) {
    for (int j = 0; j < n; ++j) {
      const double psi = 2.0 * kPi * j / n;
      r.history.psi_rad.push_back(psi);
      r.history.theta_rad.push_back(schedule(psi).theta);
      r.history.hub_fx_n.push_back(hub.fx[j]);
      r.history.hub_fy_n.push_back(hub.fy[j]);
      r.history.hub_torque_n_m.push_back(-hub.qz[j]);
      r.history.ctx.push_back(hub.fx[j] / force_ref_);
      r.history.cty.push_back(hub.fy[j] / force_ref_);
      r.history.cq.push_back(-hub.qz[j] / (force_ref_ * g.radius_m));
    }
  }

  // Mean loads: the aerodynamic contribution (the others, periodic inertia, have zero mean).
  MeanLoads& m = r.mean;
  m.fx_n = aero.mean_fx;
  m.fy_n = aero.mean_fy;
  m.thrust_n = std::hypot(m.fx_n, m.fy_n);
  m.thrust_direction_rad = m.thrust_n > 0 ? std::atan2(m.fy_n, m.fx_n) : 0.0;
  m.ctx = m.fx_n / force_ref_;
  m.cty = m.fy_n / force_ref_;
  m.ct = m.thrust_n / force_ref_;
  m.torque_n_m = -aero.mean_qz;
  m.aero_power_w = -omega_ * aero.mean_qz;
  m.end_plate_power_w = end_plate_power_;
  m.power_w = m.aero_power_w + m.end_plate_power_w;
  m.cp = m.power_w / power_ref_;
  m.cq = m.torque_n_m / (force_ref_ * g.radius_m);
  m.power_loading_n_per_w = m.power_w > 0 ? m.thrust_n / m.power_w : 0.0;
  m.disc_loading_n_per_m2 = m.thrust_n / g.planform_area_m2();

  // Harmonics and vibration: the hub series ModelOptions::hub_loads names.
  const int count = std::max(opt.harmonic_count, opt.vibration_harmonic_count * g.blade_count);
  // A hub series in coefficients (C_Tx, C_Ty, C_Q), transformed.
  auto to_harmonics = [&](const HubRevolution<double>& h, auto* ctx, auto* cty, auto* cq) {
    std::vector<double> x(h.fx.size()), y(h.fx.size()), q(h.fx.size());
    for (std::size_t j = 0; j < h.fx.size(); ++j) {
      x[j] = h.fx[j] / force_ref_;
      y[j] = h.fy[j] / force_ref_;
      q[j] = -h.qz[j] / (force_ref_ * g.radius_m);
    }
    fourier3(x, y, q, count, trig_, ctx, cty, cq);  // fourier() of each, to the bit, in one pass
  };
  to_harmonics(hub, &r.ctx, &r.cty, &r.cq);
  // Every series side by side. The DFT is linear, so the total's harmonics are the sum of the contributions'
  // (to round-off), and the series hub_loads names is the one just computed: each series is transformed once.
  const bool total_selected = opt.hub_loads == HubLoads::kTotal && loads.contributions.size() > 1;
  auto harmonics_of = [&](const std::string& name, const HubRevolution<double>& h, bool transform = true) {
    HubLoadHarmonics out;
    out.name = name;
    out.mean_ctx = h.mean_fx / force_ref_;
    out.mean_cty = h.mean_fy / force_ref_;
    out.mean_cq = -h.mean_qz / (force_ref_ * g.radius_m);
    if (&h == &hub || !transform) {
      out.ctx = r.ctx, out.cty = r.cty, out.cq = r.cq;
      return out;
    }
    to_harmonics(h, &out.ctx, &out.cty, &out.cq);
    return out;
  };
  auto add = [](std::vector<Harmonic>* to, const std::vector<Harmonic>& from, double sign) {
    for (std::size_t i = 0; i < to->size(); ++i) {
      Harmonic& h = (*to)[i];
      h.sine += sign * from[i].sine, h.cosine += sign * from[i].cosine;
      h.amplitude = std::hypot(h.sine, h.cosine);
      h.phase_rad = std::atan2(h.sine, h.cosine);
    }
  };
  for (std::size_t i = 0; i < loads.contributions.size(); ++i) {
    if (i == 0 && total_selected) continue;  // the aerodynamic series: total minus the others, below
    r.hub_loads.push_back(harmonics_of(loads.contributions[i].name, loads.contributions[i].hub));
  }
  if (loads.contributions.size() > 1) {
    HubLoadHarmonics t = harmonics_of("total", loads.total, total_selected);  // else starts as the aerodynamic
    if (total_selected) {  // aerodynamic = total - extras
      HubLoadHarmonics a = harmonics_of("aerodynamic", loads.aerodynamic(), false);  // starts as the total's
      for (const HubLoadHarmonics& e : r.hub_loads) add(&a.ctx, e.ctx, -1.0), add(&a.cty, e.cty, -1.0), add(&a.cq, e.cq, -1.0);
      r.hub_loads.insert(r.hub_loads.begin(), std::move(a));
    } else {
      for (std::size_t i = 1; i < r.hub_loads.size(); ++i)
        add(&t.ctx, r.hub_loads[i].ctx, 1.0), add(&t.cty, r.hub_loads[i].cty, 1.0), add(&t.cq, r.hub_loads[i].cq, 1.0);
    }
    r.hub_loads.push_back(std::move(t));
  }

  r.vibration.labels = vibration_labels();
  r.vibration.z = vibration_vector(hub);
  r.vibration.j = 0.0;
  for (double zi : r.vibration.z) r.vibration.j += zi * zi;
  r.vibration.v = std::sqrt(r.vibration.j);
  return r;
}

// Explicit instantiations: double and the forward-mode derivative scalars (scalars.h).
#define CYCLO_INSTANTIATE_MODEL(T)                                                                        \
  template Kinematics<T> RotorModel::kinematics<T>(std::span<const HarmonicInputT<T>>) const;            \
  template const InflowModel<T>& RotorModel::inflow_model<T>() const;                                    \
  template RotorLoads<T> RotorModel::aerodynamic_loads<T>(const Kinematics<T>&, const AirField<T>&,             \
                                                          TimeHistory*) const;                                   \
  template void RotorModel::add_extra_loads<T>(const Kinematics<T>&, RotorLoads<T>*) const;                     \
  template HubRevolution<T> RotorModel::revolution<T>(const Kinematics<T>&, const T&, const T&,          \
                                                      TimeHistory*) const;                              \
  template std::vector<T> RotorModel::vibration_vector<T>(const HubRevolution<T>&) const;
CYCLO_FOR_EACH_MODEL_SCALAR(CYCLO_INSTANTIATE_MODEL)
#undef CYCLO_INSTANTIATE_MODEL

}  // namespace cyclo::rotor
