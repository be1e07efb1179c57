#include "cyclo/rotor/separation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace cyclo::rotor {

namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kD2R = kPi / 180.0;
constexpr double kR2D = 180.0 / kPi;
constexpr double kFAtCriticalCn = 0.7;

bool equal_real(double a, double b) {
  const double tol = 100.0 * std::numeric_limits<double>::epsilon() / 2.0;
  return std::abs(a - b) <= std::max(std::abs(a + b), 1.0) * tol;
}

// Linear interpolation on an increasing grid, clamped (OpenFAST's InterpStp).
double interp_stp(double x, const std::vector<double>& xa, const std::vector<double>& ya) {
  return interpolate_clamped<double>(xa, ya, x);
}

// Piecewise linear through increasing x, extrapolated from the end segments (OpenFAST's InterpExtrapStp).
template <typename T>
T interp_extrap(const T& x, const T* xa, const T* ya, int n) {
  if (n < 2) return ya[0];
  int i = 0;
  while (i < n - 2 && !(value(x) < value(xa[i + 1]))) ++i;
  return ya[i] + (ya[i + 1] - ya[i]) * (x - xa[i]) / (xa[i + 1] - xa[i]);
}

template <typename T>
T tanh_t(const T& x) {
  using std::exp;
  const T e = exp(-2.0 * (value(x) < 0.0 ? -x : x));
  const T t = (1.0 - e) / (1.0 + e);
  return value(x) < 0.0 ? -t : t;
}

// Roots of f by linear interpolation where it changes sign (OpenFAST's fZeros), optionally periodic.
std::vector<double> f_zeros(const std::vector<double>& x, const std::vector<double>& f, std::size_t first,
                            std::size_t last, bool periodic = false) {
  std::vector<double> roots;
  for (std::size_t j = first + 1; j <= last; ++j) {
    if ((f[j - 1] < 0.0 && f[j] >= 0.0) || (f[j - 1] >= 0.0 && f[j] < 0.0)) {
      roots.push_back(x[j] - f[j] * (x[j] - x[j - 1]) / (f[j] - f[j - 1]));
    }
  }
  if (periodic) {
    const double a = f[last], b = f[first];
    if ((a < 0.0 && b >= 0.0) || (a >= 0.0 && b < 0.0)) {
      roots.push_back(x[first] - b * (x[first] - x[last] + kTwoPi) / (b - a));
    }
  }
  return roots;
}

// Indices (0-based) of the first table angle >= alpha_lower and the last <= alpha_upper, clamped as
// OpenFAST's Compute_iLoweriUpper clamps them.
void lower_upper_index(const std::vector<double>& alpha, double al, double au, std::size_t& il, std::size_t& iu) {
  const std::size_t n = alpha.size();
  std::size_t lo = n, hi = n;  // n = none
  for (std::size_t i = 0; i < n; ++i) {
    if (lo == n && alpha[i] >= al) lo = i;
    if (alpha[i] <= au) hi = i;
  }
  // minloc/maxloc of an empty mask give 0 (1-based), clamped to the first valid index.
  il = lo == n ? 0 : lo;
  iu = hi == n ? 1 : hi;
  il = std::min(il, n - 2);
  iu = std::clamp<std::size_t>(iu, 1, n - 1);
}

double cn_offset_at(double cn_offset, double alpha) {
  const double k = 0.1 * kR2D;
  return cn_offset * (std::tanh(k * (alpha + kPi / 2.0)) - std::tanh(k * (alpha - kPi / 2.0))) / 2.0;
}

struct MonotoneInputs {
  double alpha0, c_lalpha, cd0, cn_offset, alpha_lower, alpha_upper;
  double alpha_break_upper, alpha_break_lower, cn_break_upper, cn_break_lower, alpha0_rf;
  double c_alpha_upper, c_alpha_lower;
  double zero_lower, zero_upper;
};

// The monotone separation function at angle a (radians in [-pi, pi)), from the static cl, cd there.
template <typename T>
void monotone_separation(bool normal_force, const T& a, const T& cl, const T& cd, const T& alpha0, const T& c_lalpha,
                         const T& cd0, const T& cn_offset, const T& alpha_lower, const T& alpha_upper,
                         const T& zero_lower, const T& zero_upper, const T& fa_in, T& f, T& fs, T& fa) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const double av = value(a);
  if (!normal_force) {
    const T L = c_lalpha * (a - alpha0);
    fa = L;
    if (av >= value(zero_upper) || av <= value(zero_lower)) {
      f = 0.0, fs = cl;
    } else if (equal_real(av, value(alpha0))) {
      f = 1.0, fs = cl / 2.0;
    } else {
      const T r = cl / L;
      if (value(r) <= 0.25) {
        f = 0.0, fs = cl;
      } else if (value(r) >= 1.0) {
        f = 1.0, fs = cl / 2.0;
      } else {
        const T s = sqrt(r);
        f = (2.0 * s - 1.0) * (2.0 * s - 1.0);
        fs = L * (3.0 * s - 1.0) / (4.0 * s);
      }
    }
    return;
  }
  const T cn = cl * cos(a) + (cd - cd0) * sin(a);
  fa = fa_in;
  const double k = 0.1 * kR2D;
  const T off = value(cn_offset) == 0.0 ? T(0.0)
                                        : cn_offset * (tanh_t(k * (a + kPi / 2.0)) - tanh_t(k * (a - kPi / 2.0))) / 2.0;
  if (av >= value(zero_upper) || av <= value(zero_lower)) {
    f = 0.0, fs = cn;
  } else if (av >= value(alpha_lower) && av <= value(alpha_upper)) {
    f = 1.0, fs = 0.5 * (cn + off);
  } else {
    const T ratio = equal_real(value(fa), value(off)) ? T(1.0) : (cn - off) / (fa - off);
    if (value(ratio) <= 0.25) {
      f = 0.0, fs = cn;
    } else if (value(ratio) >= 1.0) {
      f = 1.0, fs = 0.5 * (cn + off);
    } else {
      const T s = sqrt(ratio);
      f = (2.0 * s - 1.0) * (2.0 * s - 1.0);
      fs = (fa - off) * (3.0 * s - 1.0) / (4.0 * s) + off;
    }
  }
}

// The fully attached C_n of the vortex formulation at angle a from the (double) parameters.
double fully_attached_cn_d(double a, const UaTableParameters& p, double cn_static) {
  if (a >= p.alpha_lower && a <= p.alpha_upper) return cn_static;
  if (a > p.alpha_upper) {
    const double x[3] = {p.alpha_upper, p.alpha_break_upper, p.alpha0_reverse_flow};
    const double y[3] = {p.c_alpha_upper, p.cn_break_upper, 0.0};
    return interp_extrap<double>(a, x, y, 3);
  }
  const double x[3] = {p.alpha0_reverse_flow - kTwoPi, p.alpha_break_lower, p.alpha_lower};
  const double y[3] = {0.0, p.cn_break_lower, p.c_alpha_lower};
  return interp_extrap<double>(a, x, y, 3);
}

// Static cl, cd of one table at a (radians), linear on the table.
void static_at(const AerofoilPolar& pol, const std::vector<double>& alpha, double a, double& cl, double& cd) {
  cl = interp_stp(a, alpha, pol.cl);
  cd = interp_stp(a, alpha, pol.cd);
}

// Kirchhoff ratio (the quantity compared with 1/4) at a, for one table.
double kirchhoff_ratio_d(bool nf, const AerofoilPolar& pol, const UaTableParameters& p, double a) {
  double cl, cd;
  static_at(pol, p.alpha_rad, a, cl, cd);
  if (!nf) {
    if (equal_real(a, p.alpha0)) return 1.0;  // zero lift: attached by definition (OpenFAST's f_st = 1)
    const double L = p.c_lalpha * (a - p.alpha0);
    return L == 0.0 ? 1.0 : cl / L;
  }
  const double cn = cl * std::cos(a) + (cd - p.cd0) * std::sin(a);
  const double fa = fully_attached_cn_d(a, p, cn);
  const double off = cn_offset_at(p.cn_offset, a);
  return equal_real(fa, off) ? 1.0 : (cn - off) / (fa - off);
}

// First angle, walking from table row `start` in direction `step`, where the Kirchhoff ratio reaches 1/4:
// located on the interpolated table by bisection inside the first segment whose far end is at or below it.
double first_zero(bool nf, const AerofoilPolar& pol, const UaTableParameters& p, std::size_t start, int step) {
  const std::size_t n = p.alpha_rad.size();
  long i = static_cast<long>(start);
  while (true) {
    const long j = i + step;
    if (j < 0 || j >= static_cast<long>(n)) return step > 0 ? kPi : -kPi;
    const double aj = p.alpha_rad[static_cast<std::size_t>(j)];
    if (kirchhoff_ratio_d(nf, pol, p, aj) <= 0.25) {
      double lo = p.alpha_rad[static_cast<std::size_t>(i)], hi = aj;  // ratio(lo) > 1/4 >= ratio(hi)
      if (kirchhoff_ratio_d(nf, pol, p, lo) <= 0.25) return lo;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (kirchhoff_ratio_d(nf, pol, p, mid) <= 0.25) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      return hi;
    }
    i = j;
  }
}

// OpenFAST's ComputeUASeparationFunction_zero: break points, and f = 0, C_fs = static beyond them.
void separation_zero(UaTableParameters& p, const std::vector<double>& c_static) {
  const std::size_t n = p.alpha_rad.size();
  const std::vector<double>& a = p.alpha_rad;
  // iTemp: first minimum of f below alpha_lower; iLow: the last angle below alpha_lower with that f.
  std::size_t itemp = n, ilow = 0, ihigh = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] < p.alpha_lower && (itemp == n || p.f_st[i] < p.f_st[itemp])) itemp = i;
  }
  if (itemp == n) itemp = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] < p.alpha_lower && p.f_st[i] == p.f_st[itemp]) ilow = i;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] > p.alpha_upper && (ihigh == n || p.f_st[i] < p.f_st[ihigh])) ihigh = i;
  }
  if (ihigh == n) ihigh = n - 1;
  p.alpha_break_upper = a[ihigh];
  p.alpha_break_lower = a[ilow];
  p.cn_break_upper = p.c_fa[ihigh];
  p.cn_break_lower = p.c_fa[ilow];
  const double rate =
      (p.cn_break_upper - p.cn_break_lower) / ((p.alpha_break_upper - kTwoPi) - p.alpha_break_lower);
  for (std::size_t i = 0; i <= ilow; ++i) {
    p.c_fa[i] = (a[i] - p.alpha_break_lower) * rate + p.cn_break_lower;
    p.c_fs[i] = c_static[i];
    p.f_st[i] = 0.0;
  }
  for (std::size_t i = ihigh; i < n; ++i) {
    p.c_fa[i] = (a[i] - p.alpha_break_upper) * rate + p.cn_break_upper;
    p.c_fs[i] = c_static[i];
    p.f_st[i] = 0.0;
  }
}

// OpenFAST's ComputeUASeparationFunction_onCl (hgm and oye).
void separation_on_cl_openfast(UaTableParameters& p, const AerofoilPolar& pol) {
  const std::size_t n = p.alpha_rad.size();
  p.f_st.assign(n, 0.0), p.c_fs.assign(n, 0.0), p.c_fa.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = p.alpha_rad[i], cl = pol.cl[i];
    double f, fs;
    if (equal_real(a, p.alpha0)) {
      f = 1.0, fs = cl / 2.0;
    } else {
      const double r = std::max(0.0, cl / (p.c_lalpha * (a - p.alpha0)));
      f = (2.0 * std::sqrt(r) - 1.0) * (2.0 * std::sqrt(r) - 1.0);
      if (f < 1.0) {
        f = std::max(0.0, f);
        fs = (cl - p.c_lalpha * (a - p.alpha0) * f) / (1.0 - f);
      } else {
        f = 1.0, fs = cl / 2.0;
      }
    }
    p.f_st[i] = f, p.c_fs[i] = fs, p.c_fa[i] = p.c_lalpha * (a - p.alpha0);
  }
  separation_zero(p, pol.cl);
  for (std::size_t i = 0; i < n; ++i) {  // "ensuring everything is in harmony"
    const double fs = p.c_fs[i], inv = p.c_lalpha * (p.alpha_rad[i] - p.alpha0);
    p.f_st[i] = equal_real(inv, fs) ? 1.0 : std::clamp((pol.cl[i] - fs) / (inv - fs), 0.0, 1.0);
  }
}

// OpenFAST's ComputeUA360_AttachedFlow (hgm_vortex): snaps the attached range to table angles, fully
// attached C_n, break points, reverse-flow zero.
void attached_flow_cn(UaTableParameters& p, std::size_t& il, std::size_t& iu) {
  const std::vector<double>& a = p.alpha_rad;
  const std::vector<double>& cn = p.cn;
  const std::size_t n = a.size();
  lower_upper_index(a, p.alpha_lower, p.alpha_upper, il, iu);
  p.alpha_lower = a[il], p.alpha_upper = a[iu];
  p.c_alpha_lower = cn[il], p.c_alpha_upper = cn[iu];
  const double su = (cn[iu - 1] - cn[iu]) / (a[iu - 1] - a[iu]);
  const double a0u = equal_real(su, 0.0) ? a[iu] : a[iu] - cn[iu] / su;
  const double sl = (cn[il] - cn[il + 1]) / (a[il] - a[il + 1]);
  const double a0l = equal_real(sl, 0.0) ? a[il] : a[il] - cn[il] / sl;
  const std::vector<double> roots = f_zeros(a, cn, 0, n - 1, true);
  p.alpha0_reverse_flow = a[0];
  double best = -1.0;
  for (double r : roots) {
    if (std::abs(r) >= 45.0 * kD2R && std::abs(r) > best) best = std::abs(r), p.alpha0_reverse_flow = r;
  }
  if (best >= 0.0 && p.alpha0_reverse_flow < -kPi / 2.0) p.alpha0_reverse_flow += kTwoPi;
  const double srf = -kTwoPi;
  p.alpha_break_upper = (srf * p.alpha0_reverse_flow - su * a0u) / (srf - su);
  p.cn_break_upper = su * (p.alpha_break_upper - a0u);
  p.alpha_break_lower = (srf * (p.alpha0_reverse_flow - kTwoPi) - sl * a0l) / (srf - sl);
  p.cn_break_lower = sl * (p.alpha_break_lower - a0l);
  p.c_fa.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) p.c_fa[i] = fully_attached_cn_d(a[i], p, cn[i]);
  p.cn_offset = cn[il] > -0.05 ? cn[il] + 0.05 : 0.0;
}

// OpenFAST's ComputeUA360_updateSeparationF and updateCnSeparated (hgm_vortex, openfast construction).
void separation_on_cn_openfast(UaTableParameters& p, std::size_t il, std::size_t iu) {
  const std::vector<double>& a = p.alpha_rad;
  const std::vector<double>& cn = p.cn;
  const std::size_t n = a.size();
  p.f_st.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double off = cn_offset_at(p.cn_offset, a[i]);
    double ratio = equal_real(p.c_fa[i], off) ? 1.0 : (cn[i] - off) / (p.c_fa[i] - off);
    ratio = std::max(0.25, ratio);
    const double f = (2.0 * std::sqrt(ratio) - 1.0) * (2.0 * std::sqrt(ratio) - 1.0);
    p.f_st[i] = std::clamp(f, 0.0, 1.0);
  }
  for (std::size_t i = il; i <= iu; ++i) p.f_st[i] = 1.0;
  // A second peak near 180 deg: make f fall monotonically from a single reverse-flow peak (1-based,
  // circularly shifted so the array starts just after the lower break).
  std::size_t s = 0;  // iLowerBreak (1-based; 0 when no angle is at or below the break)
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] <= p.alpha_break_lower) s = i + 1;
  std::vector<double> al(n + 1), fl(n + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    const std::size_t src = (i - 1 + s) % n;  // 0-based
    al[i] = a[src];
    fl[i] = p.f_st[src];
  }
  for (std::size_t r = 2; r <= n; ++r)
    if (al[r] < al[r - 1]) al[r] += kTwoPi;
  std::size_t irev = 0, iub = 0;
  for (std::size_t r = 1; r <= n; ++r) {
    if (al[r] > p.alpha_break_upper && (irev == 0 || fl[r] > fl[irev])) irev = r;
    if (iub == 0 && al[r] >= p.alpha_break_upper) iub = r;
  }
  if (irev > 0 && iub > 0) {
    for (std::size_t r = irev - 1; r >= iub + 1 && r >= 2; --r) {
      if (equal_real(fl[r], 0.0)) fl[r - 1] = 0.0;
      if (fl[r - 1] > fl[r]) fl[r] = 0.5 * (fl[r + 1] + fl[r - 1]);
    }
    for (std::size_t r = irev + 1; r + 1 <= n; ++r) {
      if (equal_real(fl[r], 0.0)) fl[r + 1] = 0.0;
      if (fl[r + 1] > fl[r]) fl[r] = 0.5 * (fl[r + 1] + fl[r - 1]);
    }
  }
  for (std::size_t i = 1; i <= n; ++i) p.f_st[(i - 1 + s) % n] = fl[i];
  p.c_fs.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double off = cn_offset_at(p.cn_offset, a[i]);
    p.c_fs[i] = equal_real(p.f_st[i], 1.0) ? 0.5 * (cn[i] + off)
                                            : (cn[i] - p.c_fa[i] * p.f_st[i]) / (1.0 - p.f_st[i]);
  }
}

// alpha1 / alpha2: where f_st = 0.7 above alpha_upper / below alpha_lower (OpenFAST's root choice).
void critical_angles(UaTableParameters& p, std::size_t il, std::size_t iu) {
  const std::vector<double>& a = p.alpha_rad;
  const std::size_t n = a.size();
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) g[i] = kFAtCriticalCn - p.f_st[i];
  std::size_t guess = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i] >= p.alpha_upper && p.f_st[i] <= kFAtCriticalCn) {
      guess = i;
      break;
    }
  }
  auto pick = [&](const std::vector<double>& roots, double at) {
    if (roots.empty()) return at;
    double best = roots[0];
    for (double r : roots)
      if (std::abs(r - at) < std::abs(best - at)) best = r;
    return best;
  };
  p.alpha1 = pick(f_zeros(a, g, iu, n - 1), a[guess]);
  std::size_t guess2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] <= p.alpha_lower && p.f_st[i] <= kFAtCriticalCn) guess2 = i;
  p.alpha2 = pick(f_zeros(a, g, 0, il), a[guess2]);
}

}  // namespace

const char* to_string(DynamicStallFormulation f) {
  switch (f) {
    case DynamicStallFormulation::hgm: return "hgm";
    case DynamicStallFormulation::hgm_vortex: return "hgm_vortex";
    case DynamicStallFormulation::oye: return "oye";
  }
  return "?";
}

const char* to_string(SeparationConstruction c) {
  return c == SeparationConstruction::monotone ? "monotone" : "openfast";
}

int uamod(DynamicStallFormulation f) {
  switch (f) {
    case DynamicStallFormulation::hgm: return 4;
    case DynamicStallFormulation::hgm_vortex: return 5;
    case DynamicStallFormulation::oye: return 6;
  }
  return 0;
}

UaTableParameters derive_ua_parameters(const AerofoilPolar& pol, DynamicStallFormulation formulation,
                                       SeparationConstruction construction) {
  const bool nf = uses_normal_force(formulation);
  UaTableParameters p;
  p.reynolds = pol.reynolds;
  const std::size_t n = pol.alpha_deg.size();
  p.alpha_rad.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.alpha_rad[i] = pol.alpha_deg[i] * kD2R;
  p.alpha_rad.front() = -kPi;
  p.alpha_rad.back() = kPi;
  auto given = [&](const char* name) { return pol.ua_value(name); };
  auto given_angle = [&](const char* name) -> std::optional<double> {
    const auto v = pol.ua_value(name);
    if (v) return *v * kD2R;
    return std::nullopt;
  };
  const AttachedFit fit =
      find_attached_range(pol, AttachedFitOverrides{given_angle("alphaLower"), given_angle("alphaUpper"), given("Cd0")});
  p.cd0 = fit.cd0;
  p.alpha_lower = fit.alpha_lower, p.alpha_upper = fit.alpha_upper;
  p.alpha0 = given_angle("alpha0").value_or(fit.cylinder ? 0.0 : fit.alpha0);
  p.c_lalpha = given("C_lalpha").value_or(fit.cylinder ? 0.0 : fit.cl_slope);
  p.c_nalpha = given("C_nalpha").value_or(fit.cylinder ? 0.0 : fit.cn_slope);
  p.cm0 = given("Cm0").value_or(pol.has_cm ? interp_stp(p.alpha0, p.alpha_rad, pol.cm) : 0.0);
  p.ua_cutout = given_angle("UACutout").value_or(45.0 * kD2R);
  p.ua_cutout_delta = given_angle("UACutout_delta").value_or(5.0 * kD2R);
  p.cn = fit.cn;
  if (fit.cylinder) {
    p.usable = false;
    p.reason = "no attached range: C_D is constant or C_L stays below 0.01 within +-20 deg";
  } else if (!(p.c_lalpha > 0.0)) {
    p.usable = false;
    p.reason = "the lift slope at zero lift is not positive (C_L,alpha = " + std::to_string(p.c_lalpha) + " /rad)";
  }
  std::size_t il = 0, iu = 1;
  if (!nf) {
    if (p.usable) {
      if (construction == SeparationConstruction::openfast) {
        separation_on_cl_openfast(p, pol);
      } else {
        // First zeros of the monotone inversion, walking out from zero lift (a table angle at alpha_0 itself,
        // within round-off, counts as attached and is where both walks start).
        std::size_t ilo = 0;
        while (ilo + 1 < n && p.alpha_rad[ilo + 1] < p.alpha0 && !equal_real(p.alpha_rad[ilo + 1], p.alpha0)) ++ilo;
        std::size_t iup = ilo + 1;
        if (iup < n && equal_real(p.alpha_rad[iup], p.alpha0)) ilo = iup;  // start both walks at the zero-lift angle
        p.alpha_f_zero_upper = first_zero(false, pol, p, std::min(iup, n - 1), +1);
        p.alpha_f_zero_lower = first_zero(false, pol, p, ilo, -1);
        if (kirchhoff_ratio_d(false, pol, p, p.alpha_rad[std::min(iup, n - 1)]) <= 0.25)
          p.alpha_f_zero_upper = p.alpha_rad[std::min(iup, n - 1)];
        if (kirchhoff_ratio_d(false, pol, p, p.alpha_rad[ilo]) <= 0.25) p.alpha_f_zero_lower = p.alpha_rad[ilo];
        p.f_st.assign(n, 0.0), p.c_fs.assign(n, 0.0), p.c_fa.assign(n, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
          double f, fs, fa;
          monotone_separation<double>(false, p.alpha_rad[i], pol.cl[i], pol.cd[i], p.alpha0, p.c_lalpha, p.cd0, 0.0,
                                      p.alpha_lower, p.alpha_upper, p.alpha_f_zero_lower, p.alpha_f_zero_upper, 0.0, f,
                                      fs, fa);
          p.f_st[i] = f, p.c_fs[i] = fs, p.c_fa[i] = fa;
        }
        // Break points as OpenFAST places them (reported; the model does not use them for hgm/oye).
        const std::vector<double> fs_keep = p.c_fs, f_keep = p.f_st, fa_keep = p.c_fa;
        separation_zero(p, pol.cl);
        p.c_fs = fs_keep, p.f_st = f_keep, p.c_fa = fa_keep;
      }
      lower_upper_index(p.alpha_rad, p.alpha_lower, p.alpha_upper, il, iu);
    } else {
      p.f_st.assign(n, 0.0), p.c_fs = pol.cl, p.c_fa.assign(n, 0.0);
    }
    p.c_alpha_lower = interp_stp(p.alpha_lower, p.alpha_rad, pol.cl);
    p.c_alpha_upper = interp_stp(p.alpha_upper, p.alpha_rad, pol.cl);
  } else {
    attached_flow_cn(p, il, iu);
    if (p.usable && construction == SeparationConstruction::monotone && il >= iu) {
      // Evaluated between table angles, the C_n ratio is singular where C_n,fa crosses the offset next to
      // a one-angle attached range (the 20,000 table: at 0.8 deg); tabulated (openfast) it is only sampled.
      p.usable = false;
      p.reason = "the attached range holds a single table angle, where the C_n-based separation function is singular";
    }
    if (construction == SeparationConstruction::openfast || !p.usable) {
      separation_on_cn_openfast(p, il, iu);
    } else {
      p.alpha_f_zero_upper = first_zero(true, pol, p, iu, +1);
      p.alpha_f_zero_lower = first_zero(true, pol, p, il, -1);
      p.f_st.assign(n, 0.0), p.c_fs.assign(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        double f, fs, fa;
        monotone_separation<double>(true, p.alpha_rad[i], pol.cl[i], pol.cd[i], p.alpha0, p.c_lalpha, p.cd0,
                                    p.cn_offset, p.alpha_lower, p.alpha_upper, p.alpha_f_zero_lower,
                                    p.alpha_f_zero_upper, p.c_fa[i], f, fs, fa);
        p.f_st[i] = f, p.c_fs[i] = fs;
      }
    }
  }
  critical_angles(p, il, iu);
  if (const auto v = given_angle("alpha1")) p.alpha1 = *v;
  if (const auto v = given_angle("alpha2")) p.alpha2 = *v;
  p.cn1 = given("Cn1").value_or(interp_stp(p.alpha1, p.alpha_rad, p.cn));
  p.cn2 = given("Cn2").value_or(interp_stp(p.alpha2, p.alpha_rad, p.cn));
  if (construction == SeparationConstruction::openfast) {
    p.alpha_f_zero_upper = kPi, p.alpha_f_zero_lower = -kPi;  // not used
  }
  return p;
}

namespace {

Aerofoil usable_tables(const Aerofoil& a, const std::vector<UaTableParameters>& all) {
  Aerofoil u = a;
  u.polars.clear();
  for (std::size_t i = 0; i < a.polars.size(); ++i)
    if (all[i].usable) u.polars.push_back(a.polars[i]);
  if (u.polars.empty()) {
    std::string why;
    for (const auto& p : all) why += " Re " + std::to_string(p.reynolds) + ": " + p.reason + ";";
    throw std::invalid_argument("aerofoil '" + a.name + "' has no table usable for dynamic stall:" + why);
  }
  return u;
}

std::vector<UaTableParameters> derive_all(const Aerofoil& a, DynamicStallFormulation f, SeparationConstruction c) {
  validate_aerofoil(a);
  std::vector<UaTableParameters> all;
  for (const AerofoilPolar& p : a.polars) all.push_back(derive_ua_parameters(p, f, c));
  return all;
}

}  // namespace

DynamicStallTables::DynamicStallTables(const Aerofoil& aerofoil, DynamicStallFormulation formulation,
                                       SeparationConstruction construction)
    : formulation_(formulation),
      construction_(construction),
      all_(derive_all(aerofoil, formulation, construction)),
      lookup_(usable_tables(aerofoil, all_)) {
  for (const auto& p : all_)
    if (p.usable) used_.push_back(p);
}

template <typename T>
UaParametersAt<T> DynamicStallTables::parameters(const T& reynolds) const {
  UaParametersAt<T> q;
  q.re = lookup_.bracket(reynolds);
  const UaTableParameters& lo = used_[q.re.lower];
  const UaTableParameters& hi = used_[q.re.upper];
  const bool one = q.re.lower == q.re.upper;
  const T w = q.re.weight;
  auto mix = [&](double UaTableParameters::*m) -> T {
    return one ? T(lo.*m) : T(lo.*m) + w * (hi.*m - lo.*m);
  };
  q.alpha0 = mix(&UaTableParameters::alpha0);
  q.c_lalpha = mix(&UaTableParameters::c_lalpha);
  q.c_nalpha = mix(&UaTableParameters::c_nalpha);
  q.cd0 = mix(&UaTableParameters::cd0);
  q.cm0 = mix(&UaTableParameters::cm0);
  q.cn1 = mix(&UaTableParameters::cn1);
  q.cn2 = mix(&UaTableParameters::cn2);
  q.alpha_upper = mix(&UaTableParameters::alpha_upper);
  q.alpha_lower = mix(&UaTableParameters::alpha_lower);
  q.c_alpha_upper = mix(&UaTableParameters::c_alpha_upper);
  q.c_alpha_lower = mix(&UaTableParameters::c_alpha_lower);
  q.alpha_break_upper = mix(&UaTableParameters::alpha_break_upper);
  q.alpha_break_lower = mix(&UaTableParameters::alpha_break_lower);
  q.cn_break_upper = mix(&UaTableParameters::cn_break_upper);
  q.cn_break_lower = mix(&UaTableParameters::cn_break_lower);
  q.alpha0_reverse_flow = mix(&UaTableParameters::alpha0_reverse_flow);
  q.cn_offset = mix(&UaTableParameters::cn_offset);
  q.alpha_f_zero_upper = mix(&UaTableParameters::alpha_f_zero_upper);
  q.alpha_f_zero_lower = mix(&UaTableParameters::alpha_f_zero_lower);
  q.ua_cutout = mix(&UaTableParameters::ua_cutout);
  q.ua_cutout_delta = mix(&UaTableParameters::ua_cutout_delta);
  return q;
}

template <typename T>
T DynamicStallTables::fully_attached_cn(const T& a, const UaParametersAt<T>& p, const T& cn_static) const {
  const double v = value(a);
  if (v >= value(p.alpha_lower) && v <= value(p.alpha_upper)) return cn_static;
  if (v > value(p.alpha_upper)) {
    const T x[3] = {p.alpha_upper, p.alpha_break_upper, p.alpha0_reverse_flow};
    const T y[3] = {p.c_alpha_upper, p.cn_break_upper, T(0.0)};
    return interp_extrap<T>(a, x, y, 3);
  }
  const T x[3] = {p.alpha0_reverse_flow - kTwoPi, p.alpha_break_lower, p.alpha_lower};
  const T y[3] = {T(0.0), p.cn_break_lower, p.c_alpha_lower};
  return interp_extrap<T>(a, x, y, 3);
}

template <typename T>
SeparationSample<T> DynamicStallTables::at(const T& alpha_rad, const UaParametersAt<T>& p) const {
  using std::cos;
  using std::sin;
  SeparationSample<T> s;
  const T a = wrap_angle(alpha_rad);
  const bool two = p.re.lower != p.re.upper;
  const T& w = p.re.weight;
  const TableCoefficients<T> c_lo = lookup_.lookup_table(a, p.re.lower);
  const TableCoefficients<T> c_hi = two ? lookup_.lookup_table(a, p.re.upper) : c_lo;
  if (two) {
    auto mix = [&](const T& x, const T& y) { return x + w * (y - x); };
    s.coefficients.cl = mix(c_lo.cl, c_hi.cl);
    s.coefficients.cd = mix(c_lo.cd, c_hi.cd);
    s.coefficients.cm = mix(c_lo.cm, c_hi.cm);
    s.coefficients.dcl_dalpha = mix(c_lo.dcl_dalpha, c_hi.dcl_dalpha);
    s.coefficients.dcd_dalpha = mix(c_lo.dcd_dalpha, c_hi.dcd_dalpha);
    s.coefficients.dcm_dalpha = mix(c_lo.dcm_dalpha, c_hi.dcm_dalpha);
  } else {
    s.coefficients = c_lo;
  }
  s.coefficients.reynolds_clamped = p.re.clamped;
  const bool nf = uses_normal_force(formulation_);
  if (nf) s.cn = s.coefficients.cl * cos(a) + (s.coefficients.cd - p.cd0) * sin(a);
  if (construction_ == SeparationConstruction::openfast) {
    auto column = [&](std::size_t t, const std::vector<double> UaTableParameters::*col) {
      return interpolate_clamped<T>(used_[t].alpha_rad, used_[t].*col, a);
    };
    auto mixed = [&](const std::vector<double> UaTableParameters::*col) -> T {
      if (!two) return column(p.re.lower, col);
      return (1.0 - w) * column(p.re.lower, col) + w * column(p.re.upper, col);
    };
    s.f_st = mixed(&UaTableParameters::f_st);
    s.c_fs = mixed(&UaTableParameters::c_fs);
    s.c_fa = mixed(&UaTableParameters::c_fa);
    if (value(s.f_st) < 0.0) s.f_st = 0.0;
    if (value(s.f_st) > 1.0) s.f_st = 1.0;
    return s;
  }
  // monotone: evaluated on each bracketing table at this angle, then interpolated in log Re like the
  // tabulated construction, so f_st stays continuous in alpha at every Re.
  auto one = [&](std::size_t t, const TableCoefficients<T>& c, T& f, T& fs, T& fa) {
    const UaTableParameters& q = used_[t];
    T fa_in = 0.0;
    if (nf) {
      UaParametersAt<T> pt;
      pt.alpha_lower = q.alpha_lower, pt.alpha_upper = q.alpha_upper;
      pt.c_alpha_lower = q.c_alpha_lower, pt.c_alpha_upper = q.c_alpha_upper;
      pt.alpha_break_lower = q.alpha_break_lower, pt.alpha_break_upper = q.alpha_break_upper;
      pt.cn_break_lower = q.cn_break_lower, pt.cn_break_upper = q.cn_break_upper;
      pt.alpha0_reverse_flow = q.alpha0_reverse_flow;
      fa_in = fully_attached_cn(a, pt, c.cl * cos(a) + (c.cd - q.cd0) * sin(a));
    }
    monotone_separation<T>(nf, a, c.cl, c.cd, T(q.alpha0), T(q.c_lalpha), T(q.cd0), T(q.cn_offset),
                           T(q.alpha_lower), T(q.alpha_upper), T(q.alpha_f_zero_lower), T(q.alpha_f_zero_upper),
                           fa_in, f, fs, fa);
  };
  one(p.re.lower, c_lo, s.f_st, s.c_fs, s.c_fa);
  if (two) {
    T f2, fs2, fa2;
    one(p.re.upper, c_hi, f2, fs2, fa2);
    s.f_st = s.f_st + w * (f2 - s.f_st);
    s.c_fs = s.c_fs + w * (fs2 - s.c_fs);
    s.c_fa = s.c_fa + w * (fa2 - s.c_fa);
  }
  return s;
}

template <typename T>
T DynamicStallTables::f_st_at(const T& alpha_rad, const UaParametersAt<T>& p) const {
  if (construction_ != SeparationConstruction::monotone || uses_normal_force(formulation_)) return at(alpha_rad, p).f_st;
  const T a = wrap_angle(alpha_rad);
  auto one = [&](std::size_t t) {
    const UaTableParameters& q = used_[t];
    T f, fs, fa;
    monotone_separation<T>(false, a, lookup_.lookup_table_cl(a, t), T(0.0), T(q.alpha0), T(q.c_lalpha), T(q.cd0),
                           T(q.cn_offset), T(q.alpha_lower), T(q.alpha_upper), T(q.alpha_f_zero_lower),
                           T(q.alpha_f_zero_upper), T(0.0), f, fs, fa);
    return f;
  };
  const T f = one(p.re.lower);
  if (p.re.lower == p.re.upper) return f;
  const T f2 = one(p.re.upper);
  return f + p.re.weight * (f2 - f);
}

#define CYCLO_INSTANTIATE_SEPARATION(T)                                                                 \
  template T DynamicStallTables::f_st_at<T>(const T&, const UaParametersAt<T>&) const;                  \
  template UaParametersAt<T> DynamicStallTables::parameters<T>(const T&) const;                        \
  template SeparationSample<T> DynamicStallTables::at<T>(const T&, const UaParametersAt<T>&) const;    \
  template T DynamicStallTables::fully_attached_cn<T>(const T&, const UaParametersAt<T>&, const T&) const;
CYCLO_INSTANTIATE_SEPARATION(double)
CYCLO_INSTANTIATE_SEPARATION(Jet<2>)
CYCLO_INSTANTIATE_SEPARATION(Jet<4>)
CYCLO_INSTANTIATE_SEPARATION(Jet<8>)
CYCLO_INSTANTIATE_SEPARATION(Jet<16>)
CYCLO_INSTANTIATE_SEPARATION(Jet<34>)
#undef CYCLO_INSTANTIATE_SEPARATION

}  // namespace cyclo::rotor
