// The generic adapter from a per-blade aerodynamics model to the rotor (MODEL.md 4.3; aerodynamics.h).
#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cyclo/rotor/aerodynamics.h"
#include "cyclo/rotor/scalars.h"

namespace cyclo::rotor {
namespace {

void check_size(std::size_t got, int n, bool may_be_empty, const char* what) {
  if (got == static_cast<std::size_t>(n) || (may_be_empty && got == 0)) return;
  throw std::logic_error(std::string("aerodynamics model returned ") + std::to_string(got) + " " + what +
                         " values for " + std::to_string(n) + " samples");
}

}  // namespace

template <typename T>
BladeElementRotor<T>::BladeElementRotor(const ModelContext& ctx, std::unique_ptr<BladeAerodynamics<T>> blade)
    : geometry_(FlowGeometry::of(ctx)), blade_(std::move(blade)) {
  if (!blade_) throw std::logic_error("aerodynamics factory returned no model");
  const RotorGeometry& g = ctx.performance_case.rotor;
  q_per_v2_ = 0.5 * ctx.density_kg_m3 * g.chord_m * g.span_m;
  needs_ = blade_->needs();
}

template <typename T>
void BladeElementRotor<T>::evaluate(const RotorAeroInput<T>& in, RotorForces<T>* out) const {
  const BladeLayout& layout = in.layout;
  const int n = layout.samples;
  out->grids.resize(layout.grids.size());
  out->trace.clear();
  out->statistics = {};
  // Per-thread buffers for double, the evaluation hot path (a revolution per inflow iteration), so
  // that no revolution allocates them again; a nested call (a model evaluating a rotor itself) or a
  // Jet uses its own.
  BladeFlow<T> own_flow;
  SectionCoefficients<T> own_sc;
  BladeFlow<T>* flow_buffer = &own_flow;
  SectionCoefficients<T>* sc_buffer = &own_sc;
  struct Scratch {
    BladeFlow<double> flow;
    SectionCoefficients<double> sc;
    bool busy = false;
  };
  Scratch* scratch = nullptr;
  if constexpr (std::is_same_v<T, double>) {
    thread_local Scratch mine;
    if (!mine.busy) scratch = &mine, flow_buffer = &mine.flow, sc_buffer = &mine.sc, mine.busy = true;
  }
  struct Release {
    Scratch* s;
    ~Release() { if (s) s->busy = false; }
  } release{scratch};
  BladeFlow<T>& flow = *flow_buffer;
  SectionCoefficients<T>& sc = *sc_buffer;
  for (std::size_t q = 0; q < layout.grids.size(); ++q) {
    BladeForces<T>& f = out->grids[q];
    if (!layout.computed(q)) {
      f = {};
      continue;
    }
    const bool trace = in.trace && q == 0;
    blade_flow<T>(geometry_, layout, q, in.kinematics.grids[q], in.air, needs_, &flow);
    sc.cl.clear(), sc.cd.clear(), sc.cm.clear(), sc.channels.clear();  // keeps the capacity
    sc.statistics = {};
    blade_->evaluate(flow, trace, &sc);
    check_size(sc.cl.size(), n, false, "C_L");
    check_size(sc.cd.size(), n, false, "C_D");
    check_size(sc.cm.size(), n, true, "C_M");
    out->statistics.revolutions = std::max(out->statistics.revolutions, sc.statistics.revolutions);
    out->statistics.periodicity_residual =
        std::max(out->statistics.periodicity_residual, sc.statistics.periodicity_residual);
    out->statistics.converged = out->statistics.converged && sc.statistics.converged;
    out->statistics.reynolds_clamped_samples += sc.statistics.reynolds_clamped_samples;
    if (q == 0) out->statistics.stall = std::move(sc.statistics.stall);
    f.f_c.resize(n), f.f_n.resize(n);
    sc.cm.empty() ? f.m_p.clear() : f.m_p.resize(n);
    for (int j = 0; j < n; ++j) {
      const T& cl = sc.cl[j];
      const T& cd = sc.cd[j];
      const T qv = q_per_v2_ * flow.speed[j] * flow.speed[j];
      const T& sa = flow.sin_alpha[j];
      const T& ca = flow.cos_alpha[j];
      // Lift along l = sin(a) c + cos(a) n, drag along w / V = -cos(a) c + sin(a) n.
      f.f_c[j] = qv * (cl * sa - cd * ca);
      f.f_n[j] = qv * (cl * ca + cd * sa);
      if (!sc.cm.empty()) f.m_p[j] = sc.cm[j] * qv * geometry_.chord_m;
    }
    if (trace) {
      auto channel = [n](const char* name, const std::vector<T>& v) {
        TraceChannel c{name, std::vector<double>(n)};
        for (int j = 0; j < n; ++j) c.values[j] = value(v[j]);
        return c;
      };
      out->trace.push_back(channel("alpha", flow.alpha));
      out->trace.push_back(channel("speed", flow.speed));
      out->trace.push_back(channel("cl", sc.cl));
      out->trace.push_back(channel("cd", sc.cd));
      if (!sc.cm.empty()) out->trace.push_back(channel("cm", sc.cm));
      for (auto& c : sc.channels) out->trace.push_back(std::move(c));
    }
  }
}

#define CYCLO_INSTANTIATE_ADAPTER(T) template class BladeElementRotor<T>;
CYCLO_FOR_EACH_MODEL_SCALAR(CYCLO_INSTANTIATE_ADAPTER)
#undef CYCLO_INSTANTIATE_ADAPTER

}  // namespace cyclo::rotor
