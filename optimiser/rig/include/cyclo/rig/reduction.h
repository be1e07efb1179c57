// Reduction of measured rig records (thesis 4.3-4.6): force-torque time series with a once-per-revolution
// pulse or an encoder angle, resampled onto the azimuth grid revolution by revolution, phase-averaged,
// tare-corrected, and reduced to harmonics with 95 % confidence half-widths.
//
// Phasor convention used throughout the rig code: a periodic signal f = a cos(n psi) + b sin(n psi)
// (a = cosine, b = sine component, as in MODEL 7) has the phasor F = a - i b, so f = Re(F e^{i n psi}).
// A transfer function H multiplies phasors: output = H input.
#pragma once

#include <complex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclo/rotor/validation.h"

namespace cyclo::rig {

/// A malformed record: which channel/sample, what was expected, what was found. `field` is a path
/// relative to the record (e.g. "time_s/17", "pulse"), which the API turns into a JSON pointer.
class RecordError : public std::invalid_argument {
 public:
  RecordError(std::string field, std::string expected, std::string got);
  const std::string field, expected, got;
};

/// One force-torque record, SI: time (s), forces (N), torque about +Z (N m, the shaft torque that drives
/// the rotor, positive when driving). Either `pulse` (any once-per-revolution signal; rising edges
/// through the mid level mark psi = pulse_azimuth) or `angle_rad` (encoder, wrapped or cumulative).
struct Record {
  std::vector<double> time_s, fx_n, fy_n, mz_n_m;
  std::vector<double> pulse;
  std::vector<double> angle_rad;
  double pulse_azimuth_rad = 0.0;  ///< rotor azimuth at the pulse (or encoder zero)
};

/// A tare record (rotor turning without blades, or at rest): only the means are used.
struct TareRecord {
  std::vector<double> time_s, fx_n, fy_n, mz_n_m;
};

struct ReductionOptions {
  int bins = 360;            ///< azimuth samples per revolution
  int harmonics = 16;        ///< n = 1..this
  int min_revolutions = 2;   ///< fewer complete revolutions is an error
  double max_period_deviation = 0.25;  ///< a revolution whose period differs from the median by more is a missing/spurious pulse
  /// The issue names the member ({"bins"}, cyclo/rotor/validation.h): harmonics below bins / 2 is a conflict
  /// reported at bins.
  rotor::Validation validate() const;
  /// False with validate()'s message.
  bool IsValid(std::string* why) const;
};

struct HarmonicEstimate {
  int n = 0;
  double sine = 0, cosine = 0, amplitude = 0, phase_rad = 0;  ///< MODEL 7 convention, f = A cos(n psi - phase)
  double sine_ci95 = 0, cosine_ci95 = 0, amplitude_ci95 = 0;  ///< 1.96 sigma / sqrt(N) over revolutions
  std::complex<double> phasor() const { return {cosine, -sine}; }
};

struct ChannelReduction {
  std::vector<double> mean;     ///< phase-averaged, per bin (tare subtracted)
  std::vector<double> scatter;  ///< standard deviation over revolutions, per bin
  double overall_mean = 0;      ///< mean over all complete revolutions
  std::vector<HarmonicEstimate> harmonics;
};

struct TareCorrection {
  bool applied = false;
  double fx_n = 0, fy_n = 0, mz_n_m = 0;              ///< subtracted (at mid-record time)
  double drift_fx_n = 0, drift_fy_n = 0, drift_mz_n_m = 0;  ///< after - before (zero with one tare)
};

struct Reduction {
  int revolutions = 0;
  double rpm_mean = 0, rpm_std = 0, rpm_min = 0, rpm_max = 0;
  std::vector<double> psi_rad;  ///< bin azimuths
  ChannelReduction fx, fy, mz;
  TareCorrection tare;
  double thrust_n = 0, power_w = 0;  ///< |mean F|, mean(Mz) omega
};

/// Reduces a record. Throws RecordError for malformed input (unsorted or repeated time, NaN, mismatched
/// channel lengths, no or missing pulses, too few revolutions).
Reduction reduce(const Record& r, const ReductionOptions& o = {}, const TareRecord* before = nullptr,
                 const TareRecord* after = nullptr);

/// Harmonics of one periodic series sampled at psi_j = 2 pi j / N (MODEL 7 convention).
void harmonic(const std::vector<double>& f, int n, double* sine, double* cosine);

}  // namespace cyclo::rig
