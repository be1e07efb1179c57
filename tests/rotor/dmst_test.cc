// Double-multiple-stream-tube inflow (MODEL 11.5): invariant 13 on a converged tube field for synthetic blade
// loads, the exact correspondence with the uniform model (checked against RotorModel's own inflow update), the
// asymmetries that uniform inflow cannot show, and exact derivatives of the update.
#include "cyclo/rotor/dmst.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

#include "cyclo/rotor/model.h"

namespace cyclo::rotor {
namespace {

// MODEL 11.6, invariant 13: each tube's momentum balance to 1e-8 (relative to the tube-half thrust).
constexpr double kMomentumRel = 1e-8;
// The one-tube-pair correspondence is algebraic: round-off.
constexpr double kCorrespondenceRel = 1e-12;
// MODEL 10.6's 1 %; a 1e-7 step on a smooth map agrees far closer.
constexpr double kDerivativeRel = 1e-5;

constexpr int kSamples = 360;
constexpr int kBlades = 4;

std::vector<double> azimuths(int n = kSamples) {
  std::vector<double> p(n);
  for (int j = 0; j < n; ++j) p[j] = 2.0 * kPi * j / n;
  return p;
}

DmstGeometry bath(int tube_pairs) {
  const RotorGeometry g;
  DmstGeometry d;
  d.tube_pairs = tube_pairs;
  d.radius_m = g.radius_m;
  d.span_m = g.span_m;
  d.density_kg_m3 = AirProperties{}.density_kg_m3();
  return d;
}

// A synthetic blade: a force of magnitude q(psi) (1 - V(psi) / U) along a fixed direction e0 plus a lateral part,
// V the inflow speed the blade sees. Stands for kBlades identical blades; q0 puts the thrust near the default case's.
struct SyntheticBlade {
  double q0 = 0.16;
  double u = 40.0;  // m/s: a weak dependence on the inflow, so every half keeps a positive thrust
  double direction = 100.0 * kRadPerDeg;
  std::function<double(double)> shape = [](double psi) { return 1.0 + 0.4 * std::cos(2 * psi) + 0.2 * std::sin(psi); };
  double lateral = 0.05;
  template <typename T>
  void forces(std::span<const double> psi, std::span<const T> speed, std::vector<T>* fx, std::vector<T>* fy,
              const T& scale = T(1.0)) const {
    fx->resize(psi.size()), fy->resize(psi.size());
    const double ex = std::cos(direction), ey = std::sin(direction);
    for (std::size_t j = 0; j < psi.size(); ++j) {
      const T along = scale * q0 * shape(psi[j]) * (1.0 - speed[j] / u);
      const T side = scale * lateral * q0 * std::sin(psi[j] + 0.7);
      (*fx)[j] = along * ex - side * ey;
      (*fy)[j] = along * ey + side * ex;
    }
  }
};

struct Converged {
  std::vector<double> x, fx, fy, speed;
  int iterations = 0;
};

// The tube field alone: x <- x + lambda (g(x) - x) with the blade forces recomputed at each x.
Converged solve(const DmstInflow& dmst, const SyntheticBlade& blade, const std::vector<double>& psi) {
  Converged c;
  c.x = dmst.uniform_start(0.5, blade.direction);
  std::vector<double> g(c.x.size());
  c.speed.resize(psi.size());
  for (int it = 0; it < 2000; ++it) {
    dmst.inflow_speed<double>(c.x, psi, c.speed);
    blade.forces<double>(psi, c.speed, &c.fx, &c.fy);
    const DmstForces<double> f{psi, c.fx, c.fy, double(kBlades)};
    dmst.update<double>(c.x, {&f, 1}, g);
    double change = 0.0, size = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      change = std::max(change, std::abs(g[i] - c.x[i]));
      size = std::max(size, std::abs(g[i]));
      c.x[i] += 0.5 * (g[i] - c.x[i]);
    }
    c.iterations = it + 1;
    if (change < 1e-14 * size) break;
  }
  dmst.inflow_speed<double>(c.x, psi, c.speed);
  blade.forces<double>(psi, c.speed, &c.fx, &c.fy);
  return c;
}

// The uniform model's V_i for a mean hub force, MODEL 5's relation written out here:
// V_i = kappa sqrt(T / (2 rho A_R)), A_R = 2 R S, rho from the default air (the Bath rig of bath()).
double uniform_velocity(double mean_fx, double mean_fy, double kappa = 1.0) {
  const PerformanceCase pc;
  const double rho = pc.air.density_kg_m3(), area = pc.rotor.planform_area_m2();
  return kappa * std::sqrt(std::hypot(mean_fx, mean_fy) / (2.0 * rho * area));
}

TEST(Dmst, TubesTileTheOrbitAndTheirAreasSumToThePlanformArea) {
  for (int n : {1, 2, 7, 36}) {
    const DmstInflow dmst(bath(n));
    double a = 0.0;
    for (int k = 0; k < n; ++k) {
      a += dmst.tube_area_m2(k);
      EXPECT_NEAR(dmst.tube_area_m2(k), dmst.tube_area_m2(n - 1 - k), 1e-14 * dmst.tube_area_m2(k)) << "lateral symmetry";
    }
    EXPECT_NEAR(a, 2.0 * 0.1 * 0.23, 1e-15);
  }
  // Thrust along +Y: the flow comes down from the top, which is upstream; the same tube on the way out below.
  const DmstInflow dmst(bath(36));
  const double up = 0.5 * kPi;
  TubeLocation top = dmst.locate(0.5 * kPi + 0.01, up), bottom = dmst.locate(1.5 * kPi - 0.01, up);
  EXPECT_EQ(top.half, TubeHalf::kUpstream);
  EXPECT_EQ(bottom.half, TubeHalf::kDownstream);
  EXPECT_EQ(top.tube, 18);      // beta = +0.01 rad: just past the middle
  EXPECT_EQ(bottom.tube, 18);   // beta' = pi - beta: the same lateral band
  EXPECT_EQ(dmst.locate(0.01, up).tube, 0);       // psi just past 0: the -X edge seen from the axis (beta = -pi/2)
  EXPECT_EQ(dmst.locate(0.01, up).half, TubeHalf::kUpstream);
  EXPECT_EQ(dmst.locate(-0.01, up).half, TubeHalf::kDownstream);
  EXPECT_EQ(dmst.locate(-0.01, up).tube, 0);
}

TEST(Dmst, OneTubePairReducesExactlyToTheUniformMomentumRelation) {
  // MODEL 5 vs DMST with n = 1: T_u + T_d = 2 rho A_R (w_u + w_d)^2, so kappa (w_u + w_d) = V_i for any split;
  // with uniform loading also w_u = V_i / (kappa sqrt 2) and the orbit-mean inflow (1/2 + 1/sqrt 2) V_i.
  const std::vector<double> psi = azimuths();
  for (double kappa : {1.0, 1.3}) {
    DmstGeometry geo = bath(1);
    geo.inflow_factor = kappa;
    const DmstInflow dmst(geo);
    for (double thrust_dir_deg : {90.0, 100.3, -37.0}) {
      const double dir = thrust_dir_deg * kRadPerDeg;
      for (double split : {0.5, 0.7}) {
        // Loading along e_T: per sample f_up in the upstream half, f_down in the downstream half.
        const double thrust = 0.57;
        std::vector<double> fx(kSamples), fy(kSamples);
        for (int j = 0; j < kSamples; ++j) {
          const double c = std::cos(psi[j] - dir);
          // Half-and-half share of the two samples on the boundary keeps the split exact.
          const double w_up = std::abs(c) < 1e-12 ? 0.5 : (c > 0 ? 1.0 : 0.0);
          const double f = thrust / kBlades * 2.0 * (w_up * split + (1.0 - w_up) * (1.0 - split));
          fx[j] = f * std::cos(dir), fy[j] = f * std::sin(dir);
        }
        const DmstForces<double> forces{psi, fx, fy, double(kBlades)};
        std::vector<double> x = dmst.uniform_start(0.3, dir), g(x.size());
        dmst.update<double>(x, {&forces, 1}, g);
        const DmstTubeLoads<double> loads = dmst.tube_loads<double>(x, {&forces, 1});
        const double vi = uniform_velocity(loads.mean_fx_n, loads.mean_fy_n, kappa);
        const double wu = g[0], wd = g[1];
        EXPECT_NEAR(kappa * (wu + wd), vi, kCorrespondenceRel * vi) << thrust_dir_deg << " split " << split;
        EXPECT_NEAR(g[2], dir, 1e-12);
        if (split == 0.5) {
          EXPECT_NEAR(kappa * wu, vi / std::sqrt(2.0), kCorrespondenceRel * vi);
          EXPECT_NEAR(wd, (std::sqrt(2.0) - 1.0) * wu, kCorrespondenceRel * vi);
          // The blades see kappa w_u upstream and kappa (2 w_u + w_d) downstream: on average 1.207 V_i.
          std::vector<double> speed(kSamples);
          dmst.inflow_speed<double>(g, psi, speed);
          double mean = 0.0;
          for (double v : speed) mean += v / kSamples;
          EXPECT_NEAR(mean, (0.5 + 1.0 / std::sqrt(2.0)) * vi, 1e-12 * vi);
        }
      }
    }
  }
}

TEST(Dmst, Invariant13EachTubeBalancesMomentumAtTheConvergedField) {
  const std::vector<double> psi = azimuths();
  for (int n : {1, 8, 36}) {
    const DmstInflow dmst(bath(n));
    const SyntheticBlade blade;
    const Converged c = solve(dmst, blade, psi);
    const DmstForces<double> f{psi, c.fx, c.fy, double(kBlades)};
    std::vector<double> r(c.x.size());
    dmst.residual<double>(c.x, {&f, 1}, r);
    const DmstTubeLoads<double> loads = dmst.tube_loads<double>(c.x, {&f, 1});
    for (int k = 0; k < n; ++k) {
      EXPECT_GT(loads.upstream_n[k], 0.0);
      EXPECT_GT(loads.downstream_n[k], 0.0);
      EXPECT_LE(std::abs(r[dmst.upstream_index(k)]), kMomentumRel * loads.upstream_n[k]) << "n " << n << " tube " << k;
      EXPECT_LE(std::abs(r[dmst.downstream_index(k)]), kMomentumRel * loads.downstream_n[k]) << "n " << n << " tube " << k;
    }
    EXPECT_LT(std::abs(r[dmst.direction_index()]), 1e-10);
    // The induced power is at least uniform inflow's T V_i at the same thrust (momentum theory's minimum).
    const double thrust = std::hypot(loads.mean_fx_n, loads.mean_fy_n);
    const double vi = uniform_velocity(loads.mean_fx_n, loads.mean_fy_n);
    const double p = dmst.induced_power<double>(c.x, {&f, 1});
    EXPECT_GE(p, thrust * vi) << "n " << n;
    std::printf("DMST n = %d: %d iterations, thrust %.4f N, axis %.2f deg, induced power %.4f W = %.4f x T V_i\n", n,
                c.iterations, thrust, c.x[dmst.direction_index()] / kRadPerDeg, p, p / (thrust * vi));
  }
}

// First harmonics of the inflow along the orbit: uniform inflow has none.
std::pair<double, double> first_harmonic(const std::vector<double>& v) {
  const std::vector<Harmonic> h = fourier(v, 1);
  return {h[0].cosine, h[0].sine};
}

TEST(Dmst, AsymmetricLoadingShowsAsXAndYAsymmetryOfTheInflow) {
  const std::vector<double> psi = azimuths();
  const DmstInflow dmst(bath(18));
  SyntheticBlade sym;
  sym.direction = 90.0 * kRadPerDeg;
  sym.lateral = 0.0;
  sym.shape = [](double p) { return 1.0 + 0.4 * std::cos(2 * p); };  // mirror-symmetric about the Y axis
  const Converged a = solve(dmst, sym, psi);
  // Mirror tubes carry the same induction; the upstream and downstream halves do not (Y asymmetry).
  const int n = dmst.tube_pairs();
  for (int k = 0; k < n; ++k) {
    EXPECT_NEAR(a.x[dmst.upstream_index(k)], a.x[dmst.upstream_index(n - 1 - k)], 1e-10);
    EXPECT_NEAR(a.x[dmst.downstream_index(k)], a.x[dmst.downstream_index(n - 1 - k)], 1e-10);
  }
  const auto [ca, sa] = first_harmonic(a.speed);
  EXPECT_LT(std::abs(ca), 1e-10);  // no X asymmetry
  EXPECT_LT(sa, -0.05 * a.speed[90]);  // slower at the top (upstream) than at the bottom: V ~ -sin(psi)
  // More load on the +X side: larger inductions in the +X tubes, and an X asymmetry of the inflow.
  SyntheticBlade skew = sym;
  skew.shape = [](double p) { return 1.0 + 0.4 * std::cos(2 * p) + 0.3 * std::cos(p); };
  const Converged b = solve(dmst, skew, psi);
  // With the axis along +Y, beta = psi - 90 deg: tube 0 (beta = -90 deg) is the +X edge.
  EXPECT_GT(b.x[dmst.upstream_index(n / 2 - 3)], b.x[dmst.upstream_index(n / 2 + 2)]);
  const auto [cb, sb] = first_harmonic(b.speed);
  EXPECT_GT(cb, 0.01 * b.speed[90]);
  std::printf("inflow first harmonic (m/s): symmetric loading cos %.2e sin %.4f; +X-heavy loading cos %.4f sin %.4f\n", ca,
              sa, cb, sb);
}

// The tube rule (dmst.h, "Tube rule"; README): one tube pair along +Y (psi_T = 90 deg), the upstream half
// (blades at 0..180 deg) carrying a force a along +Y, the downstream half b. Samples at half steps keep every
// sample inside one window, so T_u = Nb a / 2 and T_d = Nb b / 2 exactly.
std::vector<double> update_for_half_loads(const DmstInflow& dmst, double a, double b) {
  std::vector<double> psi(kSamples), fx(kSamples, 0.0), fy(kSamples);
  for (int j = 0; j < kSamples; ++j) {
    psi[j] = 2.0 * kPi * (j + 0.5) / kSamples;
    fy[j] = psi[j] < kPi ? a : b;
  }
  const DmstForces<double> f{psi, fx, fy, double(kBlades)};
  std::vector<double> x = dmst.uniform_start(0.5, 0.5 * kPi), g(x.size());
  dmst.update<double>(x, {&f, 1}, g);
  return g;
}

TEST(Dmst, TubeRuleKeepsEachTubesMomentumWhenAHalfLoadsAgainstTheFlow) {
  const DmstGeometry geo = bath(1);
  const DmstInflow dmst(geo);
  const double two_rho_a = 2.0 * geo.density_kg_m3 * dmst.tube_area_m2(0);
  auto half = [](double f) { return kBlades * f / 2.0; };
  // Both halves with the flow: Paraschivoiu's two actuators, each balance exact.
  {
    const auto g = update_for_half_loads(dmst, 0.2, 0.1);
    const double wu = g[0], vd = 2.0 * g[0] + g[1];
    EXPECT_NEAR(two_rho_a * wu * wu, half(0.2), kCorrespondenceRel * half(0.2));
    EXPECT_NEAR(two_rho_a * vd * g[1], half(0.1), kCorrespondenceRel * half(0.2));
  }
  // Halves loaded in opposite senses: whatever the split, the tube's own momentum T_u + T_d = 2 rho A (w_u + w_d)^2
  // holds, and the velocities lie within [0, 2 s], s = w_u + w_d: the flow is the net load's.
  for (auto [a, b] : {std::pair{-0.3, 0.4}, std::pair{0.4, -0.3}, std::pair{-0.05, 0.06}, std::pair{0.06, -0.05}}) {
    const auto g = update_for_half_loads(dmst, a, b);
    const double s = g[0] + g[1], vd = 2.0 * g[0] + g[1];
    const double net = half(a) + half(b);
    EXPECT_NEAR(two_rho_a * s * s, net, kCorrespondenceRel * (std::abs(half(a)) + std::abs(half(b)))) << a << " " << b;
    EXPECT_GE(g[0], 0.0);
    EXPECT_LE(g[0], s * (1 + 1e-15));
    EXPECT_GE(vd, 0.0);
    EXPECT_LE(vd, 2.0 * s * (1 + 1e-15));
  }
  // The rule this replaced (a half loaded against the flow induces nothing and the other balances alone) made a
  // tube of two opposite halves of nearly equal size carry the larger half's flow: here 0.06 against -0.05 would
  // have given the downstream half sqrt(T_d / (2 rho A)), 2.4 times the net load's s.
  {
    const auto g = update_for_half_loads(dmst, -0.05, 0.06);
    const double s = std::sqrt((half(0.06) + half(-0.05)) / two_rho_a), alone = std::sqrt(half(0.06) / two_rho_a);
    EXPECT_EQ(g[0], 0.0);                               // the opposing first half sees nothing
    EXPECT_NEAR(g[1], s, kCorrespondenceRel * s);       // the second the net load's flow
    EXPECT_GT(alone / s, 2.4);
  }
  // A net load against the mean flow: no flow through the tube.
  for (auto [a, b] : {std::pair{-0.3, 0.2}, std::pair{0.2, -0.3}, std::pair{0.1, -0.11}}) {
    const auto g = update_for_half_loads(dmst, a, b);
    EXPECT_EQ(g[0], 0.0) << a << " " << b;
    EXPECT_EQ(g[1], 0.0) << a << " " << b;
  }
}

// The linearised update (the solve's step): with zero slopes it is update() itself; with window loads that are
// exactly linear in the window's own velocity, T_w(V) = b_w + a_w V, one step from any state lands on the tube
// rule's fixed point for those loads (update() there returns its argument), in every branch of the rule.
DmstTubeLoads<double> linear_loads(const DmstInflow& dmst, std::span<const double> x, const std::vector<double>& b,
                                   const std::vector<double>& a) {
  const int n = dmst.tube_pairs();
  DmstTubeLoads<double> l;
  l.upstream_n.resize(n), l.downstream_n.resize(n);
  for (int k = 0; k < n; ++k) {
    const double vu = x[dmst.upstream_index(k)], vd = 2.0 * vu + x[dmst.downstream_index(k)];
    l.upstream_n[k] = b[k] + a[k] * vu;
    l.downstream_n[k] = b[2 * n - 1 - k] + a[2 * n - 1 - k] * vd;
  }
  // The mean force along the state's axis, so the axis is already the fixed point's.
  l.mean_fx_n = std::cos(x[dmst.direction_index()]);
  l.mean_fy_n = std::sin(x[dmst.direction_index()]);
  return l;
}

TEST(Dmst, LinearisedUpdateWithZeroSlopesIsTheUpdate) {
  const std::vector<double> psi = azimuths();
  const DmstInflow dmst(bath(12));
  const SyntheticBlade blade;
  std::vector<double> x = dmst.uniform_start(0.6, blade.direction), speed(kSamples), fx, fy;
  x[3] *= 0.5, x[12 + 5] *= -1.0, x[24] += 0.05;  // not a fixed point, one downstream increment negative
  dmst.inflow_speed<double>(x, psi, speed);
  blade.forces<double>(psi, speed, &fx, &fy);
  const DmstForces<double> f{psi, fx, fy, kBlades};
  std::vector<double> g(x.size()), gl(x.size());
  const DmstUpdateInfo a = dmst.update<double>(x, {&f, 1}, g);
  const DmstUpdateInfo b = dmst.linearised_update(x, dmst.tube_loads<double>(x, {&f, 1}), std::vector<double>(24, 0.0), gl);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(gl[i], g[i], 1e-14 * (1.0 + std::abs(g[i]))) << i;
  EXPECT_EQ(a.unloaded_upstream_halves, b.unloaded_upstream_halves);
  EXPECT_EQ(a.unsolvable_tubes, b.unsolvable_tubes);
  std::vector<double> wrong(3, 0.0);
  EXPECT_THROW(dmst.linearised_update(x, dmst.tube_loads<double>(x, {&f, 1}), wrong, gl), std::invalid_argument);
}

TEST(Dmst, LinearisedUpdateLandsOnTheTubeRulesFixedPointForLinearLoads) {
  constexpr int n = 6;
  const DmstInflow dmst(bath(n));
  // Window order 0..2n-1 (upstream halves of tubes 0..n-1, then downstream halves of tubes n-1..0). Per tube k,
  // (b_u, b_d): both halves with the flow; upstream against it (unloaded first half); downstream against it (V_u
  // capped at s); net against the flow (no flow); an upstream load at rest of 1e-9 N (where the load changes sign);
  // both with the flow and a rising downstream load (a > 0, the edge windows').
  const std::vector<std::pair<double, double>> rest = {{0.02, 0.03}, {-0.01, 0.03}, {0.03, -0.01}, {-0.02, 0.01}, {1e-9, 0.02}, {0.01, 0.02}};
  const std::vector<std::pair<double, double>> slope = {{-3e-3, -5e-3}, {-3e-3, -4e-3}, {-2e-3, -2e-3}, {-1e-3, -1e-3}, {-3e-3, -5e-3}, {-2e-3, 1e-4}};
  std::vector<double> b(2 * n), a(2 * n);
  for (int k = 0; k < n; ++k) {
    b[k] = rest[k].first, b[2 * n - 1 - k] = rest[k].second;
    a[k] = slope[k].first, a[2 * n - 1 - k] = slope[k].second;
  }
  const double rho = AirProperties{}.density_kg_m3();
  // The tube rule's relations at a state for the linear loads there, per tube (N; round-off of loads ~0.03 N).
  auto check_tube = [&](const std::vector<double>& g, int k, const std::string& where) {
    const DmstTubeLoads<double> l = linear_loads(dmst, g, b, a);
    const double c = 2.0 * rho * dmst.tube_area_m2(k), tu = l.upstream_n[k], td = l.downstream_n[k];
    const double vu = g[dmst.upstream_index(k)], s = g[dmst.upstream_index(k)] + g[dmst.downstream_index(k)];
    if (!(tu + td > 0.0)) {  // no flow
      EXPECT_EQ(vu, 0.0) << where;
      EXPECT_EQ(s, 0.0) << where;
      return;
    }
    EXPECT_NEAR(c * s * s, tu + td, 1e-14) << where;        // the tube's own momentum
    if (tu <= 0.0) EXPECT_EQ(vu, 0.0) << where;              // a first half against the flow sees nothing
    else if (td < 0.0 && std::abs(vu - s) < 1e-12) SUCCEED();  // capped at s (second half against the flow)
    else EXPECT_NEAR(c * vu * vu, tu, 1e-14) << where;      // Paraschivoiu's first actuator
  };
  for (double start : {0.0, 0.3, 2.0}) {
    std::vector<double> x(dmst.state_size(), start);
    x[dmst.direction_index()] = 1.7;
    std::vector<double> g(x.size());
    dmst.linearised_update(x, linear_loads(dmst, x, b, a), a, g);
    // One step lands on the fixed point of every tube whose loads fall with the flow.
    for (int k = 0; k < 5; ++k) check_tube(g, k, "start " + std::to_string(start) + ", tube " + std::to_string(k));
    EXPECT_EQ(g[dmst.direction_index()], 1.7);
    // Where the upstream load at rest is 1e-9 N, the velocity is that load over the combined slope (2 c V - a ~ -a):
    // finite, where the square-root update's slope is infinite (it gives sqrt(1e-9 N / c), 660 times more).
    const double c4 = 2.0 * rho * dmst.tube_area_m2(4);
    EXPECT_NEAR(g[dmst.upstream_index(4)], 1e-9 / 3e-3, 1e-4 * 1e-9 / 3e-3);
    EXPECT_GT(std::sqrt(1e-9 / c4) / g[dmst.upstream_index(4)], 500.0);
    EXPECT_EQ(g[dmst.upstream_index(1)], 0.0);  // tube 1's first half unloaded
    EXPECT_EQ(g[dmst.upstream_index(3)], 0.0);  // tube 3 without flow
    EXPECT_EQ(g[dmst.downstream_index(3)], 0.0);
    // The rising load (tube 5) enters with its slope limited, so it takes a few more steps.
    for (int it = 0; it < 30; ++it) {
      x = g;
      dmst.linearised_update(x, linear_loads(dmst, x, b, a), a, g);
    }
    check_tube(g, 5, "start " + std::to_string(start) + ", tube 5");
  }
}

TEST(Dmst, ZeroThrustGivesZeroInflow) {
  const std::vector<double> psi = azimuths();
  const DmstInflow dmst(bath(12));
  std::vector<double> fx(kSamples, 0.0), fy(kSamples, 0.0);
  for (int j = 0; j < kSamples; ++j) fx[j] = 0.1 * std::cos(psi[j]), fy[j] = 0.1 * std::sin(psi[j]);  // averages to 0
  const DmstForces<double> f{psi, fx, fy, 4.0};
  std::vector<double> x = dmst.uniform_start(0.5, 1.0), g(x.size());
  DmstGeometry geo = bath(12);
  geo.zero_thrust_n = 1e-12;
  const DmstInflow guarded(geo);
  const DmstUpdateInfo info = guarded.update<double>(x, {&f, 1}, g);
  EXPECT_TRUE(info.zero_thrust);
  for (int i = 0; i < 24; ++i) EXPECT_EQ(g[i], 0.0);
  EXPECT_EQ(g[24], 1.0);
}

TEST(Dmst, ExactDerivativesOfTheUpdateAgreeWithCentralDifferences) {
  // g(x, s) with the blade forces a smooth function of the inflow at x and of a load scale s: derivatives with
  // respect to two inductions, the axis and s, by Jet<4>, against central differences.
  const std::vector<double> psi = azimuths();
  const DmstInflow dmst(bath(36));
  const SyntheticBlade blade;
  std::vector<double> x0 = solve(dmst, blade, psi).x;
  x0[dmst.direction_index()] = 100.3 * kRadPerDeg;  // away from a sample-arc/window-edge coincidence (a kink)
  const int iu = dmst.upstream_index(20), id = dmst.downstream_index(11), ia = dmst.direction_index();
  auto run = [&]<typename T>(std::span<const T> x, const T& scale, std::vector<T>* g) {
    std::vector<T> speed(psi.size()), fx, fy;
    dmst.inflow_speed<T>(x, psi, speed);
    blade.forces<T>(psi, speed, &fx, &fy, scale);
    const DmstForces<T> f{psi, fx, fy, double(kBlades)};
    g->resize(x.size());
    dmst.update<T>(x, {&f, 1}, *g);
  };
  using J = Jet<4>;
  std::vector<J> xj(x0.begin(), x0.end());
  xj[iu] = J::variable(x0[iu], 0), xj[id] = J::variable(x0[id], 1), xj[ia] = J::variable(x0[ia], 2);
  std::vector<J> gj;
  run(std::span<const J>(xj), J::variable(1.0, 3), &gj);
  const double step = 1e-7;
  for (int dir = 0; dir < 4; ++dir) {
    std::vector<double> xp = x0, xm = x0, gp, gm;
    double sp = 1.0, sm = 1.0;
    const int index = dir == 0 ? iu : dir == 1 ? id : ia;
    if (dir < 3) xp[index] += step, xm[index] -= step; else sp += step, sm -= step;
    run(std::span<const double>(xp), sp, &gp);
    run(std::span<const double>(xm), sm, &gm);
    double scale = 0.0;
    for (const J& v : gj) scale = std::max(scale, std::abs(v.d[dir]));
    ASSERT_GT(scale, 0.0) << dir;
    for (std::size_t i = 0; i < gj.size(); ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * step);
      // Plus the difference quotient's own round-off, a few ulps of g over the step.
      const double roundoff = 8.0 * std::numeric_limits<double>::epsilon() * std::abs(gj[i].v) / step;
      EXPECT_NEAR(gj[i].d[dir], fd, kDerivativeRel * std::max(std::abs(fd), 1e-3 * scale) + roundoff)
          << "g[" << i << "] dir " << dir;
    }
  }
}

TEST(Dmst, InvalidGeometryIsASpecificError) {
  std::string why;
  DmstGeometry g = bath(0);
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("tube_pairs"), std::string::npos) << why;
  EXPECT_THROW(DmstInflow{g}, std::invalid_argument);
  g = bath(4);
  g.density_kg_m3 = -1.0;
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("density"), std::string::npos) << why;
  const DmstInflow dmst(bath(4));
  std::vector<double> x(3), g2(3);
  const std::vector<double> psi = azimuths(), f(kSamples, 0.0);
  const DmstForces<double> forces{psi, f, f, 1.0};
  EXPECT_THROW(dmst.update<double>(x, {&forces, 1}, g2), std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::rotor
