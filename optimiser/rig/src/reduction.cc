#include "cyclo/rig/reduction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace cyclo::rig {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

void check_finite(const std::vector<double>& v, const std::string& name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw RecordError(name + "/" + std::to_string(i), "a finite number", "NaN or infinity");
}

void check_time(const std::vector<double>& t, const std::string& prefix) {
  check_finite(t, prefix + "time_s");
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      throw RecordError(prefix + "time_s/" + std::to_string(i), "strictly increasing time (> " + num(t[i - 1]) + " s)",
                        num(t[i]));
    }
  }
}

void check_lengths(std::size_t n, const std::vector<double>& v, const std::string& name) {
  if (v.size() != n)
    throw RecordError(name, std::to_string(n) + " samples (as the time channel)", std::to_string(v.size()) + " samples");
}

// Linear interpolation of y(t) at tq, t strictly increasing, tq within [t0, tN]; `hint` walks forward.
double interp(const std::vector<double>& t, const std::vector<double>& y, double tq, std::size_t& hint) {
  while (hint + 2 < t.size() && t[hint + 1] < tq) ++hint;
  const double w = (tq - t[hint]) / (t[hint + 1] - t[hint]);
  return y[hint] + w * (y[hint + 1] - y[hint]);
}

struct Tare {
  double t = 0, fx = 0, fy = 0, mz = 0;
};

Tare tare_means(const TareRecord& r, const std::string& name) {
  if (r.time_s.empty()) throw RecordError(name + "/time_s", "at least one sample", "none");
  check_time(r.time_s, name + "/");
  check_lengths(r.time_s.size(), r.fx_n, name + "/fx_n");
  check_lengths(r.time_s.size(), r.fy_n, name + "/fy_n");
  check_lengths(r.time_s.size(), r.mz_n_m, name + "/mz_n_m");
  check_finite(r.fx_n, name + "/fx_n");
  check_finite(r.fy_n, name + "/fy_n");
  check_finite(r.mz_n_m, name + "/mz_n_m");
  Tare m;
  const double n = double(r.time_s.size());
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    m.t += r.time_s[i] / n, m.fx += r.fx_n[i] / n, m.fy += r.fy_n[i] / n, m.mz += r.mz_n_m[i] / n;
  }
  return m;
}

}  // namespace

RecordError::RecordError(std::string f, std::string e, std::string g)
    : std::invalid_argument(f + ": expected " + e + ", got " + g), field(std::move(f)), expected(std::move(e)), got(std::move(g)) {}

rotor::Validation ReductionOptions::validate() const {
  using rotor::FieldIssue;
  if (bins < 8) return FieldIssue{{"bins"}, "an integer >= 8 (azimuth samples)", std::to_string(bins), "bins must be >= 8"};
  if (harmonics < 1)
    return FieldIssue{{"harmonics"}, "an integer >= 1 (harmonics)", std::to_string(harmonics), "harmonics must be >= 1"};
  if (2 * harmonics >= bins)
    return FieldIssue{{"bins"}, "more than twice the harmonics (" + std::to_string(2 * harmonics) + ")", std::to_string(bins),
                      "bins must exceed twice the harmonics (" + std::to_string(2 * harmonics) + ")",
                      rotor::Violation::kConflict};
  if (min_revolutions < 1)
    return FieldIssue{{"min_revolutions"}, "an integer >= 1 (revolutions)", std::to_string(min_revolutions),
                      "min_revolutions must be >= 1"};
  if (!(max_period_deviation > 0) || !std::isfinite(max_period_deviation))
    return FieldIssue{{"max_period_deviation"}, "a number > 0 (a fraction of the median period)", num(max_period_deviation),
                      "max_period_deviation must be > 0"};
  return std::nullopt;
}

bool ReductionOptions::IsValid(std::string* why) const {
  const rotor::Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

void harmonic(const std::vector<double>& f, int n, double* sine, double* cosine) {
  const std::size_t N = f.size();
  double s = 0, c = 0;
  for (std::size_t j = 0; j < N; ++j) {
    const double a = kTwoPi * double((std::size_t(n) * j) % N) / double(N);
    s += f[j] * std::sin(a);
    c += f[j] * std::cos(a);
  }
  *sine = 2.0 * s / N;
  *cosine = 2.0 * c / N;
}

Reduction reduce(const Record& r, const ReductionOptions& o, const TareRecord* before, const TareRecord* after) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  const std::size_t n = r.time_s.size();
  if (n < 4) throw RecordError("time_s", "at least 4 samples", std::to_string(n));
  check_time(r.time_s, "");
  check_lengths(n, r.fx_n, "fx_n");
  check_lengths(n, r.fy_n, "fy_n");
  check_lengths(n, r.mz_n_m, "mz_n_m");
  check_finite(r.fx_n, "fx_n");
  check_finite(r.fy_n, "fy_n");
  check_finite(r.mz_n_m, "mz_n_m");
  const bool has_pulse = !r.pulse.empty(), has_angle = !r.angle_rad.empty();
  if (has_pulse == has_angle)
    throw RecordError(has_pulse ? "angle_rad" : "pulse", "exactly one of pulse or angle",
                      has_pulse ? "both" : "neither");

  // Revolution boundaries (times at which the rotor passes psi = pulse_azimuth), and for the encoder the
  // unwrapped angle to resample on.
  std::vector<double> marks;
  std::vector<double> unwrapped;
  if (has_pulse) {
    check_lengths(n, r.pulse, "pulse");
    check_finite(r.pulse, "pulse");
    const auto [lo, hi] = std::minmax_element(r.pulse.begin(), r.pulse.end());
    if (!(*hi > *lo)) throw RecordError("pulse", "a once-per-revolution pulse", "a constant signal (no pulses)");
    const double level = 0.5 * (*lo + *hi);
    for (std::size_t i = 1; i < n; ++i) {
      if (r.pulse[i - 1] < level && r.pulse[i] >= level) {
        const double w = (level - r.pulse[i - 1]) / (r.pulse[i] - r.pulse[i - 1]);
        marks.push_back(r.time_s[i - 1] + w * (r.time_s[i] - r.time_s[i - 1]));
      }
    }
  } else {
    check_lengths(n, r.angle_rad, "angle_rad");
    check_finite(r.angle_rad, "angle_rad");
    unwrapped.resize(n);
    unwrapped[0] = r.angle_rad[0];
    for (std::size_t i = 1; i < n; ++i) {
      double d = r.angle_rad[i] - r.angle_rad[i - 1];
      d = std::remainder(d, kTwoPi);  // wrapped encoders jump by 2 pi
      if (!(d > 0)) {
        throw RecordError("angle_rad/" + std::to_string(i), "an angle increasing with time (the rotor turns +Z)",
                          num(r.angle_rad[i]) + " after " + num(r.angle_rad[i - 1]));
      }
      unwrapped[i] = unwrapped[i - 1] + d;
    }
    const double first = std::ceil(unwrapped.front() / kTwoPi) * kTwoPi;
    std::size_t h = 0;
    for (double a = first; a <= unwrapped.back(); a += kTwoPi) {
      while (h + 2 < n && unwrapped[h + 1] < a) ++h;
      const double w = (a - unwrapped[h]) / (unwrapped[h + 1] - unwrapped[h]);
      marks.push_back(r.time_s[h] + w * (r.time_s[h + 1] - r.time_s[h]));
    }
  }
  const int revs = int(marks.size()) - 1;
  if (revs < o.min_revolutions) {
    throw RecordError(has_pulse ? "pulse" : "angle_rad",
                      "at least " + std::to_string(o.min_revolutions) + " complete revolutions",
                      std::to_string(std::max(revs, 0)) + " (found " + std::to_string(marks.size()) + " pulses)");
  }
  std::vector<double> periods(revs);
  for (int k = 0; k < revs; ++k) periods[k] = marks[k + 1] - marks[k];
  std::vector<double> sorted = periods;
  std::nth_element(sorted.begin(), sorted.begin() + revs / 2, sorted.end());
  const double median = sorted[revs / 2];
  for (int k = 0; k < revs; ++k) {
    if (std::abs(periods[k] / median - 1.0) > o.max_period_deviation) {
      throw RecordError(has_pulse ? "pulse" : "angle_rad",
                        "revolutions of similar length (median " + num(median) + " s)",
                        "revolution " + std::to_string(k) + " lasting " + num(periods[k]) +
                            " s from t = " + num(marks[k]) + " s: a missing or spurious pulse");
    }
  }

  // Tare: the means before and after, interpolated linearly in time (drift).
  Reduction out;
  Tare tb, ta;
  if (before) tb = tare_means(*before, "tare_before");
  if (after) ta = tare_means(*after, "tare_after");
  if (before && !after) ta = tb;
  if (after && !before) tb = ta;
  auto tare_at = [&](double t, double Tare::*ch) {
    if (!before && !after) return 0.0;
    if (!(ta.t > tb.t)) return 0.5 * (tb.*ch + ta.*ch);
    const double w = std::clamp((t - tb.t) / (ta.t - tb.t), 0.0, 1.0);
    return tb.*ch + w * (ta.*ch - tb.*ch);
  };
  if (before || after) {
    const double tm = 0.5 * (marks.front() + marks.back());
    out.tare = {true, tare_at(tm, &Tare::fx), tare_at(tm, &Tare::fy), tare_at(tm, &Tare::mz),
                ta.fx - tb.fx, ta.fy - tb.fy, ta.mz - tb.mz};
  }

  // Resample each revolution onto the azimuth grid.
  const int M = o.bins;
  out.revolutions = revs;
  // Bin j sits at rotor azimuth 2 pi j / M; the pulse (or encoder zero) marks pulse_azimuth, so within
  // each revolution bin j is the fraction frac((2 pi j / M - pulse_azimuth) / 2 pi) of the way round.
  out.psi_rad.resize(M);
  std::vector<double> fraction(M);
  for (int j = 0; j < M; ++j) {
    out.psi_rad[j] = kTwoPi * j / M;
    const double f = (out.psi_rad[j] - r.pulse_azimuth_rad) / kTwoPi;
    fraction[j] = f - std::floor(f);
  }
  std::vector<std::vector<double>> rev_fx(revs, std::vector<double>(M)), rev_fy = rev_fx, rev_mz = rev_fx;
  std::size_t hint = 0;
  for (int k = 0; k < revs; ++k) {
    for (int j = 0; j < M; ++j) {
      double t;
      if (has_pulse) {
        t = marks[k] + (marks[k + 1] - marks[k]) * fraction[j];  // constant speed within a revolution
      } else {
        // Time at which the unwrapped angle reaches the bin's angle.
        const double a = std::ceil(unwrapped.front() / kTwoPi) * kTwoPi + kTwoPi * (k + fraction[j]);
        std::size_t h = 0;
        const auto it = std::lower_bound(unwrapped.begin(), unwrapped.end(), a);
        h = std::clamp<std::size_t>(std::size_t(it - unwrapped.begin()), 1, n - 1) - 1;
        const double w = (a - unwrapped[h]) / (unwrapped[h + 1] - unwrapped[h]);
        t = r.time_s[h] + w * (r.time_s[h + 1] - r.time_s[h]);
      }
      if (hint > 0 && r.time_s[hint] > t) hint = 0;
      rev_fx[k][j] = interp(r.time_s, r.fx_n, t, hint) - tare_at(t, &Tare::fx);
      rev_fy[k][j] = interp(r.time_s, r.fy_n, t, hint) - tare_at(t, &Tare::fy);
      rev_mz[k][j] = interp(r.time_s, r.mz_n_m, t, hint) - tare_at(t, &Tare::mz);
    }
  }

  // Speed statistics.
  double s = 0, s2 = 0;
  out.rpm_min = 1e300, out.rpm_max = 0;
  for (double p : periods) {
    const double rpm = 60.0 / p;
    s += rpm, s2 += rpm * rpm;
    out.rpm_min = std::min(out.rpm_min, rpm);
    out.rpm_max = std::max(out.rpm_max, rpm);
  }
  out.rpm_mean = s / revs;
  out.rpm_std = revs > 1 ? std::sqrt(std::max(0.0, (s2 - s * s / revs) / (revs - 1))) : 0.0;

  auto channel = [&](const std::vector<std::vector<double>>& rv) {
    ChannelReduction c;
    c.mean.assign(M, 0.0), c.scatter.assign(M, 0.0);
    for (int j = 0; j < M; ++j) {
      double m = 0, q = 0;
      for (int k = 0; k < revs; ++k) m += rv[k][j];
      m /= revs;
      for (int k = 0; k < revs; ++k) q += (rv[k][j] - m) * (rv[k][j] - m);
      c.mean[j] = m;
      c.scatter[j] = revs > 1 ? std::sqrt(q / (revs - 1)) : 0.0;
      c.overall_mean += m / M;
    }
    // Harmonics per revolution, then their mean and 95 % half-width 1.96 sigma / sqrt(N).
    for (int h = 1; h <= o.harmonics; ++h) {
      std::vector<double> ss(revs), cc(revs);
      for (int k = 0; k < revs; ++k) harmonic(rv[k], h, &ss[k], &cc[k]);
      HarmonicEstimate e;
      e.n = h;
      harmonic(c.mean, h, &e.sine, &e.cosine);
      double vs = 0, vc = 0, va = 0;
      e.amplitude = std::hypot(e.sine, e.cosine);
      for (int k = 0; k < revs; ++k) {
        vs += (ss[k] - e.sine) * (ss[k] - e.sine);
        vc += (cc[k] - e.cosine) * (cc[k] - e.cosine);
        // Amplitude scatter: projection of each revolution's deviation on the mean phasor's direction.
        const double proj = e.amplitude > 0 ? ((ss[k] - e.sine) * e.sine + (cc[k] - e.cosine) * e.cosine) / e.amplitude
                                            : std::hypot(ss[k] - e.sine, cc[k] - e.cosine);
        va += proj * proj;
      }
      const double dof = revs > 1 ? revs - 1 : 1;
      const double k95 = 1.96 / std::sqrt(double(revs));
      e.sine_ci95 = k95 * std::sqrt(vs / dof);
      e.cosine_ci95 = k95 * std::sqrt(vc / dof);
      e.amplitude_ci95 = k95 * std::sqrt(va / dof);
      e.phase_rad = std::atan2(e.sine, e.cosine);
      c.harmonics.push_back(e);
    }
    return c;
  };
  out.fx = channel(rev_fx);
  out.fy = channel(rev_fy);
  out.mz = channel(rev_mz);
  out.thrust_n = std::hypot(out.fx.overall_mean, out.fy.overall_mean);
  out.power_w = out.mz.overall_mean * kTwoPi * out.rpm_mean / 60.0;
  return out;
}

}  // namespace cyclo::rig
