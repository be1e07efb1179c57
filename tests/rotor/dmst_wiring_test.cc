// The "dmst" inflow model wired into RotorModel (MODEL 11.5, 11.6): the exact correspondence of one tube pair with
// the uniform model's momentum relation, invariant 13 at the converged field of the real rotor, the X/Y asymmetry
// of the 4/Rev hub loads that uniform inflow cannot show, and the inflow along the orbit in the time history.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "cyclo/rotor/dmst.h"
#include "cyclo/rotor/model.h"
#include "cyclo/rotor/registry.h"

namespace cyclo::rotor {
namespace {

// The correspondence is algebraic once both fixed points are solved to round-off (tolerance 1e-13 below).
constexpr double kCorrespondenceRel = 1e-10;
constexpr double kTightTolerance = 1e-13;
// MODEL 11.6, invariant 13: each tube's momentum balance to 1e-8 of the tube half's thrust.
constexpr double kMomentumRel = 1e-8;
// The fixed point solved to 1e-11 (36 tubes reach 6e-13 at best: round-off of the 73-unknown field) is ample for it.
constexpr double kInvariantTolerance = 1e-11;
// An unloaded half's induction (0 by the update's rule) is reached by the relaxed iteration to the tolerance.
constexpr double kUnloadedRel = 1e-9;

PerformanceCase bath(double amplitude_deg) {
  PerformanceCase c;
  c.rpm = 600.0;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(amplitude_deg * kRadPerDeg);
  return c;
}

// A coupled test aerodynamics: every blade carries the same force F0 along +Y (inertial) at every azimuth, whatever
// the air: loading uniform around the orbit, so each tube pair's two halves carry equal thrust.
constexpr double kTestForceN = 0.15;
template <typename T>
class ConstantYForce final : public RotorAerodynamics<T> {
 public:
  explicit ConstantYForce(const ModelContext&) {}
  void evaluate(const RotorAeroInput<T>& in, RotorForces<T>* out) const override {
    out->grids.assign(in.layout.grids.size(), {});
    for (std::size_t q = 0; q < in.layout.grids.size(); ++q) {
      if (!in.layout.computed(q)) continue;
      const BladeGrid& b = in.layout.grids[q];
      for (std::size_t j = 0; j < b.psi.size(); ++j) {
        const auto& k = in.kinematics.grids[q][j];
        // (0, F0) in (radial, tangential) components, then the chord frame (loads.h's rotation inverted).
        const double f_r = kTestForceN * b.sin_psi[j], f_t = kTestForceN * b.cos_psi[j];
        out->grids[q].f_c.push_back(f_r * k.sin_theta + f_t * k.cos_theta);
        out->grids[q].f_n.push_back(f_r * k.cos_theta - f_t * k.sin_theta);
      }
    }
  }
};

void register_test_models() {
  static std::once_flag once;
  std::call_once(once, [] {
    model_registry().add_rotor_aerodynamics<ConstantYForce>("test_constant_y_force", "F0 along +Y on every blade");
  });
}

TEST(DmstWiring, OneTubePairWithUniformLoadingIsTheUniformModelsMomentumRelation) {
  // MODEL 5: V_i = kappa sqrt(T / (2 rho A_R)). DMST, one tube pair (A_1 = A_R): T_u = 2 rho A_R w_u^2,
  // T_d = 2 rho A_R (2 w_u + w_d) w_d, so T_u + T_d = 2 rho A_R (w_u + w_d)^2 and kappa (w_u + w_d) = V_i for any
  // split; with uniform loading T_u = T_d = T / 2 also kappa w_u = V_i / sqrt 2, w_d = (sqrt 2 - 1) w_u, and the
  // blades see kappa w_u upstream and kappa (2 w_u + w_d) downstream: on average (1/2 + 1/sqrt 2) V_i.
  register_test_models();
  for (double kappa : {1.0, 1.15}) {
    PerformanceCase c = bath(40);
    c.model.aerodynamics = "test_constant_y_force";
    c.model.inflow_factor = kappa;
    c.model.inflow_tolerance = kTightTolerance;
    const PerformanceResult u = RotorModel(c).evaluate();
    c.model.inflow = "dmst";
    c.model.dmst_tubes = 1;
    c.model.time_history = true;
    const PerformanceResult d = RotorModel(c).evaluate();
    ASSERT_TRUE(u.inflow.converged && d.inflow.converged);
    ASSERT_EQ(d.inflow.state.size(), 3u);
    const double vi = u.inflow.velocity_m_s, wu = d.inflow.state[0], wd = d.inflow.state[1];
    EXPECT_NEAR(d.mean.thrust_n, 4 * kTestForceN, 1e-12);
    EXPECT_NEAR(vi, kappa * std::sqrt(d.mean.thrust_n / (2 * d.density_kg_m3 * c.rotor.planform_area_m2())), kCorrespondenceRel * vi);
    EXPECT_NEAR(kappa * (wu + wd), vi, kCorrespondenceRel * vi);
    EXPECT_NEAR(kappa * wu, vi / std::sqrt(2.0), kCorrespondenceRel * vi);
    EXPECT_NEAR(wd, (std::sqrt(2.0) - 1.0) * wu, kCorrespondenceRel * vi);
    EXPECT_NEAR(d.inflow.state[2], 0.5 * kPi, 1e-12);  // the axis along the thrust, +Y
    EXPECT_NEAR(d.inflow.velocity_m_s, (0.5 + 1.0 / std::sqrt(2.0)) * vi, kCorrespondenceRel * vi);
    // The time history's inflow along the orbit: -kappa w_u e_T upstream (psi in (0, 180) deg), faster downstream.
    const auto& h = d.history;
    ASSERT_EQ(h.inflow_y_m_s.size(), 360u);
    EXPECT_NEAR(h.inflow_y_m_s[90], -kappa * wu, kCorrespondenceRel * vi);
    EXPECT_NEAR(h.inflow_y_m_s[270], -kappa * (2 * wu + wd), kCorrespondenceRel * vi);
    EXPECT_NEAR(h.inflow_x_m_s[45], 0.0, 1e-12);
  }
}

TEST(DmstWiring, AnyLoadingKeepsTheSumRelationWithOneTubePair) {
  // The real (attached) rotor does not load its halves equally; the sum relation still holds exactly.
  PerformanceCase c = bath(40);
  c.model.inflow = "dmst";
  c.model.dmst_tubes = 1;
  c.model.inflow_tolerance = kTightTolerance;
  const PerformanceResult d = RotorModel(c).evaluate();
  ASSERT_TRUE(d.inflow.converged);
  const double t = d.mean.thrust_n, wu = d.inflow.state[0], wd = d.inflow.state[1];
  const double vi = std::sqrt(t / (2 * d.density_kg_m3 * c.rotor.planform_area_m2()));
  EXPECT_NEAR(wu + wd, vi, kCorrespondenceRel * vi);
  EXPECT_GT(std::abs(wd - (std::sqrt(2.0) - 1.0) * wu), 0.01 * wu);  // the split is not the uniform one
}

TEST(DmstWiring, Invariant13EveryTubeBalancesMomentumAndInducedPowerIsAtLeastUniforms) {
  for (int tubes : {1, 8, 18, 36}) {
    PerformanceCase c = bath(40);
    c.model.inflow = "dmst";
    c.model.dmst_tubes = tubes;
    c.model.inflow_tolerance = kInvariantTolerance;
    c.model.max_inflow_iterations = 1000;
    const RotorModel model(c);
    const auto kin = model.kinematics<double>(c.harmonics);
    const InflowSolution sol = model.solve(kin);
    ASSERT_TRUE(sol.state.converged) << tubes;
    // The balances written out by DmstInflow::residual for the converged revolution's blade forces (blade 1's
    // series standing for the four blades).
    DmstGeometry g;
    g.tube_pairs = tubes;
    g.radius_m = c.rotor.radius_m;
    g.span_m = c.rotor.span_m;
    g.density_kg_m3 = c.air.density_kg_m3();
    const DmstInflow dmst(g);
    const BladeLoads<double>& b = sol.loads.aerodynamic_contribution().blades[0];
    const DmstForces<double> f{model.layout().grids[0].psi, b.fx, b.fy, 4.0};
    std::vector<double> r(dmst.state_size());
    dmst.residual<double>(sol.state.state, {&f, 1}, r);
    const DmstTubeLoads<double> loads = dmst.tube_loads<double>(sol.state.state, {&f, 1});
    // Relative to the tube half's load, or to the largest half load for an unloaded half (whose balance is w = 0).
    double largest = 0.0;
    for (int k = 0; k < tubes; ++k) largest = std::max({largest, std::abs(loads.upstream_n[k]), std::abs(loads.downstream_n[k])});
    double top = 0.0;  // the largest induction
    for (int i = 0; i < 2 * tubes; ++i) top = std::max(top, std::abs(sol.state.state[i]));
    int unloaded = 0;
    for (int k = 0; k < tubes; ++k) {
      const bool up_loaded = loads.upstream_n[k] > 0.0;
      unloaded += up_loaded ? 0 : 1;
      if (!up_loaded) EXPECT_LE(std::abs(sol.state.state[dmst.upstream_index(k)]), kUnloadedRel * top) << tubes << " " << k;
      const double su = up_loaded ? loads.upstream_n[k] : largest;
      const double sd = loads.downstream_n[k] > 0.0 ? loads.downstream_n[k] : largest;
      EXPECT_LE(std::abs(r[dmst.upstream_index(k)]), kMomentumRel * su) << tubes << " " << k;
      EXPECT_LE(std::abs(r[dmst.downstream_index(k)]), kMomentumRel * sd) << tubes << " " << k;
    }
    EXPECT_LT(std::abs(r[dmst.direction_index()]), 1e-10);
    const double thrust = std::hypot(loads.mean_fx_n, loads.mean_fy_n);
    const double vi = std::sqrt(thrust / (2 * g.density_kg_m3 * c.rotor.planform_area_m2()));
    const double p = dmst.induced_power<double>(sol.state.state, {&f, 1});
    EXPECT_GE(p, thrust * vi) << tubes;
    std::printf("dmst %2d tubes: %d iterations%s, %d unloaded upstream halves, thrust %.4f N, induced power %.4f W = "
                "%.4f x T V_i\n", tubes, sol.state.iterations, sol.state.newton ? " (Newton)" : "", unloaded, thrust, p,
                p / (thrust * vi));
  }
}

TEST(DmstWiring, ZeroPitchGivesZeroThrustAndZeroInflow) {
  // MODEL 10, invariant 2, with the tube field: a symmetric rotor's round-off thrust does not seed the tubes (whose
  // local loads at zero pitch are not zero: the blades' drag and virtual-camber lift), so the field stays zero.
  PerformanceCase c = bath(40);
  c.eccentricity_m = 0.0;
  c.model.inflow = "dmst";
  const PerformanceResult r = RotorModel(c).evaluate();
  EXPECT_TRUE(r.inflow.converged);
  EXPECT_LT(r.mean.ct, 1e-12);
  for (std::size_t i = 0; i + 1 < r.inflow.state.size(); ++i) EXPECT_EQ(r.inflow.state[i], 0.0) << i;
}

TEST(DmstWiring, XAndYFourRevAmplitudesDifferAtFortyDegrees) {
  // Uniform inflow: one vector at every blade. DMST: slower inflow where the blades meet the flow first (top),
  // faster where they meet the upstream wake (bottom), so the 4/Rev levels in X and Y part.
  PerformanceCase c = bath(40);
  const PerformanceResult u = RotorModel(c).evaluate();
  c.model.inflow = "dmst";
  c.model.dmst_tubes = 18;
  c.model.time_history = true;
  const PerformanceResult d = RotorModel(c).evaluate();
  const double ux = u.ctx[3].amplitude, uy = u.cty[3].amplitude, dx = d.ctx[3].amplitude, dy = d.cty[3].amplitude;
  std::printf("4/Rev amplitude (C_T units): uniform X %.5f Y %.5f (ratio %.3f); dmst X %.5f Y %.5f (ratio %.3f)\n", ux,
              uy, ux / uy, dx, dy, dx / dy);
  // The X/Y ratio of the 4/Rev levels moves by more than 5 % from uniform's (measured: 0.921 -> 1.011, 18 tubes), and
  // the X and Y levels differ by far more than the inflow tolerance's effect (1e-4 relative).
  EXPECT_GT(std::abs(dx / dy - ux / uy), 0.05 * (ux / uy));
  EXPECT_GT(std::abs(dx - dy), 1e-3 * std::max(dx, dy));
  // The inflow along the orbit varies: top (upstream, psi = 90 deg) slower than bottom.
  const auto speed = [&](int j) { return std::hypot(d.history.inflow_x_m_s[j], d.history.inflow_y_m_s[j]); };
  EXPECT_LT(speed(90), speed(270));
}

// The solve (issue 13): the linearised, accelerated iteration reaches the fixed point without the exact-Jacobian
// Newton step from 12 to 72 tube pairs at 5, 20 and 40 deg, and its answer at the 1e-4 inflow tolerance lies within
// that tolerance of the fixed point solved to 1e-10 (measured: at most 1.2e-4 of the largest induction, at 36 tubes
// and 5 deg; the earlier Newton path's answers 8.4e-5), so the path does not move the answer. kPathRel is the
// tolerance's 1e-4 with room for the stopping rule measuring g's change rather than the distance to the fixed point.
constexpr double kPathRel = 2e-4;
TEST(DmstWiring, ConvergesWithoutNewtonFromTwelveToSeventyTwoTubes) {
  for (int tubes : {12, 18, 36, 48, 72}) {
    for (double amplitude : {5.0, 20.0, 40.0}) {
      PerformanceCase c = bath(amplitude);
      c.model.inflow = "dmst";
      c.model.dmst_tubes = tubes;
      const PerformanceResult r = RotorModel(c).evaluate();
      c.model.inflow_tolerance = 1e-10;
      c.model.max_inflow_iterations = 1000;
      const PerformanceResult tight = RotorModel(c).evaluate();
      ASSERT_TRUE(r.inflow.converged && tight.inflow.converged) << tubes << " tubes, " << amplitude << " deg";
      EXPECT_FALSE(r.inflow.newton) << tubes << " tubes, " << amplitude << " deg";
      double top = 0.0, off = 0.0;
      for (std::size_t i = 0; i + 1 < r.inflow.state.size(); ++i) {
        top = std::max(top, std::abs(tight.inflow.state[i]));
        off = std::max(off, std::abs(r.inflow.state[i] - tight.inflow.state[i]));
      }
      EXPECT_LT(off, kPathRel * top) << tubes << " tubes, " << amplitude << " deg";
      EXPECT_LT(std::abs(std::remainder(r.inflow.state.back() - tight.inflow.state.back(), 2 * kPi)), kPathRel);
      std::printf("dmst %2d tubes, %4.1f deg: %2d iterations, %.1e of the largest induction from the 1e-10 solution\n",
                  tubes, amplitude, r.inflow.iterations, off / top);
    }
  }
}

// Low pitch (issue 13): the field converges from 2 to 40 deg on the default rotor (18 tubes) and at 36 tubes; with
// the tube rule the fixed point exists where the rule it replaced had none below about 8 deg (README, "Low pitch").
TEST(DmstWiring, ConvergesFromTwoToFortyDegreesPitch) {
  for (int tubes : {18, 36}) {
    for (double amplitude : {2.0, 5.0, 8.0, 20.0, 40.0}) {
      PerformanceCase c;
      c.rpm = 600.0;
      c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(amplitude * kRadPerDeg);
      c.model.inflow = "dmst";
      c.model.dmst_tubes = tubes;
      const PerformanceResult r = RotorModel(c).evaluate();
      EXPECT_TRUE(r.inflow.converged) << tubes << " tubes, " << amplitude << " deg: " << r.inflow.iterations << " iterations";
      EXPECT_GT(r.mean.thrust_n, 0.0);
      std::printf("dmst %2d tubes, %4.1f deg: %3d iterations, thrust %.4f N, axis %.2f deg\n", tubes, amplitude,
                  r.inflow.iterations, r.mean.thrust_n, r.inflow.direction_rad * kDegPerRad);
    }
  }
}

}  // namespace
}  // namespace cyclo::rotor
