// "quasi_steady_table": the attached model's unsteady angle (MODEL 4.2) read in an aerofoil table
// (MODEL 11.1), with no separation lag. Per sample (table_support.h for Re, a0, s, alpha_c):
//
//   alpha_E   indicial lag of alpha (or alpha itself, ModelOptions::aero = kQuasiSteady), as "attached"
//   alpha_cE  the same lag of the curvature part alpha_c (virtual_camber; 0 for three_quarter_chord)
//   alpha_T = s (alpha_E - alpha_cE)                                (the angle the table is read at)
//   C_L = C_L,table(alpha_T, Re) + f_st(alpha_T) a0 s alpha_cE + (pi c / (2 V)) d(alpha_mid)/dt
//   C_D = C_D,table(alpha_T, Re) + C_L^2 / (pi AR)
//   C_M = C_M,table(alpha_T, Re) about the quarter chord, moved to the pitch axis
//
// f_st is the static separation point of the table (separation.h; hgm's Kirchhoff construction on C_L,
// monotone): the camber lift is that of the attached flow, so it fades as the section separates. With a
// linear table (C_L = a0 alpha, C_D = d0 + d1 |alpha| / s) this is "attached" with C_D = d0 + d1 |alpha_E| to
// round-off (MODEL 11.6 invariant 8): in full with three_quarter_chord; with virtual_camber in C_L (its C_D is
// read at the camber-free angle, so it equals section 4's only for a C_D that does not depend on the angle). Trace channels: "alpha_e", "alpha_table", "f", "cl_circulatory",
// "cl_separated", "cl_vortex" (0), "reynolds". Closed-form periodic: zero revolutions marched.
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "cyclo/rotor/indicial.h"
#include "cyclo/rotor/registry.h"
#include "cyclo/rotor/separation.h"
#include "table_support.h"

namespace cyclo::rotor {
namespace {

using table_support::TableSetup;

// Shared by every scalar's instance and every model on the same aerofoil (table_support::SharedDerived).
std::shared_ptr<const AerofoilLookup> lookup_of(const std::shared_ptr<const Aerofoil>& a) {
  static table_support::SharedDerived<AerofoilLookup, int> cache;
  return cache.get(a, 0, [&] { return std::make_shared<const AerofoilLookup>(*a); });
}
std::shared_ptr<const DynamicStallTables> separation_of(const std::shared_ptr<const Aerofoil>& a) {
  static table_support::SharedDerived<DynamicStallTables, int> cache;
  return cache.get(a, 0, [&] {
    return std::make_shared<const DynamicStallTables>(*a, DynamicStallFormulation::hgm, SeparationConstruction::monotone);
  });
}

template <typename T>
class QuasiSteadyTable final : public BladeAerodynamics<T> {
 public:
  explicit QuasiSteadyTable(const ModelContext& ctx)
      : setup_(TableSetup::of(ctx)), table_(lookup_of(table_support::aerofoil_of(ctx))), slope_(*table_) {
    try {
      separation_ = separation_of(table_support::aerofoil_of(ctx));
    } catch (const std::invalid_argument& e) {
      if (setup_.virtual_camber)
        throw std::invalid_argument(std::string("rotor.aerofoil: model.table_angle \"virtual_camber\" needs a table "
                                                "with an attached range (") + e.what() +
                                    "); use \"three_quarter_chord\"");
    }
  }

  FlowNeeds needs() const override {
    return {.mid_chord_rate = setup_.apparent_mass, .curvature = setup_.virtual_camber};
  }

  void evaluate(const BladeFlow<T>& f, bool trace, SectionCoefficients<T>* out) const override {
    const int n = f.samples;
    std::vector<T> ae(f.alpha.begin(), f.alpha.end()), ace;
    if (setup_.indicial) periodic_effective_alpha<T>(f.alpha, f.ds, ae);
    if (setup_.virtual_camber) {
      ace = f.alpha_curvature;
      if (setup_.indicial) periodic_effective_alpha<T>(f.alpha_curvature, f.ds, ace);
    }
    out->cl.resize(n), out->cd.resize(n), out->cm.resize(n);
    const bool keep = trace;
    std::vector<T> at, sep, re_s, circ, separated;
    if (keep) at.resize(n), sep.resize(n), re_s.resize(n), circ.resize(n), separated.resize(n);
    std::vector<double> sep_d(n, 1.0), at_d(n);
    int clamped = 0;
    const double induced = 1.0 / (kPi * setup_.aspect_ratio);
    for (int j = 0; j < n; ++j) {
      const T re = setup_.reynolds_at(f.speed[j]);
      const ReynoldsBracket<T> b = table_->bracket(re);
      if (b.clamped != 0) ++clamped;
      const T a0 = slope_.at(re);
      const T s = setup_.lifting_line(a0);
      const T camber = setup_.virtual_camber ? T(ace[j]) : T(0.0);
      const T alpha_t = s * (ae[j] - camber);
      const TableCoefficients<T> c = table_->lookup(alpha_t, b);
      T fst(1.0), c_sep(0.0);
      if (separation_) {
        const SeparationSample<T> x = separation_->at(alpha_t, separation_->parameters(re));
        fst = x.f_st;
        c_sep = (1.0 - x.f_st) * x.c_fs;
      }
      const T camber_lift = setup_.virtual_camber ? T(fst * a0 * s * camber) : T(0.0);
      T cl = c.cl + camber_lift;
      if (setup_.apparent_mass) cl += (kPi * setup_.chord_m / 2.0) * f.dalpha_mid[j] / f.speed[j];
      const T cd = c.cd + induced * cl * cl;
      out->cl[j] = cl;
      out->cd[j] = cd;
      out->cm[j] = c.cm + setup_.moment_arm * (cl * f.cos_alpha[j] + cd * f.sin_alpha[j]);
      sep_d[j] = value(fst);
      at_d[j] = value(alpha_t);
      if (keep) at[j] = alpha_t, sep[j] = fst, re_s[j] = re, circ[j] = c.cl - c_sep + camber_lift, separated[j] = c_sep;
    }
    out->statistics.reynolds_clamped_samples = clamped;
    if (f.grid && f.grid->offset_rad == 0.0 && separation_) out->statistics.stall = table_support::summarise_stall(f, sep_d, at_d);
    if (trace) {
      using table_support::channel;
      out->channels.push_back(channel("alpha_e", ae));
      out->channels.push_back(channel("alpha_table", at));
      out->channels.push_back(channel("f", sep));
      out->channels.push_back(channel("cl_circulatory", circ));
      out->channels.push_back(channel("cl_separated", separated));
      out->channels.push_back(TraceChannel{"cl_vortex", std::vector<double>(n, 0.0)});
      out->channels.push_back(channel("reynolds", re_s));
    }
  }

 private:
  TableSetup setup_;
  std::shared_ptr<const AerofoilLookup> table_;
  table_support::LiftSlope slope_;
  std::shared_ptr<const DynamicStallTables> separation_;  ///< null when no table has an attached range
};

}  // namespace

void register_quasi_steady_table_aerodynamics(ModelRegistry& r) {
  r.add_blade_aerodynamics<QuasiSteadyTable>(
      "quasi_steady_table",
      "aerofoil table (MODEL 11.1) at the attached model's unsteady angle: lifting-line scale, virtual camber, "
      "local or fixed Re; no separation lag");
}

}  // namespace cyclo::rotor
