#include "cyclo/rotor/aerofoil.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <type_traits>
#include <limits>
#include <numbers>
#include <sstream>

namespace cyclo::rotor {

namespace {

constexpr double kPiLocal = std::numbers::pi;
constexpr double kDegToRad = kPiLocal / 180.0;
constexpr double kAngleTol = 1e-9;   // deg: "exactly" -180, 0, 180
constexpr double kSymmetryTol = 1e-9;  // C_L, C_M at 0 and 180 deg of a half table
constexpr double kMaxGapDeg = 30.0;
// The least Reynolds number: 1e6 times the least normal double (2.2e-302). Below it the number, or its value in
// millions as an AeroDyn file gives it, is subnormal and does not survive being written and read back.
constexpr double kMinReynolds = 1e6 * std::numeric_limits<double>::min();

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

bool iequals(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

// Line to name for row i of a table: its source line, else the table's Reynolds line.
int row_line_or(const AerofoilPolar& p, std::size_t i) {
  const int l = p.line_of_row(i);
  return l > 0 ? l : p.reynolds_line;
}

std::string table_name(const AerofoilPolar& p) { return "table at Re = " + fmt(p.reynolds); }

std::string row_name(const AerofoilPolar& p, std::size_t i) {
  return p.line_of_row(i) > 0 ? std::string() : " (row " + std::to_string(i + 1) + ")";
}

// Triweight kernel smoothing over an irregular grid, radius in the grid's units.
std::vector<double> kernel_smooth_triweight(const std::vector<double>& x, const std::vector<double>& f,
                                            double radius) {
  const double r = std::max(std::abs(radius), std::numeric_limits<double>::epsilon());
  std::vector<double> out(f.size(), 0.0);
  for (std::size_t j = 0; j < x.size(); ++j) {
    double ksum = 0.0, acc = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double u = std::clamp((x[i] - x[j]) / r, -1.0, 1.0);
      const double b = 1.0 - u * u;
      const double k = 35.0 / 32.0 * b * b * b;
      ksum += k;
      acc += k * f[i];
    }
    out[j] = ksum > 0.0 ? acc / ksum : 0.0;
  }
  return out;
}

// Linear interpolation, clamped to the end values outside the grid.
double interp_clamped(const std::vector<double>& x, const std::vector<double>& y, double v) {
  const std::size_t n = x.size();
  if (n == 1 || v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin()) - 1;
  i = std::min(i, n - 2);
  return y[i] + (y[i + 1] - y[i]) * (v - x[i]) / (x[i + 1] - x[i]);
}

void least_squares_line(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                        std::size_t last, double& slope, double& intercept) {
  const double n = static_cast<double>(last - first + 1);
  double mx = 0.0, my = 0.0;
  for (std::size_t i = first; i <= last; ++i) mx += x[i], my += y[i];
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = first; i <= last; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  slope = sxx > 0.0 ? sxy / sxx : 0.0;
  intercept = my - slope * mx;
}

bool equal_real(double a, double b) {
  // OpenFAST's EqualRealNos (double): |a - b| <= max(|a + b|, 1) * 100 eps / 2.
  const double tol = 100.0 * std::numeric_limits<double>::epsilon() / 2.0;
  return std::abs(a - b) <= std::max(std::abs(a + b), 1.0) * tol;
}

}  // namespace

AerofoilError::AerofoilError(std::string source, int line, std::string message)
    : std::invalid_argument((line > 0 ? source + ":" + std::to_string(line) : source) + ": " + message),
      source_(std::move(source)),
      line_(line),
      message_(std::move(message)) {}

std::optional<double> AerofoilPolar::ua_value(const std::string& name) const {
  for (const auto& c : ua_coefficients) {
    if (iequals(c.name, name)) return c.value;
  }
  return std::nullopt;
}

void validate_aerofoil(const Aerofoil& a) {
  const std::string& src = a.name.empty() ? std::string("aerofoil") : a.name;
  if (a.polars.empty()) throw AerofoilError(src, 0, "no tables: an aerofoil needs at least one table");
  for (const AerofoilPolar& p : a.polars) {
    if (!std::isfinite(p.reynolds) || p.reynolds <= 0.0) {
      throw AerofoilError(src, p.reynolds_line,
                          "Reynolds number must be finite and > 0; got " + fmt(p.reynolds));
    }
    if (p.reynolds < kMinReynolds) {
      throw AerofoilError(src, p.reynolds_line,
                          "Reynolds number must be at least " + fmt(kMinReynolds) +
                              " (smaller ones, or their value in millions, are subnormal doubles); got " + fmt(p.reynolds));
    }
    const std::size_t n = p.alpha_deg.size();
    if (p.cl.size() != n || p.cd.size() != n || p.cm.size() != n) {
      throw AerofoilError(src, p.reynolds_line,
                          table_name(p) + ": alpha, C_L, C_D and C_M must have one value per angle");
    }
    if (!p.row_line.empty() && p.row_line.size() != n) {
      throw AerofoilError(src, p.reynolds_line, table_name(p) + ": row_line must be empty or one per row");
    }
    if (n < 2) {
      throw AerofoilError(src, n == 1 ? row_line_or(p, 0) : p.reynolds_line,
                          table_name(p) + ": a table needs at least 2 rows; got " + std::to_string(n));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const char* bad = !std::isfinite(p.alpha_deg[i]) ? "alpha"
                        : !std::isfinite(p.cl[i])      ? "C_L"
                        : !std::isfinite(p.cd[i])      ? "C_D"
                        : !std::isfinite(p.cm[i])      ? "C_M"
                                                       : nullptr;
      if (bad) {
        throw AerofoilError(src, row_line_or(p, i),
                            table_name(p) + row_name(p, i) + ": " + bad + " is not a finite number");
      }
    }
    for (std::size_t i = 1; i < n; ++i) {
      const double d = p.alpha_deg[i] - p.alpha_deg[i - 1];
      if (d == 0.0) {
        throw AerofoilError(src, row_line_or(p, i),
                            table_name(p) + row_name(p, i) + ": angle " + fmt(p.alpha_deg[i]) +
                                " deg is repeated (angles must be strictly increasing)");
      }
      if (d < 0.0) {
        throw AerofoilError(src, row_line_or(p, i),
                            table_name(p) + row_name(p, i) + ": angle " + fmt(p.alpha_deg[i]) +
                                " deg follows " + fmt(p.alpha_deg[i - 1]) +
                                " deg (angles must be strictly increasing)");
      }
      if (d > kMaxGapDeg + kAngleTol) {
        throw AerofoilError(src, row_line_or(p, i),
                            table_name(p) + row_name(p, i) + ": gap of " + fmt(d) + " deg from " +
                                fmt(p.alpha_deg[i - 1]) + " to " + fmt(p.alpha_deg[i]) +
                                " deg is larger than the 30 deg allowed");
      }
    }
    if (std::abs(p.alpha_deg.front() + 180.0) > kAngleTol) {
      throw AerofoilError(src, row_line_or(p, 0),
                          table_name(p) + row_name(p, 0) + ": the first angle must be -180 deg (full circle); got " +
                              fmt(p.alpha_deg.front()) +
                              " deg (a symmetric section may be given from 0 to 180 deg and is mirrored)");
    }
    if (std::abs(p.alpha_deg.back() - 180.0) > kAngleTol) {
      throw AerofoilError(src, row_line_or(p, n - 1),
                          table_name(p) + row_name(p, n - 1) +
                              ": the last angle must be 180 deg (full circle); got " + fmt(p.alpha_deg.back()) +
                              " deg");
    }
  }
  for (std::size_t t = 1; t < a.polars.size(); ++t) {
    const AerofoilPolar& lo = a.polars[t - 1];
    const AerofoilPolar& hi = a.polars[t];
    if (hi.reynolds == lo.reynolds) {
      throw AerofoilError(src, hi.reynolds_line,
                          "two tables at the same Reynolds number " + fmt(hi.reynolds) +
                              (lo.reynolds_line > 0 ? " (the other on line " + std::to_string(lo.reynolds_line) + ")"
                                                    : std::string()));
    }
    if (hi.reynolds < lo.reynolds) {
      throw AerofoilError(src, hi.reynolds_line,
                          "tables must be in increasing order of Reynolds number: " + fmt(hi.reynolds) +
                              " follows " + fmt(lo.reynolds));
    }
  }
}

bool is_half_polar(const AerofoilPolar& p) {
  return p.alpha_deg.size() >= 2 && std::abs(p.alpha_deg.front()) <= kAngleTol &&
         std::abs(p.alpha_deg.back() - 180.0) <= kAngleTol;
}

AerofoilPolar mirror_half_polar(const AerofoilPolar& p, const std::string& source) {
  if (!is_half_polar(p)) {
    throw AerofoilError(source, p.reynolds_line, table_name(p) + ": only a 0..180 deg table can be mirrored");
  }
  const std::size_t n = p.alpha_deg.size();
  for (std::size_t i : {std::size_t{0}, n - 1}) {
    if (std::abs(p.cl[i]) > kSymmetryTol || std::abs(p.cm[i]) > kSymmetryTol) {
      throw AerofoilError(source, row_line_or(p, i),
                          table_name(p) + row_name(p, i) + ": a 0..180 deg table is mirrored as a symmetric section, "
                                                            "so C_L and C_M must be 0 at " +
                              fmt(p.alpha_deg[i]) + " deg; got C_L = " + fmt(p.cl[i]) + ", C_M = " + fmt(p.cm[i]));
    }
  }
  AerofoilPolar m = p;
  m.alpha_deg.clear(), m.cl.clear(), m.cd.clear(), m.cm.clear(), m.row_line.clear();
  const bool lines = !p.row_line.empty();
  for (std::size_t k = n - 1; k >= 1; --k) {  // -180 .. (just below 0)
    m.alpha_deg.push_back(-p.alpha_deg[k]);
    m.cl.push_back(-p.cl[k]);
    m.cd.push_back(p.cd[k]);
    m.cm.push_back(-p.cm[k]);
    if (lines) m.row_line.push_back(p.row_line[k]);
  }
  m.alpha_deg.front() = -180.0;
  for (std::size_t k = 0; k < n; ++k) {
    m.alpha_deg.push_back(p.alpha_deg[k]);
    m.cl.push_back(p.cl[k]);
    m.cd.push_back(p.cd[k]);
    m.cm.push_back(p.cm[k]);
    if (lines) m.row_line.push_back(p.row_line[k]);
  }
  m.alpha_deg.back() = 180.0;
  // -0 and +0 would repeat: the mirrored row of 0 deg is the 0 row itself (C_L = C_M = 0 there).
  return m;
}

AttachedFit find_attached_range(const AerofoilPolar& p, const AttachedFitOverrides& given) {
  // Written 1-based (index 0 unused) to follow AirfoilInfo's loops index for index.
  const std::size_t n = p.alpha_deg.size();
  std::vector<double> alpha(n + 1), cl(n + 1), cd(n + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    alpha[i] = p.alpha_deg[i - 1] * kDegToRad;
    cl[i] = p.cl[i - 1];
    cd[i] = p.cd[i - 1];
  }
  const double limit = 20.0 * kDegToRad;
  AttachedFit f;
  std::size_t i_cd_min = 0;
  double cd_lo = std::numeric_limits<double>::infinity(), cd_hi = -cd_lo, cl_hi = -cd_lo;
  for (std::size_t i = 1; i <= n; ++i) {
    if (std::abs(alpha[i]) > limit) continue;
    if (cd[i] < cd_lo) cd_lo = cd[i], i_cd_min = i;
    cd_hi = std::max(cd_hi, cd[i]);
    cl_hi = std::max(cl_hi, cl[i]);
  }
  if (i_cd_min == 0) {  // no angle within 20 deg (cannot happen for a validated table); nearest to zero
    i_cd_min = 1;
    for (std::size_t i = 2; i <= n; ++i)
      if (std::abs(alpha[i]) < std::abs(alpha[i_cd_min])) i_cd_min = i;
    cd_lo = cd_hi = cd[i_cd_min];
    cl_hi = cl[i_cd_min];
  }
  f.cd_min_index = i_cd_min - 1;
  f.cd0 = given.cd0 ? *given.cd0 : cd[i_cd_min];
  f.cn.resize(n);
  std::vector<double> cn(n + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    cn[i] = cl[i] * std::cos(alpha[i]) + (cd[i] - f.cd0) * std::sin(alpha[i]);
    f.cn[i - 1] = cn[i];
  }
  if (cd_hi == cd_lo || cl_hi < 0.01 || n < 3) {
    f.cylinder = true;
    f.alpha_lower = given.alpha_lower ? *given.alpha_lower : -5.0 * kDegToRad;
    f.alpha_upper = given.alpha_upper ? *given.alpha_upper : 5.0 * kDegToRad;
    return f;
  }
  const double alpha_at_cd_min = alpha[i_cd_min];
  const std::size_t m = n - 1;  // midpoint grid
  std::vector<double> mid(m), slope_raw(m);
  for (std::size_t r = 1; r <= m; ++r) {
    slope_raw[r - 1] = (cn[r + 1] - cn[r]) / (alpha[r + 1] - alpha[r]);
    mid[r - 1] = 0.5 * (alpha[r + 1] + alpha[r]);
  }
  const std::vector<double> smooth0 = kernel_smooth_triweight(mid, slope_raw, 2.0 * kDegToRad);
  auto mid_at = [&](std::size_t r) { return mid[r - 1]; };
  auto slope = [&](std::size_t r) { return smooth0[r - 1]; };
  const double slope_at_cd_min = interp_clamped(mid, smooth0, alpha_at_cd_min);

  // iHighLimit / iLowLimit (midpoint indices).
  std::size_t hi_mask = 0, lo_mask = 0;
  for (std::size_t r = 1; r <= m; ++r) {
    if (mid_at(r) < limit) hi_mask = r;  // sorted: the last below the limit has the largest value
    if (lo_mask == 0 && mid_at(r) > -limit) lo_mask = r;
  }
  long i_high_limit = std::min<long>(static_cast<long>(hi_mask) + 1, static_cast<long>(m));
  long i_low_limit = std::max<long>(static_cast<long>(lo_mask) - 1, 1);
  if (i_high_limit - i_low_limit < 3) i_high_limit = std::min<long>(i_low_limit + 2, static_cast<long>(m));
  if (i_high_limit - i_low_limit < 3) i_low_limit = std::max<long>(i_high_limit - 2, 1);

  const long icm = static_cast<long>(i_cd_min);
  constexpr double kThreshold = 0.90;
  long i_high2 = i_high_limit;
  if (given.alpha_upper) {
    f.alpha_upper = *given.alpha_upper;
  } else {
    long i_high = i_high_limit;
    if (i_high < icm) i_high = static_cast<long>(m);
    double max_slope = slope_at_cd_min;
    i_high2 = icm;
    for (long r = icm; r <= i_high && r <= static_cast<long>(m); ++r) {
      i_high2 = r;
      if (slope(r) > max_slope) {
        max_slope = slope(r);
      } else if (slope(r) < kThreshold * max_slope) {
        break;
      }
    }
    if (i_high2 == icm) {
      f.alpha_upper = alpha_at_cd_min;
    } else {
      i_high2 = std::min<long>(std::max<long>(1, i_high2 - 1), static_cast<long>(m));
      f.alpha_upper = mid_at(i_high2);
    }
  }
  if (given.alpha_lower) {
    f.alpha_lower = *given.alpha_lower;
  } else {
    double max_slope = slope_at_cd_min;
    long i_low = i_low_limit;
    long i_high = std::max<long>(1, std::min({i_high2, icm, static_cast<long>(m)}));
    if (i_high < i_low) i_low = 1;
    long i_low2 = i_high;
    for (long r = i_high; r >= i_low; --r) {
      i_low2 = r;
      if (slope(r) > max_slope) {
        max_slope = slope(r);
      } else if (slope(r) < kThreshold * max_slope) {
        break;
      }
    }
    if (i_low2 == icm) {
      f.alpha_lower = alpha_at_cd_min;
    } else {
      i_low2 = std::min<long>(std::max<long>(1, i_low2 + 1), static_cast<long>(m));
      f.alpha_lower = mid_at(i_low2);
    }
  }
  // Least-squares lines through the middle 60 % of the attached range (node indices, as AirfoilInfo).
  const double margin = 0.2 * (f.alpha_upper - f.alpha_lower);
  long i_low2 = i_low_limit;
  while (i_low2 < i_high_limit - 1 && alpha[i_low2] < f.alpha_lower + margin) ++i_low2;
  long i_hi2 = i_high_limit;
  while (i_hi2 > i_low2 + 1 && alpha[i_hi2] > f.alpha_upper - margin) --i_hi2;
  f.fit_first = static_cast<std::size_t>(i_low2) - 1;
  f.fit_last = static_cast<std::size_t>(i_hi2) - 1;
  std::vector<double> a0(alpha.begin() + 1, alpha.end());
  std::vector<double> cl0(cl.begin() + 1, cl.end());
  least_squares_line(a0, f.cn, f.fit_first, f.fit_last, f.cn_slope, f.cn_intercept);
  least_squares_line(a0, cl0, f.fit_first, f.fit_last, f.cl_slope, f.cl_intercept);
  f.alpha0 = equal_real(f.cn_slope, 0.0) ? 0.0 : -f.cn_intercept / f.cn_slope;
  f.low_limit = static_cast<std::size_t>(i_low_limit) - 1;
  f.high_limit = static_cast<std::size_t>(i_high_limit) - 1;
  return f;
}

PolarProperties polar_properties(const AerofoilPolar& p) {
  PolarProperties r;
  r.reynolds = p.reynolds;
  const AttachedFit f = find_attached_range(p);
  const std::size_t n = p.alpha_deg.size();
  r.lift_slope_per_rad = f.cylinder ? 0.0 : f.cl_slope;
  r.zero_lift_angle_deg =
      (f.cylinder || f.cl_slope == 0.0) ? 0.0 : -f.cl_intercept / f.cl_slope / kDegToRad;
  r.fit_alpha_min_deg = p.alpha_deg[f.fit_first];
  r.fit_alpha_max_deg = p.alpha_deg[f.fit_last];
  r.fit_points = f.cylinder ? 0 : static_cast<int>(f.fit_last - f.fit_first + 1);
  r.cd_min = p.cd[f.cd_min_index];
  r.alpha_cd_min_deg = p.alpha_deg[f.cd_min_index];
  std::size_t up = 0;
  while (up + 1 < n && p.alpha_deg[up] < r.zero_lift_angle_deg) ++up;
  while (up + 1 < n && p.cl[up + 1] > p.cl[up]) ++up;
  r.cl_max = p.cl[up];
  r.alpha_cl_max_deg = p.alpha_deg[up];
  std::size_t lo = n - 1;
  while (lo > 0 && p.alpha_deg[lo] > r.zero_lift_angle_deg) --lo;
  while (lo > 0 && p.cl[lo - 1] < p.cl[lo]) --lo;
  r.cl_min = p.cl[lo];
  r.alpha_cl_min_deg = p.alpha_deg[lo];
  r.ends_match = std::abs(p.cl.front() - p.cl.back()) <= 1e-9 && std::abs(p.cd.front() - p.cd.back()) <= 1e-9 &&
                 std::abs(p.cm.front() - p.cm.back()) <= 1e-9;
  return r;
}

double finite_span_lift_slope(double a0, double ar) { return a0 / (1.0 + a0 / (kPiLocal * ar)); }
double lifting_line_scale(double a0, double ar) { return 1.0 / (1.0 + a0 / (kPiLocal * ar)); }

template <typename T>
T wrap_angle(const T& a) {
  const double v = value(a);
  if (v >= -kPiLocal && v < kPiLocal) return a;
  const double k = std::floor((v + kPiLocal) / (2.0 * kPiLocal));
  return a - 2.0 * kPiLocal * k;
}

template <typename T>
T interpolate_clamped(const std::vector<double>& x, const std::vector<double>& y, const T& at, T* slope) {
  const std::size_t n = x.size();
  const double v = value(at);
  if (n == 1 || v <= x.front()) {
    if (slope) *slope = T(0.0);
    return T(y.front());
  }
  if (v >= x.back()) {
    if (slope) *slope = T(0.0);
    return T(y.back());
  }
  std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin()) - 1;
  i = std::min(i, n - 2);
  const double s = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
  if (slope) *slope = T(s);
  return y[i] + s * (at - x[i]);
}

namespace {
constexpr std::size_t kBins = 720;  // half-degree bins: the segment search starts at most a few rows away
constexpr double kBinWidth = 2.0 * kPiLocal / kBins;
constexpr double kBinsPerRad = kBins / (2.0 * kPiLocal);
}  // namespace

AerofoilLookup::AerofoilLookup(Aerofoil a) : a_(std::move(a)) {
  validate_aerofoil(a_);
  for (const AerofoilPolar& p : a_.polars) {
    std::vector<double> r(p.alpha_deg.size());
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = p.alpha_deg[i] * kDegToRad;
    r.front() = -kPiLocal;
    r.back() = kPiLocal;
    std::vector<std::uint32_t> b(kBins);
    std::size_t seg = 0;
    for (std::size_t k = 0; k < kBins; ++k) {
      const double left = -kPiLocal + k * kBinWidth;
      while (seg + 2 < r.size() && r[seg + 1] <= left) ++seg;
      b[k] = static_cast<std::uint32_t>(seg);
    }
    std::vector<Segment> g(r.size() - 1);
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      const double h = r[i + 1] - r[i];
      g[i] = {r[i], p.cl[i], p.cd[i], p.cm[i], (p.cl[i + 1] - p.cl[i]) / h, (p.cd[i + 1] - p.cd[i]) / h,
              (p.cm[i + 1] - p.cm[i]) / h};
    }
    segments_.push_back(std::move(g));
    alpha_rad_.push_back(std::move(r));
    bins_.push_back(std::move(b));
    log_re_.push_back(std::log(p.reynolds));
    props_.push_back(polar_properties(p));
  }
}

std::size_t AerofoilLookup::segment(std::size_t table, double v) const {
  // The segment [x_i, x_{i+1}) holding v (the last segment for v = pi), for v in [-pi, pi].
  const std::vector<double>& x = alpha_rad_[table];
  const double f = (v + kPiLocal) * kBinsPerRad;  // the guards below correct a bin edge's rounding
  std::size_t k = f <= 0.0 ? 0 : std::min(kBins - 1, static_cast<std::size_t>(f));
  std::size_t i = bins_[table][k];
  while (i + 2 < x.size() && x[i + 1] <= v) ++i;
  while (i > 0 && x[i] > v) --i;  // guards the rounding at a bin edge
  return i;
}

template <typename T>
ReynoldsBracket<T> AerofoilLookup::bracket(const T& reynolds) const {
  ReynoldsBracket<T> b;
  const std::size_t n = a_.polars.size();
  if (n == 1) return b;
  const double v = value(reynolds);
  if (!(v > a_.polars.front().reynolds)) {  // also NaN or <= 0
    b.clamped = v < a_.polars.front().reynolds || !(v == v) ? -1 : 0;
    return b;
  }
  if (v >= a_.polars.back().reynolds) {
    b.lower = b.upper = n - 1;
    b.clamped = v > a_.polars.back().reynolds ? 1 : 0;
    return b;
  }
  const double lv = std::log(v);
  std::size_t i = static_cast<std::size_t>(std::upper_bound(log_re_.begin(), log_re_.end(), lv) - log_re_.begin());
  i = std::clamp<std::size_t>(i, 1, n - 1);
  b.lower = i - 1;
  b.upper = i;
  using std::log;
  if constexpr (std::is_same_v<T, double>) {
    b.weight = (lv - log_re_[i - 1]) / (log_re_[i] - log_re_[i - 1]);  // the same log, taken once
  } else {
    b.weight = (log(reynolds) - log_re_[i - 1]) / (log_re_[i] - log_re_[i - 1]);
  }
  return b;
}

template <typename T>
TableCoefficients<T> AerofoilLookup::lookup_table(const T& alpha_rad, std::size_t table) const {
  const T a = wrap_angle(alpha_rad);
  const Segment& g = segments_[table][segment(table, value(a))];
  const T da = a - g.x;
  TableCoefficients<T> c;
  c.cl = g.cl + g.scl * da;
  c.cd = g.cd + g.scd * da;
  c.cm = g.cm + g.scm * da;
  c.dcl_dalpha = T(g.scl);
  c.dcd_dalpha = T(g.scd);
  c.dcm_dalpha = T(g.scm);
  return c;
}

template <typename T>
T AerofoilLookup::lookup_table_cl(const T& alpha_rad, std::size_t table) const {
  const T a = wrap_angle(alpha_rad);
  const Segment& g = segments_[table][segment(table, value(a))];
  return g.cl + g.scl * (a - g.x);
}

template <typename T>
TableCoefficients<T> AerofoilLookup::lookup(const T& alpha_rad, const ReynoldsBracket<T>& re) const {
  if (re.lower == re.upper) {
    TableCoefficients<T> c = lookup_table(alpha_rad, re.lower);
    c.reynolds_clamped = re.clamped;
    return c;
  }
  const TableCoefficients<T> lo = lookup_table(alpha_rad, re.lower);
  const TableCoefficients<T> hi = lookup_table(alpha_rad, re.upper);
  const T w = re.weight, u = 1.0 - re.weight;
  TableCoefficients<T> c;
  c.cl = u * lo.cl + w * hi.cl;
  c.cd = u * lo.cd + w * hi.cd;
  c.cm = u * lo.cm + w * hi.cm;
  c.dcl_dalpha = u * lo.dcl_dalpha + w * hi.dcl_dalpha;
  c.dcd_dalpha = u * lo.dcd_dalpha + w * hi.dcd_dalpha;
  c.dcm_dalpha = u * lo.dcm_dalpha + w * hi.dcm_dalpha;
  c.reynolds_clamped = re.clamped;
  return c;
}

template <typename T>
TableCoefficients<T> AerofoilLookup::lookup(const T& alpha_rad, const T& reynolds) const {
  return lookup(alpha_rad, bracket(reynolds));
}

#define CYCLO_INSTANTIATE_AEROFOIL(T)                                                                   \
  template T wrap_angle<T>(const T&);                                                                  \
  template T interpolate_clamped<T>(const std::vector<double>&, const std::vector<double>&, const T&, T*); \
  template ReynoldsBracket<T> AerofoilLookup::bracket<T>(const T&) const;                              \
  template TableCoefficients<T> AerofoilLookup::lookup_table<T>(const T&, std::size_t) const;        \
  template T AerofoilLookup::lookup_table_cl<T>(const T&, std::size_t) const;                        \
  template TableCoefficients<T> AerofoilLookup::lookup<T>(const T&, const ReynoldsBracket<T>&) const; \
  template TableCoefficients<T> AerofoilLookup::lookup<T>(const T&, const T&) const;
CYCLO_INSTANTIATE_AEROFOIL(double)
CYCLO_INSTANTIATE_AEROFOIL(Jet<2>)
CYCLO_INSTANTIATE_AEROFOIL(Jet<4>)
CYCLO_INSTANTIATE_AEROFOIL(Jet<8>)
CYCLO_INSTANTIATE_AEROFOIL(Jet<16>)
CYCLO_INSTANTIATE_AEROFOIL(Jet<34>)
#undef CYCLO_INSTANTIATE_AEROFOIL

}  // namespace cyclo::rotor
