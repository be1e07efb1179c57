// The closed-loop controller (controller.h) on exactly linear plants z = z0 + T u, where every expected value
// follows in closed form: the optimum u* = -T^+ z0, the fixed-gain loop's error recursion, the estimators'
// posterior covariance.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <random>

#include "cyclo/hhc/campaign_simulation.h"
#include "cyclo/hhc/controller.h"
#include "cyclo/rig/identification.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

constexpr double kDeg = kRadPerDeg;
// "No noise": the controller's stated measurement sd, 1e-6 of the z entries (about 0.05) on these plants.
constexpr double kTinySd = 5e-8;
// One exact step: the inputs agree with u* to round-off (the 8 x 4 pseudo-inverse by SVD).
constexpr double kOneStepRelTol = 1e-9;
// Converged: after the loop, |u - u*| / |u*|; the stated measurement sd (above) weighs the prior 1e-7 of the data.
constexpr double kConvergedRelTol = 1e-5;
// The fixed-gain error recursion |e_{k+1}| / |e_k| = |1 - alpha e^{i phi}|, to round-off on a linear plant.
constexpr double kRateTol = 1e-9;

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed, double scale) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd t(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) t(i, j) = scale * n(gen);
  return t;
}

// Block-diagonal rotation by phi in each harmonic's (sine, cosine) plane.
Eigen::MatrixXd rotation(int inputs, double phi) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(inputs, inputs);
  for (int h = 0; 2 * h < inputs; ++h) {
    r(2 * h, 2 * h) = std::cos(phi), r(2 * h, 2 * h + 1) = -std::sin(phi);
    r(2 * h + 1, 2 * h) = std::sin(phi), r(2 * h + 1, 2 * h + 1) = std::cos(phi);
  }
  return r;
}

struct Plant {
  std::vector<int> harmonics = {3, 5};
  Eigen::MatrixXd t;
  Eigen::VectorXd z0, u_star;
  double j_star = 0;
  // 8 outputs, 4 inputs: z cannot be cancelled (J* > 0, about 0.2 % of J(0)), as on the rotor.
  explicit Plant(Eigen::MatrixXd tt, unsigned seed = 11) : t(std::move(tt)) {
    if (t.cols() == 2) harmonics = {3};
    u_star.resize(t.cols());
    for (Eigen::Index k = 0; k < u_star.size(); ++k) u_star[k] = (2.0 - 0.7 * k) * kDeg;
    Eigen::VectorXd off = random_matrix(int(t.rows()), 1, seed, 3e-5).col(0);
    off -= t * t.colPivHouseholderQr().solve(off);  // the part of z no input reaches
    z0 = -t * u_star + off;
    j_star = off.squaredNorm();
  }
  LinearResponse response() const { return LinearResponse(harmonics, z0, t); }
};

ControllerOptions options(Identification id, std::vector<int> harmonics = {3, 5}) {
  ControllerOptions o;
  o.identification = id;
  o.harmonics = std::move(harmonics);
  o.measurement_sd = Eigen::VectorXd::Constant(1, kTinySd);
  o.max_amplitude_rad = {60.0 * kDeg};
  return o;
}

// Drives the controller on a noise-free plant for `steps` control runs, returning the inputs of each.
std::vector<Eigen::VectorXd> drive(const ResponseModel& plant, Controller* c, int steps) {
  std::vector<Eigen::VectorXd> us;
  for (int k = 0; k < steps; ++k) {
    const ControllerStep s = c->next_input();
    EXPECT_TRUE(s.usable()) << s.message;
    if (!s.usable()) break;
    c->add_run(s.u, plant.Evaluate(s.u, nullptr).z, RunKind::kControl);
    us.push_back(s.u);
  }
  return us;
}

void perturb(const ResponseModel& plant, Controller* c, double amplitude) {
  for (int k = 0; k < plant.input_count(); ++k) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(plant.input_count());
    u[k] = amplitude;
    c->add_run(u, plant.Evaluate(u, nullptr).z, RunKind::kPerturbation);
  }
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

constexpr Identification kAll[] = {Identification::kFixed, Identification::kBatch, Identification::kRls,
                                   Identification::kKalman};

TEST(Controller, ExactMatrixReachesTheOptimumInOneStepWithEveryStrategy) {
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const LinearResponse plant = f.response();
  const Eigen::VectorXd zb = plant.Evaluate(Eigen::VectorXd::Zero(4), nullptr).z;
  for (Identification id : kAll) {
    for (Update up : {Update::kDeterministic}) {
      ControllerOptions o = options(id);
      o.update = up;
      Controller from_model(o, zb, f.t);
      const auto u1 = drive(plant, &from_model, 1);
      ASSERT_EQ(u1.size(), 1u);
      EXPECT_LT(rel(u1[0], f.u_star), kOneStepRelTol) << to_string(id) << " from the model matrix";
      // Perturbation runs identify the linear plant exactly, so the first control step is the optimum too.
      Controller from_runs(o, zb, Eigen::MatrixXd());
      EXPECT_EQ(from_runs.next_input().status, ProposalStatus::kNeedsRuns);
      perturb(plant, &from_runs, 3.0 * kDeg);
      const auto v1 = drive(plant, &from_runs, 1);
      ASSERT_EQ(v1.size(), 1u);
      EXPECT_LT(rel(v1[0], f.u_star), 1e3 * kOneStepRelTol) << to_string(id) << " from perturbation runs";
      // The measured J there is the analytic optimum J* = |z0 - T T^+ z0|^2.
      EXPECT_NEAR(from_runs.measured_j().back(), f.j_star, 1e-9 * f.j_star);
    }
  }
}

TEST(Controller, IdentifyingStrategiesConvergeToTheOptimumFromAWrongMatrix) {
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const LinearResponse plant = f.response();
  const Eigen::VectorXd zb = plant.Evaluate(Eigen::VectorXd::Zero(4), nullptr).z;
  // A start matrix 30 % too small, rotated 25 deg and with 20 % scatter: its column space differs from T's.
  const Eigen::MatrixXd tc = 0.7 * f.t * rotation(4, 25.0 * kDeg) + random_matrix(8, 4, 99, 0.01);
  for (Identification id : {Identification::kBatch, Identification::kRls, Identification::kKalman}) {
    for (Update up : {Update::kDeterministic, Update::kCautious}) {
      ControllerOptions o = options(id);
      o.update = up;
      // The plant does not drift: Q = 0. With Q > 0 the filter forgets old runs, and once the steps die away
      // the latest runs no longer determine T, so the loop can stop a little short of u* (on this plant with
      // the default Q, 0.1 % above J*): forgetting is for plants that drift, at the price of excitation.
      o.process_sd_z0_fraction = 0;
      o.process_sd_matrix_fraction = 0;
      Controller c(o, zb, tc);
      const auto us = drive(plant, &c, 30);
      ASSERT_EQ(us.size(), 30u);
      EXPECT_LT(rel(us.back(), f.u_star), kConvergedRelTol) << to_string(id) << " " << to_string(up);
      EXPECT_NEAR(c.measured_j().back(), f.j_star, kConvergedRelTol * f.j_star + 1e-14);
    }
  }
}

TEST(Controller, FixedGainLoopWithAWrongMatrixConvergesToItsAnalyticFixedPoint) {
  // u_{k+1} = u_k - Tc^+ z_k stops where Tc^+ z(u) = 0: u_f = -(Tc^+ T)^-1 Tc^+ z0, not u* when Tc's column
  // space differs from T's and z cannot be cancelled. It gets there when the eigenvalues of I - Tc^+ T lie
  // inside the unit circle (checked first).
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const LinearResponse plant = f.response();
  const Eigen::VectorXd zb = plant.Evaluate(Eigen::VectorXd::Zero(4), nullptr).z;
  const Eigen::MatrixXd tc = f.t + random_matrix(8, 4, 99, 0.015);
  const Eigen::MatrixXd tcp = tc.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd iter = Eigen::MatrixXd::Identity(4, 4) - tcp * f.t;
  const double radius = iter.eigenvalues().cwiseAbs().maxCoeff();
  ASSERT_LT(radius, 0.95);
  const int steps = int(std::ceil(std::log(1e-11) / std::log(radius)));
  const Eigen::VectorXd uf = -(tcp * f.t).inverse() * (tcp * f.z0);
  Controller c(options(Identification::kFixed), zb, tc);
  const auto us = drive(plant, &c, steps);
  EXPECT_LT(rel(us.back(), uf), 1e-8);
  EXPECT_GT(rel(uf, f.u_star), 1e-3);  // and that point is not the optimum
}

// --- The rotated plant: T_p = T_c R(phi) in each harmonic's sine-cosine plane ------------------------------
//
// With T_c = sqrt(g) Q (orthonormal columns Q), T_c^+ T_p = R and the fixed-gain loop's error obeys
// e_{k+1} = (I - alpha R) e_k, where alpha = 1 for the deterministic update and, for the cautious one with start
// matrix uncertainty r (each entry's sd = r x the RMS entry), alpha = 1 / (1 + r^2): the expected-J penalty is
// sum_i w_i du^T P_i du = r^2 g |du|^2 beside the Gauss-Newton g |du|^2. I - alpha R is |1 - alpha e^{i phi}|
// times a rotation, so |e_{k+1}| / |e_k| = sqrt(1 - 2 alpha cos phi + alpha^2) exactly:
//   deterministic: 2 sin(phi / 2): 0.684 at 40 deg (converges), 1 at 60 deg, > 1 beyond (diverges);
//   cautious:      converges while alpha < 2 cos phi, e.g. r = 1 (alpha = 1/2) up to 75.5 deg.
// The issue expected the fixed matrix to fail at 40 deg; theory says it converges there at 0.684 per step.
struct Rotated {
  int inputs;
  Eigen::MatrixXd tc, tp;
  Plant plant;
  Rotated(double phi_deg, int in = 4)
      : inputs(in),
        tc(orthonormal(8, in) * 0.05),
        tp(tc * rotation(in, phi_deg * kDeg)),
        plant(tp) {}
  static Eigen::MatrixXd orthonormal(int rows, int cols) {
    const Eigen::MatrixXd a = random_matrix(rows, cols, 3, 1.0);
    return Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ() * Eigen::MatrixXd::Identity(rows, cols);
  }
};

double fixed_rate(double phi_deg, double alpha) {
  const double c = std::cos(phi_deg * kDeg);
  return std::sqrt(1.0 - 2.0 * alpha * c + alpha * alpha);
}

void expect_rate(const Rotated& r, Update up, double r_fraction, double alpha, double phi_deg, int steps) {
  const LinearResponse plant = r.plant.response();
  const Eigen::VectorXd zb = plant.Evaluate(Eigen::VectorXd::Zero(r.inputs), nullptr).z;
  ControllerOptions o = options(Identification::kFixed, r.plant.harmonics);
  o.update = up;
  o.start_matrix_sd_fraction = r_fraction;
  o.max_amplitude_rad = {3.0};  // no limit in reach: the pure recursion
  Controller c(o, zb, r.tc);
  const auto us = drive(plant, &c, steps);
  ASSERT_EQ(int(us.size()), steps);
  double prev = r.plant.u_star.norm();  // e_0 = -u*
  const double expected = fixed_rate(phi_deg, alpha);
  for (int k = 0; k < steps; ++k) {
    const double e = (us[k] - r.plant.u_star).norm();
    EXPECT_NEAR(e / prev, expected, kRateTol) << "step " << k + 1 << " at " << phi_deg << " deg";
    prev = e;
  }
}

TEST(RotatedPlant, FixedMatrixConvergesAt40DegAtTheRate2Sin20) {
  EXPECT_NEAR(fixed_rate(40, 1.0), 2 * std::sin(20 * kDeg), 1e-15);
  EXPECT_NEAR(2 * std::sin(20 * kDeg), 0.684, 5e-4);
  expect_rate(Rotated(40), Update::kDeterministic, 0.5, 1.0, 40, 8);
}

TEST(RotatedPlant, FixedMatrixIsNeutralAt60AndDivergesBeyond) {
  expect_rate(Rotated(60), Update::kDeterministic, 0.5, 1.0, 60, 6);
  EXPECT_GT(fixed_rate(75, 1.0), 1.2);
  expect_rate(Rotated(75), Update::kDeterministic, 0.5, 1.0, 75, 6);
}

TEST(RotatedPlant, CautiousUpdateRelaxesTheFixedLoopByOneOverOnePlusRSquared) {
  // r = 1: alpha = 1/2. At 70 deg the deterministic loop diverges (1.147), the cautious one converges (0.953);
  // at 40 deg caution costs a little speed (0.696 against 0.684).
  EXPECT_GT(fixed_rate(70, 1.0), 1.0);
  EXPECT_LT(fixed_rate(70, 0.5), 1.0);
  expect_rate(Rotated(70), Update::kCautious, 1.0, 0.5, 70, 8);
  expect_rate(Rotated(40), Update::kCautious, 1.0, 0.5, 40, 8);
  // One harmonic alone behaves the same (the recursion is per (sine, cosine) plane).
  expect_rate(Rotated(70, 2), Update::kCautious, 1.0, 0.5, 70, 8);
}

TEST(RotatedPlant, IdentifyingStrategiesConvergeWhereTheFixedMatrixDiverges) {
  for (double phi : {40.0, 75.0, 120.0}) {
    const Rotated r(phi);
    const LinearResponse plant = r.plant.response();
    const Eigen::VectorXd zb = plant.Evaluate(Eigen::VectorXd::Zero(4), nullptr).z;
    for (Identification id : {Identification::kBatch, Identification::kRls, Identification::kKalman}) {
      ControllerOptions o = options(id);
      Controller c(o, zb, r.tc);
      const auto us = drive(plant, &c, 10);
      ASSERT_EQ(us.size(), 10u);
      EXPECT_LT(rel(us.back(), r.plant.u_star), kConvergedRelTol) << to_string(id) << " at " << phi << " deg";
    }
  }
}

TEST(RotatedPlant, SimulatedCampaignStopsWithoutReachingTheTargetWhenTheFixedLoopDiverges) {
  const Rotated r(75);
  const LinearResponse plant = r.plant.response();
  const LinearResponse model(r.plant.harmonics, r.plant.z0, r.tc);
  CampaignSimulationOptions o;
  o.controller = options(Identification::kFixed);
  o.controller.max_amplitude_rad = {10.0 * kDeg};
  // The adaptive loop's first steps on a matrix 75 deg wrong raise J several-fold before its runs determine T:
  // neither the divergence nor the stall rule may end it then.
  o.controller.divergence_factor = 1e3;
  o.controller.stall_iterations = 10;
  o.controller.max_iterations = 30;
  const CampaignSimulation s = simulate_campaign(plant, model, o, {}, nullptr);
  EXPECT_TRUE(s.status == LoopStatus::kDiverged || s.status == LoopStatus::kNoProgress) << s.message;
  EXPECT_EQ(s.cams_to_v_reduction[1], -1);
  o.controller.identification = Identification::kRls;
  const CampaignSimulation a = simulate_campaign(plant, model, o, {}, nullptr);
  EXPECT_EQ(a.status, LoopStatus::kTargetReached) << a.message;
}

// --- Estimators with noise: the stated covariance ---------------------------------------------------------
//
// The normalised estimation error NEES = sum_i (x_i - xhat_i)^T P_i^-1 (x_i - xhat_i), x_i = [z0_i; T_i^T u_ref],
// is chi-squared with m (p + 1) degrees of freedom when P is the true error covariance. The model-matrix start is
// exactly Bayesian when the plant's T is drawn from the stated prior (T_c + r rms(T_c) N(0, 1) per entry): the
// posterior is then exact whatever inputs the closed loop chooses, and its NEES exactly chi-squared. Over 40
// fixed seeds the sum has 40 m (p + 1) degrees of freedom; the test asks it to lie between the 0.1 % and
// 99.9 % quantiles. (Kalman with Q = 0 and rls with lambda = 1 are the same filter; both code paths are checked.)
constexpr int kSeeds = 40;
constexpr double kLowQuantile = 0.001, kHighQuantile = 0.999;

double nees(const ControllerEstimate& e, const Eigen::MatrixXd& t, const Eigen::VectorXd& z0) {
  double sum = 0;
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    Eigen::VectorXd err(t.cols() + 1);
    err[0] = z0[i] - e.z0[i];
    err.tail(t.cols()) = (t.row(i) - e.t.row(i)).transpose() * kDeg;
    sum += err.dot(e.covariance[i].ldlt().solve(err));
  }
  return sum;
}

struct NoisyCase {
  double noise = 1e-3;  // z entries are about 0.05
  int iterations = 8;
};

TEST(Estimators, NeesIsChiSquaredWhenThePlantIsDrawnFromThePrior) {
  const int m = 8, p = 2;
  const Eigen::MatrixXd tc = random_matrix(m, p, 5, 0.05);
  const double r = 0.5, rms = tc.norm() / std::sqrt(double(m * p));
  const Eigen::VectorXd u_star = (Eigen::VectorXd(2) << 2.0 * kDeg, -1.0 * kDeg).finished();
  const NoisyCase nc;
  const boost::math::chi_squared chi(kSeeds * m * (p + 1));
  for (Identification id : {Identification::kRls, Identification::kKalman}) {
    double sum = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Eigen::MatrixXd tp = tc + r * rms * random_matrix(m, p, 1000 + seed, 1.0);
      const Eigen::VectorXd z0 = -tp * u_star + random_matrix(m, 1, 2000 + seed, 0.004).col(0);
      const LinearResponse plant({3}, z0, tp), model({3}, z0, tc);
      CampaignSimulationOptions o;
      o.controller = options(id, {3});
      o.controller.measurement_sd = Eigen::VectorXd::Constant(1, nc.noise);
      o.controller.start_matrix_sd_fraction = r;
      o.controller.process_sd_matrix_fraction = 0, o.controller.process_sd_z0_fraction = 0;
      o.controller.max_iterations = nc.iterations;
      o.controller.target_reduction_j = 0.999999;
      o.rig.measurement_sd = Eigen::VectorXd::Constant(1, nc.noise);
      o.seed = static_cast<unsigned long long>(seed);
      const CampaignSimulation s = simulate_campaign(plant, model, o, {}, nullptr);
      ASSERT_TRUE(s.usable()) << s.message;
      sum += nees(s.estimate, tp, z0);
    }
    EXPECT_GT(sum, boost::math::quantile(chi, kLowQuantile)) << to_string(id);
    EXPECT_LT(sum, boost::math::quantile(chi, kHighQuantile)) << to_string(id);
  }
}

TEST(Estimators, NeesIsChiSquaredFromPerturbationRunsOnAFixedPlant) {
  // Frequentist: one plant, the noise varies. The perturbation runs fix the start (sigma^2 (Phi^T Phi)^-1 is
  // the exact covariance of that fit); the closed-loop runs after it choose their inputs from past noise, which
  // the covariance ignores, so chi-squared is the large-sample law here. Same seeds and quantiles.
  const int m = 8, p = 2;
  const Eigen::MatrixXd tp = random_matrix(m, p, 5, 0.05);
  const Eigen::VectorXd u_star = (Eigen::VectorXd(2) << 2.0 * kDeg, -1.0 * kDeg).finished();
  const Eigen::VectorXd z0 = -tp * u_star + random_matrix(m, 1, 77, 0.004).col(0);
  const LinearResponse plant({3}, z0, tp);
  const NoisyCase nc;
  const boost::math::chi_squared chi(kSeeds * m * (p + 1));
  for (Identification id : {Identification::kRls, Identification::kKalman, Identification::kBatch}) {
    double sum = 0, first_error = 0, last_error = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      CampaignSimulationOptions o;
      o.controller = options(id, {3});
      o.controller.measurement_sd = Eigen::VectorXd::Constant(1, nc.noise);
      o.controller.process_sd_matrix_fraction = 0, o.controller.process_sd_z0_fraction = 0;
      o.controller.max_iterations = nc.iterations;
      o.controller.target_reduction_j = 0.999999;
      o.start = Start::kPerturbations;
      o.perturbation_both_signs = true;
      o.rig.measurement_sd = Eigen::VectorXd::Constant(1, nc.noise);
      o.seed = static_cast<unsigned long long>(seed);
      const CampaignSimulation s = simulate_campaign(plant, plant, o, {}, nullptr);
      ASSERT_TRUE(s.usable()) << s.message;
      sum += nees(s.estimate, tp, z0);
      for (const auto& run : s.runs)  // after the first run that identifies T
        if (std::isfinite(run.matrix_error)) { first_error += run.matrix_error; break; }
      last_error += s.runs.back().matrix_error;
    }
    EXPECT_GT(sum, boost::math::quantile(chi, kLowQuantile)) << to_string(id);
    EXPECT_LT(sum, boost::math::quantile(chi, kHighQuantile)) << to_string(id);
    // More runs, a better matrix (averaged over the seeds).
    EXPECT_LT(last_error, first_error) << to_string(id);
  }
}

TEST(Estimators, KalmanProcessNoiseOnAStaticPlantStatesAConservativeCovariance) {
  // With Q > 0 and a plant that does not drift, P overstates the error: NEES below its chi-squared mean.
  const int m = 8, p = 2;
  const Eigen::MatrixXd tp = random_matrix(m, p, 5, 0.05);
  const Eigen::VectorXd z0 = -tp * Eigen::Vector2d(2.0 * kDeg, -1.0 * kDeg) + random_matrix(m, 1, 77, 0.004).col(0);
  const LinearResponse plant({3}, z0, tp);
  double sum = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    CampaignSimulationOptions o;
    o.controller = options(Identification::kKalman, {3});
    o.controller.measurement_sd = Eigen::VectorXd::Constant(1, 1e-3);
    o.controller.process_sd_matrix_fraction = 0.05;
    o.controller.max_iterations = 8;
    o.controller.target_reduction_j = 0.999999;
    o.start = Start::kPerturbations;
    o.rig.measurement_sd = Eigen::VectorXd::Constant(1, 1e-3);
    o.seed = static_cast<unsigned long long>(seed);
    sum += nees(simulate_campaign(plant, plant, o, {}, nullptr).estimate, tp, z0);
  }
  EXPECT_LT(sum, kSeeds * m * (p + 1));
}

TEST(Estimators, BatchOnTheBaselineAndOneRunPerInputIsTheCampaignIdentification) {
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const LinearResponse plant = f.response();
  std::mt19937_64 gen(3);
  std::normal_distribution<double> n(0.0, 1e-3);
  auto noisy = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd z = plant.Evaluate(u, nullptr).z;
    for (auto& v : z) v += n(gen);
    return z;
  };
  const Eigen::VectorXd zb = noisy(Eigen::VectorXd::Zero(4));
  Controller c(options(Identification::kBatch), zb, Eigen::MatrixXd());
  std::vector<rig::IdentificationRun> runs;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(4);
    u[k] = (2.0 + k) * kDeg;
    const Eigen::VectorXd z = noisy(u);
    c.add_run(u, z, RunKind::kPerturbation);
    runs.push_back({u, z});
  }
  const rig::Identification id = rig::identify(zb, runs);
  const ControllerEstimate e = c.estimate();
  ASSERT_TRUE(e.identified);
  EXPECT_LT((e.t - id.T).norm() / id.T.norm(), 1e-10);
  EXPECT_LT((e.z0 - zb).norm() / zb.norm(), 1e-10);
}

TEST(Controller, PredictionCarriesTheEstimatorsUncertainty) {
  // From the model matrix with r = 0.5 and nothing else, the prediction at u has Var z_i = sigma_i^2 +
  // s^2 |u / u_ref|^2 (s = r rms(T) per u_ref), and E J = |zhat|^2 + sum var_i.
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const Eigen::VectorXd zb = f.z0;
  ControllerOptions o = options(Identification::kRls);
  o.measurement_sd = Eigen::VectorXd::Constant(1, 1e-3);
  const Controller c(o, zb, f.t);
  const Eigen::VectorXd u = f.u_star;
  const ControllerStep s = c.predict(u);
  const double sref = 0.5 * (f.t * kDeg).norm() / std::sqrt(32.0);
  const double var = 1e-6 + sref * sref * (u / kDeg).squaredNorm();
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(s.predicted_z_sd[i], std::sqrt(var), 1e-12);
  EXPECT_NEAR(s.predicted_j, (zb + f.t * u).squaredNorm() + 8 * var, 1e-15);
  EXPECT_GT(s.predicted_j_sd, 0);
}

TEST(Controller, LimitsScaleTheStepAndTheAmplitudeBack) {
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const LinearResponse plant = f.response();
  ControllerOptions o = options(Identification::kFixed);
  o.max_step_rad = {0.5 * kDeg};
  Controller c(o, f.z0, f.t);
  const ControllerStep s = c.next_input();
  EXPECT_TRUE(s.step_limited);
  EXPECT_NEAR(std::hypot(s.u[0], s.u[1]), 0.5 * kDeg, 1e-15);
  o.max_step_rad.clear();
  o.max_amplitude_rad = {1.0 * kDeg, 0.2 * kDeg};
  Controller a(o, f.z0, f.t);
  const ControllerStep t = a.next_input();
  EXPECT_TRUE(t.amplitude_limited);
  EXPECT_NEAR(std::hypot(t.u[2], t.u[3]), 0.2 * kDeg, 1e-15);
  (void)plant;
}

TEST(Controller, StoppingRule) {
  const Plant f(random_matrix(8, 4, 7, 0.05));
  const LinearResponse plant = f.response();
  ControllerOptions o = options(Identification::kFixed);
  o.target_reduction_j = 1.0 - 2.0 * f.j_star / f.z0.squaredNorm();  // reachable
  Controller c(o, f.z0, f.t);
  EXPECT_EQ(c.status(), LoopStatus::kRunning);
  drive(plant, &c, 1);
  EXPECT_EQ(c.status(), LoopStatus::kTargetReached);
  o.target_reduction_j = 1.0 - 0.5 * f.j_star / f.z0.squaredNorm();  // beyond the optimum: stalls
  o.stall_iterations = 2;
  Controller d(o, f.z0, f.t);
  drive(plant, &d, 2);
  EXPECT_EQ(d.status(), LoopStatus::kRunning);
  drive(plant, &d, 1);
  EXPECT_EQ(d.status(), LoopStatus::kNoProgress);
  // A run far worse than the baseline.
  Controller e(o, f.z0, f.t);
  e.add_run(Eigen::VectorXd::Constant(4, 30 * kDeg), 10 * f.z0, RunKind::kControl);
  EXPECT_EQ(e.status(), LoopStatus::kDiverged);
  o.max_iterations = 1;
  o.stall_iterations = 5;
  Controller g(o, f.z0, f.t);
  drive(plant, &g, 1);
  EXPECT_EQ(g.status(), LoopStatus::kIterationLimit);
}

// validate() names the member by its path; an angle keeps its unit and the given number (radians), so a front
// end can quote it in degrees; IsValid's sentence is the message.
TEST(Controller, ValidateNamesTheMemberAndAnAnglesUnit) {
  ControllerOptions o = options(Identification::kRls);
  EXPECT_FALSE(o.validate(8));
  o.harmonics = {3, 5};
  o.max_amplitude_rad = {0.1, -0.02};
  auto v = o.validate(8);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "max_amplitude_rad.1");
  EXPECT_EQ(v->unit, "rad");
  EXPECT_EQ(v->value, -0.02);
  std::string why;
  EXPECT_FALSE(o.IsValid(8, &why));
  EXPECT_EQ(why, v->message);
  o = options(Identification::kRls);
  o.step_weights = Eigen::VectorXd::Constant(1, -5.0);
  v = o.validate(8);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "step_weights.0");
  EXPECT_EQ(v->unit, "1/rad^2");
  o = options(Identification::kRls);
  o.harmonics = {3, 3};
  v = o.validate(8);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "harmonics.1");
  EXPECT_EQ(v->kind, rotor::Violation::kInvalid);
  o = options(Identification::kRls);
  o.divergence_factor = 1;
  v = o.validate(8);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "divergence_factor");
  EXPECT_TRUE(v->unit.empty());
  EXPECT_EQ(v->got, "1");
  o = options(Identification::kRls);
  o.reference_z = Eigen::VectorXd::Zero(3);
  EXPECT_FALSE(o.validate(-1));  // sizes only against a model
  ASSERT_TRUE(o.validate(8));
  EXPECT_EQ(o.validate(8)->dotted(), "reference_z");
}

TEST(Controller, BadSettingsAndRunsAreErrorsThatNameThem) {
  const Plant f(random_matrix(8, 4, 7, 0.05));
  auto why = [&](ControllerOptions o) {
    std::string w;
    EXPECT_FALSE(o.IsValid(8, &w));
    EXPECT_THROW(Controller(o, f.z0, f.t), std::invalid_argument);
    return w;
  };
  ControllerOptions o = options(Identification::kRls);
  o.forgetting_factor = 0;
  EXPECT_NE(why(o).find("forgetting_factor"), std::string::npos);
  o.forgetting_factor = 1.5;
  EXPECT_NE(why(o).find("forgetting_factor must be in (0, 1], got 1.5"), std::string::npos);
  o = options(Identification::kKalman);
  o.measurement_sd = Eigen::VectorXd::Constant(1, -1e-3);
  EXPECT_NE(why(o).find("measurement_sd"), std::string::npos);
  o = options(Identification::kKalman);
  o.process_sd_matrix_fraction = -0.1;
  EXPECT_NE(why(o).find("process_sd_matrix_fraction"), std::string::npos);
  o = options(Identification::kKalman);
  o.output_weights = Eigen::VectorXd::Ones(3);
  EXPECT_NE(why(o).find("output_weights needs 8"), std::string::npos);

  Controller c(options(Identification::kRls), f.z0, f.t);
  EXPECT_THROW(c.add_run(Eigen::VectorXd::Zero(3), f.z0, RunKind::kControl), std::invalid_argument);
  EXPECT_THROW(c.add_run(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Constant(8, NAN), RunKind::kControl),
               std::invalid_argument);
  EXPECT_THROW(c.add_run(Eigen::VectorXd::Zero(4), f.z0, RunKind::kBaseline), std::invalid_argument);
  EXPECT_EQ(c.runs().size(), 1u);  // nothing was added
}

}  // namespace
}  // namespace cyclo::hhc
