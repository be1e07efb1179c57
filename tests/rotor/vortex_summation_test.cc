// The vortex sums (summation.h): the Vatistas kernel, the tree code and the fast multipole method
// against the plain direct sum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "cyclo/rotor/vortex/summation.h"

namespace cyclo::rotor::vortex {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TEST(BlobKernel, IsThePointVortexOutsideTheCoreAndVatistasInside) {
  double u, v;
  blob_velocity(2.0, 0.0, kTwoPi, 1e-3, &u, &v);  // Gamma = 2 pi at distance 2: |u| = 1/2
  EXPECT_NEAR(u, 0.0, 1e-15);
  EXPECT_NEAR(v, 0.5, 1e-12);                    // counter-clockwise: +Y on the +X side
  blob_velocity(0.0, 0.5, kTwoPi, 1.0, &u, &v);  // r = 0.5, r_c = 1: r / sqrt(r^4 + r_c^4)
  EXPECT_NEAR(u, -0.5 / std::sqrt(0.0625 + 1.0), 1e-15);
  EXPECT_NEAR(v, 0.0, 1e-15);
  blob_velocity(0.0, 0.0, 1.0, 0.0, &u, &v);  // itself, no core: nothing, not NaN
  EXPECT_EQ(u, 0.0);
  EXPECT_EQ(v, 0.0);
}

// A wake-like cloud: clustered sheets of blobs of both signs over several scales.
BlobSet cloud(int n, unsigned seed, bool equal_cores = false) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  BlobSet s;
  for (int i = 0; i < n; ++i) {
    const double t = uni(rng);
    const int sheet = i % 5;
    const double x = 0.3 * sheet + 2.0 * t * t + 0.01 * g(rng),
                 y = 0.2 * std::sin(7.0 * t + sheet) + 0.01 * g(rng);
    const double core = 0.002 + 0.002 * uni(rng);
    s.push_back(x, y, (sheet % 2 ? -1.0 : 1.0) * 0.01 * (0.5 + uni(rng)), equal_cores ? 0.003 : core);
  }
  return s;
}

double max_error(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& ur,
                 const std::vector<double>& vr) {
  double err = 0.0, ref = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    err = std::max(err, std::hypot(u[i] - ur[i], v[i] - vr[i]));
    ref = std::max(ref, std::hypot(ur[i], vr[i]));
  }
  return err / ref;
}

// Tolerance: theta = 0.5, p = 10 (the defaults) bounds each cell's truncation by 0.5^11 / 0.5 = 9.8e-4
// of its |Gamma| / (2 pi (d - r)); summed over cells the worst velocity error stays well below that
// share of the largest velocity. Measured at p = 10, leaves of 64: 3.3e-6 (FMM, this cloud), within the
// summation's stated budget of 1e-5 (README, "Cost"); 1e-4 is asserted.
constexpr double kTreeTolerance = 1e-4;

TEST(TreeCode, MatchesTheDirectSumAtSeparateTargets) {
  const BlobSet s = cloud(3000, 1);
  const BlobSet t = cloud(700, 2);
  std::vector<double> u(t.size()), v(t.size()), ur(t.size()), vr(t.size());
  SummationOptions o;
  o.direct_below_pairs = 0.0;  // force the tree
  induced_velocities(s, t.x, t.y, u, v, o);
  induced_velocities_direct(s, t.x, t.y, ur, vr);
  EXPECT_LT(max_error(u, v, ur, vr), kTreeTolerance);
}

TEST(FastMultipole, MatchesTheDirectSumAtTheSources) {
  const BlobSet s = cloud(4000, 3);
  std::vector<double> u(s.size()), v(s.size()), ur(s.size()), vr(s.size());
  SummationOptions o;
  o.direct_below_pairs = 0.0;
  self_induced_velocities(s, u, v, o);
  induced_velocities_direct(s, s.x, s.y, ur, vr);
  EXPECT_LT(max_error(u, v, ur, vr), kTreeTolerance);
}

TEST(FastMultipole, ConservesTheImpulseOfAFreeCloudToTheExpansionError) {
  // sum Gamma_k u_k = 0 exactly for an antisymmetric kernel (a free vortex system keeps its impulse):
  // blobs with one core (the kernel takes the source's core, so unequal cores are not antisymmetric).
  // The expansions break the symmetry at the level of their error.
  const BlobSet s = cloud(4000, 4, true);
  std::vector<double> u(s.size()), v(s.size());
  SummationOptions o;
  o.direct_below_pairs = 0.0;
  self_induced_velocities(s, u, v, o);
  double gx = 0.0, gy = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    gx += s.gamma[i] * u[i], gy += s.gamma[i] * v[i];
    scale += std::abs(s.gamma[i]) * std::hypot(u[i], v[i]);
  }
  EXPECT_LT(std::hypot(gx, gy), kTreeTolerance * scale);
}

TEST(Summation, ThreadCountDoesNotChangeTheResult) {
  const BlobSet s = cloud(3000, 5);
  SummationOptions one, two;
  one.threads = 1, two.threads = 2;
  one.direct_below_pairs = two.direct_below_pairs = 0.0;
  std::vector<double> u1(s.size()), v1(s.size()), u2(s.size()), v2(s.size());
  self_induced_velocities(s, u1, v1, one);
  self_induced_velocities(s, u2, v2, two);
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(u1[i], u2[i]) << i;
    ASSERT_EQ(v1[i], v2[i]) << i;
  }
}

TEST(Summation, FastDirectKernelAgreesWithTheExactOne) {
  // The AVX2 kernel takes 1/sqrt from a single-precision estimate and two Newton steps.
  const BlobSet s = cloud(500, 6);
  std::vector<double> u(s.size()), v(s.size()), ur(s.size()), vr(s.size());
  SummationOptions o;
  o.method = SummationOptions::Method::kDirect;
  induced_velocities(s, s.x, s.y, u, v, o);
  induced_velocities_direct(s, s.x, s.y, ur, vr);
  EXPECT_LT(max_error(u, v, ur, vr), 1e-12);
}

TEST(Summation, EveryDirectKernelHereAgreesWithTheExactOne) {
  // The sums take the fastest kernel the processor has; the others are exercised here (AVX-512:
  // 14-bit estimate and two Newton steps; AVX2: single-precision estimate and two Newton steps).
  const BlobSet s = cloud(500, 8);
  std::vector<double> u(s.size()), v(s.size()), ur(s.size()), vr(s.size());
  induced_velocities_direct(s, s.x, s.y, ur, vr);
  const std::vector<std::string> kernels = direct_kernels();
  ASSERT_EQ(kernels.back(), "exact");
  for (const std::string& k : kernels) {
    induced_velocities_direct_with(k, s, s.x, s.y, u, v);
    EXPECT_LT(max_error(u, v, ur, vr), 1e-12) << k;
  }
  EXPECT_THROW(induced_velocities_direct_with("sse9", s, s.x, s.y, u, v), std::invalid_argument);
}

TEST(Summation, RejectsBadInput) {
  const BlobSet s = cloud(10, 7);
  std::vector<double> tx(3), ty(2), u(3), v(3);
  EXPECT_THROW(induced_velocities(s, tx, ty, u, v, SummationOptions{}), std::invalid_argument);
  SummationOptions o;
  o.opening_angle = 1.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("opening angle"), std::string::npos);
  std::vector<double> su(s.size()), sv(s.size() + 1);
  EXPECT_THROW(self_induced_velocities(s, su, sv, SummationOptions{}), std::invalid_argument);
  // No sources: zero velocity.
  std::vector<double> tu(3, 1.0), tv(3, 1.0), ty3(3);
  induced_velocities(BlobSet{}, tx, ty3, tu, tv, SummationOptions{});
  EXPECT_EQ(tu[0], 0.0);
  EXPECT_EQ(tv[2], 0.0);
}

}  // namespace
}  // namespace cyclo::rotor::vortex
