// Aerofoil section tables (MODEL.md 11.1): C_L, C_D and C_M (about the quarter chord, nose-up positive)
// against the angle of attack over the full circle, -180..180 deg, at one or more chord Reynolds numbers.
//
// Plain data first (`AerofoilPolar`, `Aerofoil`), then a validated, ready-to-use lookup (`AerofoilLookup`):
//
//   Aerofoil a = parse_csv(text, "naca0018_re040000.csv", 40000.0);   // cyclo/rotor/aerofoil_io.h
//   AerofoilLookup table(a);                                            // validates; throws AerofoilError
//   auto c = table.lookup(10.0 * kRadPerDeg, 35000.0);                  // c.cl, c.cd, c.cm, c.dcl_dalpha ...
//
// Lookup rules.
//  - Linear in alpha between table angles; the angle is first wrapped into [-180, 180) deg (a multiple of
//    360 deg is subtracted, so derivatives are unchanged).
//  - Linear in log(Re) between the two tables that bracket the Reynolds number. Outside the tables' range
//    the nearest table is used and `reynolds_clamped` says so (-1 below, +1 above), so a caller can count
//    the clamped samples. A single table is used at every Re and never counts as clamped.
//  - Generic in the scalar (double or Jet<N>). The tables are piecewise linear, so the alpha-derivative is
//    the slope of the segment the angle falls in; at a table angle (a kink) the segment above it is taken
//    (the right derivative), both in `dcl_dalpha` and in the Jet's derivative. The weight in log(Re) is
//    differentiated exactly; the bracket itself is chosen on the value.
//
// Validation (`validate_aerofoil`, also run by `AerofoilLookup`), each failure an `AerofoilError` that names
// the source and line (the file line when the data came from a file, else 0 and the row number in the text):
//  - at least one table; Reynolds numbers finite, > 0 and all different, and at least 2.2e-302 (1e6 times the
//    least normal double: a smaller one, or its value in millions as AeroDyn files give it, is subnormal and
//    does not read back as written);
//  - per table at least 2 rows, every value finite (no NaN or infinity), angles strictly increasing (a
//    repeated angle is an error), no gap between successive angles larger than 30 deg;
//  - full circle: the first angle must be -180 deg and the last +180 deg (1e-9 deg tolerance). A table that
//    spans exactly 0..180 deg is read as half of a symmetric section and mirrored by the readers
//    (`mirror_half_polar`); anything else that does not cover the circle is an error, not extrapolated.
//  Values at -180 and +180 deg may differ (a linear test table does); the lookup then has a jump at the
//  wrap, reported as `ends_match = false` in the table's properties.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclo/rotor/jet.h"

namespace cyclo::rotor {

/// A bad table or file. `what()` reads "source:line: message" (": message" only when no line applies).
class AerofoilError : public std::invalid_argument {
 public:
  AerofoilError(std::string source, int line, std::string message);
  const std::string& source() const { return source_; }
  int line() const { return line_; }  ///< 1-based line of the source text; 0 when not tied to a line
  const std::string& message() const { return message_; }

 private:
  std::string source_;
  int line_;
  std::string message_;
};

/// One unsteady-aerodynamics coefficient line of an AeroDyn table ("value Name"), kept as given. An empty
/// value stands for the keyword "default" (computed or defaulted by the dynamic-stall parameter derivation).
struct UaCoefficientLine {
  std::string name;  ///< canonical spelling, e.g. "alpha0", "C_lalpha", "T_f0"
  std::optional<double> value;
  int line = 0;
};

/// One table of section coefficients at one Reynolds number.
struct AerofoilPolar {
  double reynolds = 0.0;          ///< chord Reynolds number rho V c / mu
  double user_prop = 0.0;         ///< AeroDyn's UserProp / Ctrl setting (kept for the round trip, unused)
  std::vector<double> alpha_deg;  ///< strictly increasing, -180 .. 180
  std::vector<double> cl, cd, cm; ///< one per angle; cm is all zero when the source had no C_M column
  bool has_cm = false;
  bool include_ua_data = false;                  ///< AeroDyn InclUAdata
  std::vector<UaCoefficientLine> ua_coefficients; ///< UA lines given in an AeroDyn file, in file order
  int reynolds_line = 0;          ///< source line of the Reynolds number (0 if none)
  std::vector<int> row_line;      ///< source line of each row (empty, or one per row; mirrored rows keep
                                  ///< the line of the row they mirror)

  /// The value of a UA coefficient line, if the table gives one with a number (case-insensitive name).
  std::optional<double> ua_value(const std::string& name) const;
  /// Source line of row i (0 when unknown).
  int line_of_row(std::size_t i) const { return i < row_line.size() ? row_line[i] : 0; }
};

/// An aerofoil: one or more tables, sorted by Reynolds number.
struct Aerofoil {
  std::string name;                  ///< also the source named in errors
  std::string description;           ///< free text: source and caveats
  double relative_thickness = 0.0;   ///< t / c (0 when unknown); AeroDyn RelThickness
  std::vector<AerofoilPolar> polars;
};

/// Checks every rule listed at the top; throws AerofoilError naming the first offending line.
void validate_aerofoil(const Aerofoil& a);

/// True when the angles run from exactly 0 to exactly 180 deg (half of a symmetric section).
bool is_half_polar(const AerofoilPolar& p);

/// Mirrors a 0..180 deg half table to -180..180 with C_L(-a) = -C_L(a), C_D(-a) = C_D(a), C_M(-a) = -C_M(a).
/// A symmetric section has C_L = C_M = 0 at 0 and 180 deg; a half table that does not is an error
/// (tolerance 1e-9), since mirroring it would make the table jump there.
AerofoilPolar mirror_half_polar(const AerofoilPolar& p, const std::string& source);

/// The attached range of a table and the straight-line fits through it, found as OpenFAST's AirfoilInfo
/// (v4.0.5, CalculateUACoeffs) finds them, so the lift slope reported here is the C_L,alpha its unsteady
/// aerodynamics uses:
///  1. C_d0 = the least C_D within |alpha| <= 20 deg (first occurrence), at alpha_Cdmin;
///     C_n = C_L cos(alpha) + (C_D - C_d0) sin(alpha) at every table angle.
///  2. Segment slopes of C_n, smoothed with a triweight kernel of radius 2 deg over the segment midpoints.
///  3. alpha_upper: walk the smoothed slopes upwards from alpha_Cdmin, tracking their maximum, until one
///     falls below 90 % of it; alpha_upper is the midpoint of the segment before that one. alpha_lower the
///     same downwards.
///  4. A least-squares line through the table points within the middle 60 % of [alpha_lower, alpha_upper]
///     (at least 2 points), for C_n and for C_L; C_n,alpha and C_L,alpha are their slopes and
///     alpha_0 = -intercept / slope of the C_n line (OpenFAST's alpha0).
/// Any of alpha_lower, alpha_upper, C_d0 given by the caller (e.g. from an AeroDyn file) replaces the
/// computed one. All angles here in radians.
struct AttachedFit {
  std::size_t cd_min_index = 0;
  double cd0 = 0.0;
  double alpha_lower = 0.0, alpha_upper = 0.0;
  std::size_t fit_first = 0, fit_last = 0;  ///< table rows of the least-squares fit (inclusive)
  double cn_slope = 0.0, cn_intercept = 0.0;
  double cl_slope = 0.0, cl_intercept = 0.0;
  double alpha0 = 0.0;                      ///< from the C_n line
  std::size_t low_limit = 0, high_limit = 0; ///< OpenFAST's iLowLimit / iHighLimit (0-based, midpoint grid)
  bool cylinder = false;  ///< C_D constant or C_L below 0.01 within +-20 deg: no attached range exists
  std::vector<double> cn;  ///< C_n at every table angle (with cd0)
};
struct AttachedFitOverrides {
  std::optional<double> alpha_lower, alpha_upper, cd0;  ///< radians / -
};
AttachedFit find_attached_range(const AerofoilPolar& p, const AttachedFitOverrides& given = {});

/// Derived quantities of one table, reported with the aerofoil.
struct PolarProperties {
  double reynolds = 0.0;
  /// Zero-lift angle alpha_0 and lift slope a0 of the least-squares C_L line of `find_attached_range`
  /// (alpha_0 = -intercept / slope). A non-positive slope (the anomalous 10,000 table) is reported as is.
  double zero_lift_angle_deg = 0.0;
  double lift_slope_per_rad = 0.0;
  double fit_alpha_min_deg = 0.0, fit_alpha_max_deg = 0.0;  ///< table angles the fit used
  int fit_points = 0;
  /// Positive stall: the first local maximum of C_L above alpha_0 (walking up the table while C_L rises).
  double cl_max = 0.0, alpha_cl_max_deg = 0.0;
  /// Negative stall: the first local minimum of C_L below alpha_0.
  double cl_min = 0.0, alpha_cl_min_deg = 0.0;
  double cd_min = 0.0, alpha_cd_min_deg = 0.0;  ///< within |alpha| <= 20 deg
  bool ends_match = true;  ///< C_L, C_D, C_M equal at -180 and +180 deg (1e-9)
};
PolarProperties polar_properties(const AerofoilPolar& p);

/// Finite-span lift slope a = a0 / (1 + a0 / (pi AR)) (5.23).
double finite_span_lift_slope(double a0_per_rad, double aspect_ratio);
/// Lifting-line scale of MODEL 11.1: alpha_2D = alpha_E a / a0 = alpha_E / (1 + a0 / (pi AR)).
double lifting_line_scale(double a0_per_rad, double aspect_ratio);

/// Section coefficients at one (alpha, Re).
template <typename T>
struct TableCoefficients {
  T cl = 0.0, cd = 0.0, cm = 0.0;
  T dcl_dalpha = 0.0, dcd_dalpha = 0.0, dcm_dalpha = 0.0;  ///< per rad (segment slopes, see above)
  int reynolds_clamped = 0;  ///< -1 below the lowest table's Re, +1 above the highest, 0 inside
};

/// The two tables bracketing a Reynolds number and the weight of the upper one (linear in log Re).
template <typename T>
struct ReynoldsBracket {
  std::size_t lower = 0, upper = 0;
  T weight = 0.0;  ///< 0 at the lower table, 1 at the upper
  int clamped = 0;
};

/// Wraps an angle into [-pi, pi) by subtracting a multiple of 2 pi chosen on the value.
template <typename T>
T wrap_angle(const T& alpha_rad);

/// A validated aerofoil, ready for lookups. Cheap to copy (shares nothing mutable).
class AerofoilLookup {
 public:
  explicit AerofoilLookup(Aerofoil a);  ///< validates; throws AerofoilError

  const Aerofoil& aerofoil() const { return a_; }
  std::size_t table_count() const { return a_.polars.size(); }
  const PolarProperties& properties(std::size_t table) const { return props_[table]; }
  double min_reynolds() const { return a_.polars.front().reynolds; }
  double max_reynolds() const { return a_.polars.back().reynolds; }
  /// Table angles in radians.
  const std::vector<double>& alpha_rad(std::size_t table) const { return alpha_rad_[table]; }

  template <typename T>
  ReynoldsBracket<T> bracket(const T& reynolds) const;
  /// Coefficients at (alpha, Re), interpolated in alpha and log Re.
  template <typename T>
  TableCoefficients<T> lookup(const T& alpha_rad, const T& reynolds) const;
  /// Coefficients at alpha for a given bracket (several lookups at one Re share it).
  template <typename T>
  TableCoefficients<T> lookup(const T& alpha_rad, const ReynoldsBracket<T>& re) const;
  /// Coefficients of one table at alpha.
  template <typename T>
  TableCoefficients<T> lookup_table(const T& alpha_rad, std::size_t table) const;
  /// C_L of one table at alpha alone (lookup_table(alpha, table).cl, to the bit).
  template <typename T>
  T lookup_table_cl(const T& alpha_rad, std::size_t table) const;

 private:
  std::size_t segment(std::size_t table, double alpha_wrapped) const;

  Aerofoil a_;
  std::vector<std::vector<double>> alpha_rad_;
  std::vector<std::vector<std::uint32_t>> bins_;  ///< per table: the segment at the start of each angle bin
  /// Per table and segment [x_i, x_{i+1}): the left values and the slopes, computed once (the same
  /// quotients the lookup took per call, so its results are unchanged to the bit).
  struct Segment {
    double x, cl, cd, cm, scl, scd, scm;
  };
  std::vector<std::vector<Segment>> segments_;
  std::vector<double> log_re_;
  std::vector<PolarProperties> props_;
};

/// Piecewise-linear interpolation on an increasing grid (clamped outside), generic in the abscissa: the
/// index is found on the value. Exposed for the dynamic-stall tables, which share the lookup rules.
template <typename T>
T interpolate_clamped(const std::vector<double>& x, const std::vector<double>& y, const T& at, T* slope = nullptr);

}  // namespace cyclo::rotor
