// Dynamic-stall parameters derived from an aerofoil table, and the static separation function f_st
// (MODEL.md 11.2), for the OpenFAST UnsteadyAero formulations UAMod 4 (hgm), 5 (hgm_vortex) and 6 (oye).
//
// The derivation follows OpenFAST v4.0.5's AirfoilInfo (CalculateUACoeffs) step for step, so that with the
// `openfast` construction the tables equal the ones its driver writes (afi_tables_uamod4/5.csv):
//  - alpha_0, C_L,alpha, C_n,alpha, C_d0 and the attached range [alpha_lower, alpha_upper]: see
//    `find_attached_range` in cyclo/rotor/aerofoil.h (smoothed C_n slope, least squares in the middle 60 %);
//    C_m0 = C_M(alpha_0).
//  - hgm and oye build f_st on C_L by inverting Kirchhoff's flat-plate relation
//        C_L = C_L,alpha (alpha - alpha_0) ((1 + sqrt(f)) / 2)^2,   f_st = (2 sqrt(r) - 1)^2,
//        r = C_L / (C_L,alpha (alpha - alpha_0)),
//    and the fully separated lift C_L,fs = (C_L - C_L,alpha (alpha - alpha_0) f_st) / (1 - f_st)
//    (C_L / 2 where f_st = 1), so that f_st C_L,inv + (1 - f_st) C_L,fs = C_L.
//  - hgm_vortex builds f_st on C_n = C_L cos(alpha) + (C_D - C_d0) sin(alpha) against a fully attached C_n,fa:
//    the table's C_n inside [alpha_lower, alpha_upper] (snapped to table angles), straight lines outside it
//    to break points where they meet the reverse-flow line of slope -2 pi through the C_n zero near 180 deg;
//    f_st = (2 sqrt(max(1/4, ratio)) - 1)^2, ratio = (C_n - offset) / (C_n,fa - offset), f_st = 1 inside the
//    attached range; C_n,fs from the same mixing rule. alpha_1, alpha_2 are where f_st = 0.7, C_n1, C_n2
//    the static C_n there (the vortex threshold of UAMod 5).
//
// Two constructions of f_st (MODEL 11.2; issue 14):
//  - `openfast`: as v4.0.5 builds it: f_st, C_fs and C_fa tabulated at the table's angles and interpolated
//    linearly in alpha (and log Re). For hgm/oye the root is squared even where r < 1/4, so f_st rises again
//    after reaching zero where the table's C_L dips (NACA 0018, Re 40,000: f_st(10 deg) = 0.0026, f_st(12 deg)
//    = 0.60, C_L,fs(12 deg) = -1.68), and is forced to 0 only from the first angle beyond alpha_upper where
//    it is least (25 deg); for hgm_vortex the ratio is clamped at 1/4 but f_st rises again where C_n recovers
//    (a second hump to 0.06 near 35 deg) and reattaches in reverse flow near +-180 deg.
//  - `monotone` (the default; as the UnsteadyAero theory page states): f_st stays 0 once it has reached 0.
//    The inversion is evaluated at the requested angle on the (linearly interpolated) static table, not
//    tabulated, with the ratio clamped at 1/4, and f_st = 0 (C_fs = the static coefficient) from the first
//    angle on each side of the attached range where it reaches 0 (located on the interpolated table) out to
//    +-180 deg. Where f_st < 1 the quasi-static mix reproduces a table exactly at every angle, not only at
//    table angles. Between two tables' Reynolds numbers f_st, C_fs and C_fa are the two tables' values
//    interpolated in log Re (as the tabulated construction is), which keeps f_st continuous in alpha at
//    every Re; the mix then reproduces the interpolated static table to within the product of the two
//    tables' differences.
//  Both constructions agree at the table angles up to the first zero.
//
// A table whose fitted lift slope C_L,alpha is not positive (or that has no attached range: constant C_D or
// C_L below 0.01 within +-20 deg) cannot carry a separation function; it is left out of the dynamic-stall
// tables and the report says so (`UaTableParameters::usable`, `reason`), as OpenFAST turns its UA off. For
// hgm_vortex with the monotone construction a table whose attached range holds a single table angle is left
// out too: evaluated between table angles its C_n ratio is singular next to it (the default 20,000 table).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/rotor.h"

namespace cyclo::rotor {

// DynamicStallFormulation (hgm = UAMod 4, hgm_vortex = UAMod 5, oye = UAMod 6) and SeparationConstruction
// (monotone, openfast) are declared in cyclo/rotor/rotor.h, where the model options name them.

const char* to_string(DynamicStallFormulation f);
const char* to_string(SeparationConstruction c);
/// OpenFAST's UAMod number (4, 5, 6).
int uamod(DynamicStallFormulation f);
/// True when the separation function is built on C_n (hgm_vortex), false for C_L (hgm, oye).
inline bool uses_normal_force(DynamicStallFormulation f) { return f == DynamicStallFormulation::hgm_vortex; }

/// Parameters derived from one table (angles in radians, slopes per radian), with OpenFAST's names. Values
/// given as UA coefficient lines of an AeroDyn table replace the derived ones (alpha0, alpha1, alpha2,
/// alphaUpper, alphaLower, C_lalpha, C_nalpha, Cd0, Cm0, Cn1, Cn2, UACutout, UACutout_delta); the time
/// constants and Wagner coefficients come from DynamicStallOptions instead.
struct UaTableParameters {
  double reynolds = 0.0;
  bool usable = true;
  std::string reason;  ///< why a table is not usable
  double alpha0 = 0.0, alpha1 = 0.0, alpha2 = 0.0;
  double alpha_upper = 0.0, alpha_lower = 0.0;
  double c_lalpha = 0.0, c_nalpha = 0.0, cd0 = 0.0, cm0 = 0.0;
  double cn1 = 0.0, cn2 = 0.0;
  double c_alpha_upper = 0.0, c_alpha_lower = 0.0;  ///< C_L (hgm, oye) or C_n (hgm_vortex) at alpha_upper/lower
  double alpha_break_upper = 0.0, alpha_break_lower = 0.0, cn_break_upper = 0.0, cn_break_lower = 0.0;
  double alpha0_reverse_flow = 0.0;  ///< hgm_vortex: C_n zero near 180 deg
  double cn_offset = 0.0;            ///< hgm_vortex: OpenFAST's C_n offset (0 unless C_n(alpha_lower) > -0.05)
  double ua_cutout = 0.0, ua_cutout_delta = 0.0;  ///< rad (defaults 45 and 5 deg)
  /// monotone: f_st = 0 at and beyond these angles (+-pi when it never reaches 0 on that side).
  double alpha_f_zero_upper = 0.0, alpha_f_zero_lower = 0.0;
  /// The separation function at the table's angles: f_st, fully separated and fully attached C_L (or C_n).
  /// openfast: the tabulated values the lookup interpolates; monotone: the evaluated function there.
  std::vector<double> alpha_rad, f_st, c_fs, c_fa;
  /// The static C_n at the table's angles (with cd0).
  std::vector<double> cn;
};

/// Derives the parameters of one table (cannot fail; an unusable table is marked as such).
UaTableParameters derive_ua_parameters(const AerofoilPolar& polar, DynamicStallFormulation formulation,
                                       SeparationConstruction construction);

/// Parameters at one Reynolds number: interpolated linearly in log Re between the usable tables (the
/// nearest outside their range), as OpenFAST interpolates its UA parameters.
template <typename T>
struct UaParametersAt {
  ReynoldsBracket<T> re;
  T alpha0 = 0.0, c_lalpha = 0.0, c_nalpha = 0.0, cd0 = 0.0, cm0 = 0.0, cn1 = 0.0, cn2 = 0.0;
  T alpha_upper = 0.0, alpha_lower = 0.0, c_alpha_upper = 0.0, c_alpha_lower = 0.0;
  T alpha_break_upper = 0.0, alpha_break_lower = 0.0, cn_break_upper = 0.0, cn_break_lower = 0.0;
  T alpha0_reverse_flow = 0.0, cn_offset = 0.0;
  T alpha_f_zero_upper = 0.0, alpha_f_zero_lower = 0.0;
  T ua_cutout = 0.0, ua_cutout_delta = 0.0;
};

/// Static coefficients and the separation function at one angle.
template <typename T>
struct SeparationSample {
  TableCoefficients<T> coefficients;  ///< static C_L, C_D, C_M
  T cn = 0.0;                           ///< static C_n (with cd0); hgm_vortex only, 0 for hgm and oye
  T f_st = 1.0;                         ///< static separation point, in [0, 1]
  T c_fs = 0.0;                         ///< fully separated C_L (hgm, oye) or C_n (hgm_vortex)
  T c_fa = 0.0;                         ///< fully attached C_L or C_n
};

/// The dynamic-stall view of an aerofoil: its usable tables, their parameters, the separation function.
class DynamicStallTables {
 public:
  /// Throws AerofoilError for an invalid aerofoil and std::invalid_argument when no table is usable.
  DynamicStallTables(const Aerofoil& aerofoil, DynamicStallFormulation formulation,
                     SeparationConstruction construction);

  DynamicStallFormulation formulation() const { return formulation_; }
  SeparationConstruction construction() const { return construction_; }
  /// Every table's parameters, usable or not, in the aerofoil's order.
  const std::vector<UaTableParameters>& report() const { return all_; }
  /// The lookup over the usable tables only.
  const AerofoilLookup& lookup() const { return lookup_; }

  template <typename T>
  UaParametersAt<T> parameters(const T& reynolds) const;
  /// Static coefficients and f_st, C_fs, C_fa at alpha (wrapped into [-pi, pi)).
  template <typename T>
  SeparationSample<T> at(const T& alpha_rad, const UaParametersAt<T>& p) const;
  /// at(alpha_rad, p).f_st alone, to the bit (the monotone construction on C_L reads C_L only; the others
  /// take at()).
  template <typename T>
  T f_st_at(const T& alpha_rad, const UaParametersAt<T>& p) const;
  /// The fully attached C_n of hgm_vortex at alpha (piecewise: the static C_n inside the attached range,
  /// straight lines to the breaks and the reverse-flow line outside), and its slope.
  template <typename T>
  T fully_attached_cn(const T& alpha_rad, const UaParametersAt<T>& p, const T& cn_static) const;

 private:
  DynamicStallFormulation formulation_;
  SeparationConstruction construction_;
  std::vector<UaTableParameters> all_;
  std::vector<UaTableParameters> used_;
  AerofoilLookup lookup_;
};

}  // namespace cyclo::rotor
