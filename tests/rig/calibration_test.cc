#include "cyclo/rig/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cyclo::rig {
namespace {

constexpr double kPi = std::numbers::pi;

// A single-degree-of-freedom rig: H(f) = 1 / (1 - r^2 + 2 i zeta r), r = f / fn.
std::complex<double> sdof(double f, double fn = 180.0, double zeta = 0.05) {
  const double r = f / fn;
  return 1.0 / std::complex<double>(1 - r * r, 2 * zeta * r);
}

TransferFunction table(double fn = 180.0) {
  std::vector<TransferPoint> pts;
  for (double f = 0; f <= 400; f += 2.5) pts.push_back({f, std::abs(sdof(f, fn)), std::arg(sdof(f, fn))});
  return TransferFunction(pts);
}

TEST(Calibration, InterpolatesTheTable) {
  const auto h = table();
  for (double f : {10.0, 41.3, 90.0, 150.0}) {
    EXPECT_NEAR(std::abs(h(f)) / std::abs(sdof(f)), 1.0, 2e-3) << f;
    EXPECT_NEAR(std::arg(h(f)), std::arg(sdof(f)), 2e-3) << f;
  }
}

TEST(Calibration, RefusesFrequenciesOutsideTheTable) {
  EXPECT_THROW(table()(401.0), std::domain_error);
  EXPECT_THROW(table()(-1.0), std::domain_error);
}

TEST(Calibration, FlagsFrequenciesNearResonance) {
  const auto h = table();
  EXPECT_TRUE(h.near_resonance(180.0));
  EXPECT_FALSE(h.near_resonance(40.0));
  EXPECT_FALSE(h.near_resonance(380.0));
}

TEST(Calibration, ShakerRecordsGiveTheSingleFrequencyRatio) {
  std::vector<ShakerRecord> recs;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double f : {20.0, 40.0, 80.0, 120.0, 160.0}) {
    ShakerRecord r;
    r.frequency_hz = f;
    const auto H = sdof(f);
    for (int i = 0; i < 4000; ++i) {
      const double t = i / 10000.0;
      const std::complex<double> in(1.0, -0.3);  // phasor a - i b
      const auto out = H * in;
      r.time_s.push_back(t);
      r.input_n.push_back(std::real(in * std::polar(1.0, 2 * kPi * f * t)) + noise(rng));
      r.output_n.push_back(std::real(out * std::polar(1.0, 2 * kPi * f * t)) + 0.2 + noise(rng));
    }
    recs.push_back(r);
  }
  const auto h = TransferFunction::from_shaker(recs);
  for (const auto& p : h.points()) {
    EXPECT_NEAR(p.magnitude / std::abs(sdof(p.frequency_hz)), 1.0, 5e-3) << p.frequency_hz;
    EXPECT_NEAR(p.phase_rad, std::arg(sdof(p.frequency_hz)), 5e-3) << p.frequency_hz;
  }
}

TEST(Calibration, CorrectionRecoversTheForceAtTheHub) {
  // Measured = H x true at each harmonic of a 10 Hz rotor.
  std::vector<HarmonicEstimate> measured;
  const std::complex<double> truth(-0.052, 0.002);  // cosine - i sine
  for (int n = 1; n <= 16; ++n) {
    const auto m = sdof(10.0 * n) * truth;
    HarmonicEstimate e;
    e.n = n, e.cosine = m.real(), e.sine = -m.imag(), e.amplitude = std::abs(m), e.amplitude_ci95 = 1e-3;
    measured.push_back(e);
  }
  const auto c = correct(measured, 10.0, table());
  for (const auto& h : c) {
    EXPECT_NEAR(h.cosine, truth.real(), 3e-3 * std::abs(truth)) << h.n;
    EXPECT_NEAR(h.sine, -truth.imag(), 3e-3 * std::abs(truth)) << h.n;
  }
  EXPECT_TRUE(c[15].near_resonance);   // 16/Rev = 160 Hz, 0.89 of the 180 Hz mode
  EXPECT_FALSE(c[3].near_resonance);  // 4/Rev = 40 Hz
}

TEST(Calibration, BadTablesAreRejected) {
  EXPECT_THROW(TransferFunction({{10, 1, 0}}), RecordError);
  EXPECT_THROW(TransferFunction({{10, 1, 0}, {10, 1, 0}}), RecordError);
  EXPECT_THROW(TransferFunction({{10, 1, 0}, {20, -1, 0}}), RecordError);
}

TEST(Calibration, BadShakerRecordsNameTheTestAndChannel) {
  auto record = [](double f, double input_amplitude) {
    ShakerRecord r{f, {}, {}, {}};
    for (int i = 0; i < 400; ++i) {
      const double t = i / 2000.0;
      r.time_s.push_back(t);
      r.input_n.push_back(input_amplitude * std::sin(2 * kPi * f * t));
      r.output_n.push_back(1.1 * std::sin(2 * kPi * f * t));
    }
    return r;
  };
  auto field_of = [](const std::vector<ShakerRecord>& recs) {
    try {
      TransferFunction::from_shaker(recs);
    } catch (const RecordError& e) {
      return e.field;
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of({record(20, 1), record(40, 1)}), "no error");
  EXPECT_EQ(field_of({record(20, 1), record(20, 1)}), "records/1/frequency_hz");   // the same test twice
  EXPECT_EQ(field_of({record(20, 1), record(40, 0)}), "records/1/input_n");        // shaker not running
  auto short_input = record(40, 1);
  short_input.input_n.pop_back();
  EXPECT_EQ(field_of({record(20, 1), short_input}), "records/1/input_n");
}

}  // namespace
}  // namespace cyclo::rig

namespace cyclo::rig {
namespace {

// The whole data path at once: a drifting rotor, noise, and a rig that filters the hub force through a
// known transfer function. Reduction then correction must recover the hub harmonics within their stated
// 95 % half-widths (scaled by 1/|H|, as the correction reports them).
TEST(Calibration, ReductionAndCorrectionRecoverHubHarmonicsThroughTheRig) {
  const double fn = 180.0;  // rig mode, Hz
  const auto H = [&](double f) { return sdof(f, fn); };
  // Hub force truth: Fx = -0.1 + sum Re(G_n e^{i n psi}), phasors G_n = cosine - i sine.
  const std::vector<std::pair<int, std::complex<double>>> truth = {{4, {-0.052, 0.002}}, {8, {0.001, -0.002}}};
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.01);
  Record r;
  const double rate = 20000, seconds = 6.0;
  double psi = 0.0;
  for (int i = 0; i < int(rate * seconds); ++i) {
    const double t = i / rate;
    const double rpm = 600.0 + 3.0 * t;  // speed drift
    const double f_rev = rpm / 60.0;
    if (i > 0) psi += 2 * kPi * f_rev / rate;
    double fx = -0.1;  // the rig passes the mean (H(0) = 1)
    for (const auto& [n, g] : truth) fx += std::real(H(n * f_rev) * g * std::polar(1.0, n * psi));
    r.time_s.push_back(t);
    r.fx_n.push_back(fx + noise(rng));
    r.fy_n.push_back(noise(rng));
    r.mz_n_m.push_back(0.05);
    r.pulse.push_back(std::fmod(psi, 2 * kPi) < 0.05 ? 1.0 : 0.0);
  }
  const Reduction red = reduce(r);
  ASSERT_GT(red.revolutions, 55);
  std::vector<TransferPoint> pts;
  for (double f = 0; f <= 400; f += 2.0) pts.push_back({f, std::abs(H(f)), std::arg(H(f))});
  const auto corrected = correct(red.fx.harmonics, red.rpm_mean / 60.0, TransferFunction(pts));
  for (const auto& [n, g] : truth) {
    const auto& c = corrected[n - 1];
    // The rig's speed drifts through H(n f_rev) during the record: a bias of |dH/df| n df_rev, below 1e-3 N
    // here, on top of the statistical half-width.
    const double tol = 1.5 * c.amplitude_ci95 + 1e-3;
    EXPECT_NEAR(c.cosine, g.real(), tol) << n;
    EXPECT_NEAR(c.sine, -g.imag(), tol) << n;
    // The rig amplifies 4/Rev (40 Hz) by 5 % and 8/Rev (80 Hz) by 24 %: the correction is not a no-op.
    EXPECT_GT(std::abs(std::abs(c.measured) / std::abs(g) - 1.0), 0.04) << "harmonic " << n;
  }
}

}  // namespace
}  // namespace cyclo::rig
