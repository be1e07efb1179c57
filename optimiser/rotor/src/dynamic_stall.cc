#include "cyclo/rotor/dynamic_stall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace cyclo::rotor {

namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kD2R = kPi / 180.0;
constexpr double kMinSpeed = 0.01;  // m/s: OpenFAST's UA_u_min

template <typename T>
T clip01(const T& v) {
  if (value(v) < 0.0) return T(0.0);
  if (value(v) > 1.0) return T(1.0);
  return v;
}

// a shifted by a multiple of 2 pi to within pi of ref (OpenFAST's AddOrSub2Pi(ref, a)).
template <typename T, typename R>
T wrap_near(const T& a, const R& ref) {
  T r = a;
  const double rv = value(ref);
  while (value(r) - rv > kPi) r -= kTwoPi;
  while (value(r) - rv < -kPi) r += kTwoPi;
  return r;
}

// An angle step taken the short way round (indicial.cc's atan2 wrap).
template <typename T>
T short_step(const T& d) {
  if (value(d) > kPi) return d - kTwoPi;
  if (value(d) < -kPi) return d + kTwoPi;
  return d;
}

// 0 below lo, 1 above hi, a half cosine between (OpenFAST's BlendCosine).
template <typename T>
T blend_cosine(const T& x, const T& lo, const T& hi) {
  using std::cos;
  if (value(x) <= value(lo)) return T(0.0);
  if (value(x) >= value(hi)) return T(1.0);
  return 0.5 * (1.0 - cos(kPi * (x - lo) / (hi - lo)));
}

template <typename T>
T abs_t(const T& v) {
  return value(v) < 0.0 ? -v : v;
}

template <typename T>
DynamicStallInput<T> midpoint(const DynamicStallInput<T>& a, const DynamicStallInput<T>& b, double s) {
  DynamicStallInput<T> m;
  m.alpha_34_rad = a.alpha_34_rad + s * short_step(b.alpha_34_rad - a.alpha_34_rad);
  m.alpha_ac_rad = a.alpha_ac_rad + s * short_step(b.alpha_ac_rad - a.alpha_ac_rad);
  m.speed_m_s = a.speed_m_s + s * (b.speed_m_s - a.speed_m_s);
  m.pitch_rate_rad_s = a.pitch_rate_rad_s + s * (b.pitch_rate_rad_s - a.pitch_rate_rad_s);
  m.reynolds = a.reynolds + s * (b.reynolds - a.reynolds);
  return m;
}

bool equal_real(double a, double b) {
  const double tol = 100.0 * std::numeric_limits<double>::epsilon() / 2.0;
  return std::abs(a - b) <= std::max(std::abs(a + b), 1.0) * tol;
}

// Slope of the piecewise-linear fully attached C_n at alpha_E (the vortex model's cRate).
template <typename T>
T c_rate(const T& a_e, const UaParametersAt<T>& p) {
  const double a = value(a_e);
  if (a < value(p.alpha_break_lower) || a > value(p.alpha_break_upper))
    return (p.cn_break_upper - p.cn_break_lower) / (p.alpha_break_upper - kTwoPi - p.alpha_break_lower);
  if (a < value(p.alpha_lower)) return (p.cn_break_lower - p.c_alpha_lower) / (p.alpha_break_lower - p.alpha_lower);
  if (a < value(p.alpha_upper)) return (p.c_alpha_lower - p.c_alpha_upper) / (p.alpha_lower - p.alpha_upper);
  return (p.c_alpha_upper - p.cn_break_upper) / (p.alpha_upper - p.alpha_break_upper);
}

}  // namespace

const char* to_string(DynamicStallIntegrator i) { return i == DynamicStallIntegrator::indicial ? "indicial" : "abm4"; }

DynamicStallOptions DynamicStallOptions::openfast(DynamicStallFormulation f) {
  DynamicStallOptions o;
  o.formulation = f;
  o.construction = SeparationConstruction::openfast;
  o.integrator = DynamicStallIntegrator::abm4;
  o.wagner = kUnsteadyAeroWagner;
  o.openfast_tu_limits = true;
  return o;
}

Validation DynamicStallOptions::validate() const {
  auto bad = [](std::vector<std::string> path, std::string expected, double v, std::string message) -> Validation {
    return FieldIssue{std::move(path), std::move(expected), quote(v), std::move(message), Violation::kOutOfRange};
  };
  for (auto [name, v] : {std::pair{"T_f0", T_f0}, {"T_p", T_p}, {"T_V0", T_V0}, {"T_VL", T_VL}}) {
    if (!std::isfinite(v) || v <= 0.0)
      return bad({name}, "a number > 0 (semichords)", v, std::string(name) + " must be > 0 semichords; got " + std::to_string(v));
  }
  for (auto [name, v] : {std::pair{"b1", wagner.b1}, {"b2", wagner.b2}}) {
    if (!std::isfinite(v) || v <= 0.0) return bad({"wagner", name}, "a number > 0", v, "Wagner exponents b1, b2 must be > 0");
  }
  for (auto [name, v] : {std::pair{"A1", wagner.A1}, {"A2", wagner.A2}}) {
    if (!std::isfinite(v)) return bad({"wagner", name}, "a finite number", v, "Wagner coefficients A1, A2 must be finite");
  }
  if (!std::isfinite(max_tu_omega) || max_tu_omega <= 0.0)
    return bad({"max_tu_omega"}, "a number > 0", max_tu_omega, "max_tu_omega must be > 0");
  return std::nullopt;
}

bool DynamicStallOptions::is_valid(std::string* why) const {
  const Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

DynamicStallModel::DynamicStallModel(const Aerofoil& aerofoil, double chord_m, const DynamicStallOptions& options)
    : opt_(options), tables_(aerofoil, options.formulation, options.construction), chord_(chord_m) {
  std::string why;
  if (!opt_.is_valid(&why)) throw std::invalid_argument("dynamic stall options: " + why);
  if (!std::isfinite(chord_m) || chord_m <= 0.0)
    throw std::invalid_argument("chord must be > 0 m; got " + std::to_string(chord_m));
}

template <typename T>
T DynamicStallModel::tu_of(const T& speed) const {
  T u = value(speed) < kMinSpeed ? T(kMinSpeed) : speed;
  T tu = chord_ / (2.0 * u);
  if (opt_.openfast_tu_limits) {
    if (value(tu) > 50.0) tu = 50.0;
    if (value(tu) < 0.001) tu = 0.001;
  }
  return tu;
}

template <typename T>
T DynamicStallModel::ua_weight(const DynamicStallInput<T>& u, const UaParametersAt<T>& p) const {
  if (!opt_.ua_cutout) return T(1.0);
  const T a = abs_t(wrap_angle(u.alpha_ac_rad));
  const T blend = abs_t(p.ua_cutout) - abs_t(p.ua_cutout_delta);
  const T lo = value(blend) > 0.0 ? blend : T(0.0);
  const T w1 = 1.0 - blend_cosine(a, lo, abs_t(p.ua_cutout));
  const T w2 = blend_cosine(abs_t(u.speed_m_s), T(kMinSpeed), T(1.0));
  return w1 * w2;
}

template <typename T>
PreparedInput<T> DynamicStallModel::prepare(const DynamicStallInput<T>& u) const {
  return prepare(u, tables_.parameters(u.reynolds));
}

template <typename T>
PreparedInput<T> DynamicStallModel::prepare(const DynamicStallInput<T>& u, const UaParametersAt<T>& p) const {
  PreparedInput<T> q;
  q.u = u;
  q.p = p;
  q.tu = tu_of(u.speed_m_s);
  // Effective speed: the input itself unless a limit applies, so ds equals indicial.cc's exactly.
  q.veff = (!opt_.openfast_tu_limits && value(u.speed_m_s) >= kMinSpeed) ? u.speed_m_s : chord_ / (2.0 * q.tu);
  q.tw = q.tu * u.pitch_rate_rad_s;
  if (value(q.tw) > opt_.max_tu_omega) q.tw = opt_.max_tu_omega;
  if (value(q.tw) < -opt_.max_tu_omega) q.tw = -opt_.max_tu_omega;
  q.weight = ua_weight(u, q.p);
  return q;
}

template <typename T>
T DynamicStallModel::alpha_f(const std::array<T, 5>& x, const T& a34, const T& a_e, const UaParametersAt<T>& p) const {
  switch (opt_.formulation) {
    case DynamicStallFormulation::oye: return a34;
    case DynamicStallFormulation::hgm: return x[2] / p.c_lalpha + p.alpha0;
    case DynamicStallFormulation::hgm_vortex: break;
  }
  const T ae = wrap_angle(a_e);
  const double v = value(ae);
  if (v < value(p.alpha_break_lower) || v > value(p.alpha_break_upper)) {
    // The reverse-flow line through (C_n,break,upper, alpha_break_upper), (C_n,break,lower, alpha_break_lower + 2 pi).
    const T af = p.alpha_break_upper + (x[2] - p.cn_break_upper) * ((p.alpha_break_lower + kTwoPi) - p.alpha_break_upper) /
                                           (p.cn_break_lower - p.cn_break_upper);
    return v < value(p.alpha_break_lower) ? af - kTwoPi : af;
  }
  const T cx[4] = {p.cn_break_lower, p.c_alpha_lower, p.c_alpha_upper, p.cn_break_upper};
  const T ax[4] = {p.alpha_break_lower, p.alpha_lower, p.alpha_upper, p.alpha_break_upper};
  int i = 0;
  while (i < 2 && !(value(x[2]) < value(cx[i + 1]))) ++i;
  return ax[i] + (ax[i + 1] - ax[i]) * (x[2] - cx[i]) / (cx[i + 1] - cx[i]);
}

template <typename T>
DynamicStallState<T> DynamicStallModel::steady_state(const PreparedInput<T>& q, double time_s) const {
  const WagnerCoefficients& w = opt_.wagner;
  DynamicStallState<T> s;
  s.time_s = time_s;
  for (auto& v : s.x) v = 0.0;
  const T a34 = wrap_angle(q.u.alpha_34_rad);
  if (opt_.formulation != DynamicStallFormulation::oye) {
    s.x[0] = w.A1 * a34;
    s.x[1] = w.A2 * a34;
  }
  const SeparationSample<T> at = tables_.at(a34, q.p);
  switch (opt_.formulation) {
    case DynamicStallFormulation::hgm: s.x[2] = q.p.c_lalpha * (a34 - q.p.alpha0); break;
    case DynamicStallFormulation::oye: s.x[2] = at.coefficients.cl; break;
    case DynamicStallFormulation::hgm_vortex: s.x[2] = at.c_fa; break;
  }
  s.x[3] = opt_.hold_attached ? T(1.0) : at.f_st;
  s.x[4] = 0.0;
  return s;
}

template <typename T>
DynamicStallState<T> DynamicStallModel::steady_state(const DynamicStallInput<T>& u, double time_s) const {
  return steady_state(prepare(u), time_s);
}

template <typename T>
std::array<T, 5> DynamicStallModel::derivative(const std::array<T, 5>& x, const PreparedInput<T>& q,
                                               bool vortex_on) const {
  using std::sqrt;
  const WagnerCoefficients& w = opt_.wagner;
  const auto form = opt_.formulation;
  const UaParametersAt<T>& p = q.p;
  const T& tu = q.tu;
  const T a34 = wrap_near(q.u.alpha_34_rad, x[0] + x[1]);
  const T a_e = form == DynamicStallFormulation::oye ? a34 : a34 * (1.0 - w.A1 - w.A2) + x[0] + x[1];
  const T tf = opt_.T_f0 * tu, tp = opt_.T_p * tu;
  const T f_f = opt_.hold_attached ? T(1.0) : tables_.f_st_at(alpha_f(x, a34, a_e, p), p);
  const T x4 = opt_.hold_attached ? T(1.0) : clip01(x[3]);
  std::array<T, 5> d;
  for (auto& v : d) v = 0.0;
  if (form != DynamicStallFormulation::oye) {
    const T a = wrap_near(a34, x[0]);
    d[0] = -(w.b1 / tu) * x[0] + w.b1 * w.A1 / tu * a;
    d[1] = -(w.b2 / tu) * x[1] + w.b2 * w.A2 / tu * a;
  }
  if (!opt_.hold_attached) d[3] = (f_f - x4) / tf;
  if (form == DynamicStallFormulation::hgm) {
    const T ae = wrap_near(a_e, p.alpha0);
    const T clp = p.c_lalpha * (ae - p.alpha0) + kPi * q.tw;
    d[2] = (clp - x[2]) / tp;
  } else if (form == DynamicStallFormulation::hgm_vortex) {
    const SeparationSample<T> se = tables_.at(a_e, p);
    const T cnp = se.c_fa + kPi * q.tw;
    d[2] = (cnp - x[2]) / tp;
    T cv_dot = 0.0;
    if (vortex_on) {
      const T rate = c_rate(wrap_angle(a_e), p);
      const T cnc_dot = rate * q.u.pitch_rate_rad_s * (1.0 - w.A1 - w.A2) + d[0] + d[1];
      const T ops = 1.0 + sqrt(x4);
      const T x4f = value(x4) < 1e-4 ? T(1e-4) : x4;
      cv_dot = cnc_dot * (1.0 - 0.25 * ops * ops) - se.c_fa * 0.25 * ops / sqrt(x4f) * d[3];
    }
    d[4] = cv_dot - x[4] / (opt_.T_V0 * tu);
  }
  return d;
}

template <typename T>
void DynamicStallModel::after_step(DynamicStallState<T>& s, const PreparedInput<T>& q, double t_switch) const {
  if (opt_.formulation == DynamicStallFormulation::oye) s.x[0] = s.x[1] = 0.0;
  s.x[3] = opt_.hold_attached ? T(1.0) : clip01(s.x[3]);
  const T& weight = q.weight;
  if (value(weight) < 1.0) {
    const DynamicStallState<T> st = steady_state(q, s.time_s);
    for (std::size_t i = 0; i < 5; ++i) s.x[i] = weight * s.x[i] + (1.0 - weight) * st.x[i];
    s.targets_valid = false;
  }
  if (opt_.formulation != DynamicStallFormulation::hgm_vortex) return;
  const double tu = value(q.tu);
  const double omega = value(q.u.pitch_rate_rad_s);
  const double x3 = value(s.x[2]);
  if (s.vortex_on) {
    if (t_switch - s.vortex_begin_s > opt_.T_VL * tu || omega * s.sign_of_omega < 0.0) s.vortex_on = false;
  } else if (equal_real(value(weight), 1.0)) {
    const double cn1 = value(q.p.cn1), cn2 = value(q.p.cn2);
    if (s.below_threshold && (x3 > cn1 || x3 < cn2)) {
      s.below_threshold = false;
      s.vortex_on = true;
      s.vortex_begin_s = t_switch;
      s.positive_pressure = x3 > cn1;
      s.sign_of_omega = omega < 0.0 ? -1.0 : 1.0;
    } else if (!s.below_threshold) {
      s.below_threshold = s.positive_pressure ? x3 < cn1 : x3 > cn2;
    }
  }
}

namespace {

template <typename T>
std::array<double, 5> input_key(const DynamicStallInput<T>& u) {
  return {value(u.alpha_34_rad), value(u.speed_m_s), value(u.pitch_rate_rad_s), value(u.alpha_ac_rad),
          value(u.reynolds)};
}

}  // namespace

template <typename T>
void DynamicStallModel::advance(DynamicStallState<T>& s, const PreparedInput<T>& q0, const PreparedInput<T>& q1,
                                double dt) const {
  using std::exp;
  using std::sqrt;
  const double t0 = s.time_s;
  if (opt_.integrator == DynamicStallIntegrator::abm4) {
    const int n = s.steps + 1;
    s.xdot[3] = s.xdot[2];
    s.xdot[2] = s.xdot[1];
    s.xdot[1] = s.xdot[0];
    s.xdot[0] = derivative(s.x, q0, s.vortex_on);
    const auto& f0 = s.xdot[0];
    std::array<T, 5> xn;
    if (n <= 2) {
      const PreparedInput<T> qh = prepare(midpoint(q0.u, q1.u, 0.5));
      std::array<T, 5> xt;
      for (std::size_t i = 0; i < 5; ++i) xt[i] = s.x[i] + 0.5 * dt * f0[i];
      const auto k2 = derivative(xt, qh, s.vortex_on);
      for (std::size_t i = 0; i < 5; ++i) xt[i] = s.x[i] + 0.5 * dt * k2[i];
      const auto k3 = derivative(xt, qh, s.vortex_on);
      for (std::size_t i = 0; i < 5; ++i) xt[i] = s.x[i] + dt * k3[i];
      const auto k4 = derivative(xt, q1, s.vortex_on);
      for (std::size_t i = 0; i < 5; ++i)
        xn[i] = s.x[i] + (dt * f0[i] + 2.0 * dt * k2[i] + 2.0 * dt * k3[i] + dt * k4[i]) / 6.0;
    } else {
      const auto& f1 = s.xdot[1];
      const auto& f2 = s.xdot[2];
      const auto& f3 = s.xdot[3];
      std::array<T, 5> xp;
      for (std::size_t i = 0; i < 5; ++i)
        xp[i] = s.x[i] + dt / 24.0 * (55.0 * f0[i] - 59.0 * f1[i] + 37.0 * f2[i] - 9.0 * f3[i]);
      const auto fp = derivative(xp, q1, s.vortex_on);
      for (std::size_t i = 0; i < 5; ++i)
        xn[i] = s.x[i] + dt / 24.0 * (9.0 * fp[i] + 19.0 * f0[i] - 5.0 * f1[i] + 1.0 * f2[i]);
    }
    s.x = xn;
    s.steps = n;
    s.time_s = t0 + dt;
    after_step(s, q0, t0);
    return;
  }

  // Indicial: exponential recursions (MODEL 4.2's discretisation) for every lag state.
  const WagnerCoefficients& w = opt_.wagner;
  const auto form = opt_.formulation;
  const UaParametersAt<T>& p0 = q0.p;
  const UaParametersAt<T>& p1 = q1.p;
  const T ds = (q0.veff + q1.veff) * dt / chord_;
  const std::array<T, 5> x0 = s.x;
  std::array<T, 5> xn = x0;
  T a0, a1, ae0, ae1;
  if (form != DynamicStallFormulation::oye) {
    a0 = wrap_near(q0.u.alpha_34_rad, x0[0] + x0[1]);
    const T da = short_step(q1.u.alpha_34_rad - a0);
    a1 = a0 + da;
    const T X0 = w.A1 * a0 - x0[0], Y0 = w.A2 * a0 - x0[1];
    const T h1 = exp(-0.5 * w.b1 * ds), h2 = exp(-0.5 * w.b2 * ds);
    const T X1 = X0 * (h1 * h1) + w.A1 * da * h1;
    const T Y1 = Y0 * (h2 * h2) + w.A2 * da * h2;
    xn[0] = w.A1 * a1 - X1;
    xn[1] = w.A2 * a1 - Y1;
    ae0 = a0 * (1.0 - w.A1 - w.A2) + x0[0] + x0[1];
    ae1 = a1 * (1.0 - w.A1 - w.A2) + xn[0] + xn[1];
  } else {
    a0 = wrap_angle(q0.u.alpha_34_rad);
    a1 = a0 + short_step(q1.u.alpha_34_rad - a0);
    ae0 = a0, ae1 = a1;
  }
  // Targets at the step's start: those the previous step ended with when it ended on these inputs.
  const bool reuse = s.targets_valid && s.targets_input == input_key(q0.u);
  auto lag = [&](const T& x, const T& c0, const T& c1, double tc) {
    const T g = exp(-0.5 * ds / tc);
    const T d = (c0 - x) * (g * g) + (c1 - c0) * g;
    return c1 - d;
  };
  T cp0 = 0.0, cp1 = 0.0, fa0 = 0.0, fa1 = 0.0;
  if (form == DynamicStallFormulation::hgm) {
    cp0 = reuse ? s.targets[0] : p0.c_lalpha * (wrap_near(ae0, p0.alpha0) - p0.alpha0) + kPi * q0.tw;
    cp1 = p1.c_lalpha * (wrap_near(ae1, p1.alpha0) - p1.alpha0) + kPi * q1.tw;
    xn[2] = lag(x0[2], cp0, cp1, opt_.T_p);
  } else if (form == DynamicStallFormulation::hgm_vortex) {
    fa0 = reuse ? s.targets[2] : tables_.at(ae0, p0).c_fa;
    fa1 = tables_.at(ae1, p1).c_fa;
    cp0 = fa0 + kPi * q0.tw;
    cp1 = fa1 + kPi * q1.tw;
    xn[2] = lag(x0[2], cp0, cp1, opt_.T_p);
  }
  const T x4c0 = opt_.hold_attached ? T(1.0) : clip01(x0[3]);
  T f1 = 1.0;
  if (opt_.hold_attached) {
    xn[3] = 1.0;
  } else {
    const T f0 = reuse ? s.targets[1] : tables_.f_st_at(alpha_f(x0, a0, ae0, p0), p0);
    f1 = tables_.f_st_at(alpha_f(xn, a1, ae1, p1), p1);
    xn[3] = clip01(lag(x4c0, f0, f1, opt_.T_f0));
  }
  if (form == DynamicStallFormulation::hgm_vortex) {
    T dcv = 0.0;
    if (s.vortex_on) {
      const T x4m = clip01(0.5 * (x4c0 + xn[3]));
      const T rate = c_rate(wrap_angle(0.5 * (ae0 + ae1)), p1);
      const T omega_m = 0.5 * (q0.u.pitch_rate_rad_s + q1.u.pitch_rate_rad_s);
      const T dcnc = rate * omega_m * (1.0 - w.A1 - w.A2) * dt + (xn[0] - x0[0]) + (xn[1] - x0[1]);
      const T ops = 1.0 + sqrt(x4m);
      const T x4f = value(x4m) < 1e-4 ? T(1e-4) : x4m;
      dcv = dcnc * (1.0 - 0.25 * ops * ops) - 0.5 * (fa0 + fa1) * 0.25 * ops / sqrt(x4f) * (xn[3] - x4c0);
    }
    const T g5 = exp(-0.5 * ds / opt_.T_V0);
    xn[4] = x0[4] * (g5 * g5) + dcv * g5;
  }
  s.x = xn;
  s.steps += 1;
  s.time_s = t0 + dt;
  s.targets = {cp1, f1, fa1};
  s.targets_input = input_key(q1.u);
  s.targets_valid = true;
  after_step(s, q1, s.time_s);  // clears targets_valid if a cutout blend moves the state
}

template <typename T>
void DynamicStallModel::advance(DynamicStallState<T>& s, const DynamicStallInput<T>& u0, const DynamicStallInput<T>& u1,
                                double dt) const {
  advance(s, prepare(u0), prepare(u1), dt);
}

template <typename T>
DynamicStallOutput<T> DynamicStallModel::output(const DynamicStallState<T>& s, const PreparedInput<T>& q) const {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const WagnerCoefficients& w = opt_.wagner;
  const auto form = opt_.formulation;
  const DynamicStallInput<T>& u = q.u;
  const UaParametersAt<T>& p = q.p;
  const T& tu = q.tu;
  const T& tw = q.tw;
  const auto& x = s.x;
  const T a34 = wrap_near(u.alpha_34_rad, x[0] + x[1]);
  const T a_e = form == DynamicStallFormulation::oye ? a34 : a34 * (1.0 - w.A1 - w.A2) + x[0] + x[1];
  const T alpha = wrap_angle(u.alpha_ac_rad);
  const SeparationSample<T> se = tables_.at(a_e, p);
  const T x4 = opt_.hold_attached ? T(1.0) : clip01(x[3]);
  const T fs_e = opt_.hold_attached ? T(1.0) : se.f_st;
  DynamicStallOutput<T> y;
  y.alpha_e_rad = a_e;
  y.f = x4;
  y.f_st_alpha_e = fs_e;
  y.c_fs_alpha_e = se.c_fs;
  y.c_fa_alpha_e = se.c_fa;
  y.tu_s = tu;
  {
    const T uu = value(u.speed_m_s) < kMinSpeed ? T(kMinSpeed) : u.speed_m_s;
    y.reduced_frequency = abs_t(u.pitch_rate_rad_s) * chord_ / (2.0 * uu);
  }
  y.states = x;
  y.vortex_on = s.vortex_on;
  y.reynolds_clamped = p.re.clamped;
  const T cd_e = se.coefficients.cd, cm_e = se.coefficients.cm;
  const T dcd = 0.5 * (sqrt(fs_e) - sqrt(x4)) - 0.25 * (fs_e - x4);
  if (form == DynamicStallFormulation::hgm || form == DynamicStallFormulation::oye) {
    const T cl_fa = (wrap_near(a_e, p.alpha0) - p.alpha0) * p.c_lalpha;
    y.c_fa_alpha_e = cl_fa;
    y.circulatory = x4 * cl_fa;
    y.separated = (1.0 - x4) * se.c_fs;
    const T cl_circ = y.circulatory + y.separated;
    if (form == DynamicStallFormulation::hgm) {
      y.apparent_mass = kPi * tw;
      y.cl = cl_circ + y.apparent_mass;
      const T ae = wrap_near(a_e, alpha);
      y.cd = opt_.unsteady_drag ? cd_e + (a34 - ae) * cl_circ + (cd_e - p.cd0) * dcd + cl_circ * tw : cd_e;
      y.cm = cm_e - 0.5 * kPi * tw;
    } else {
      y.cl = cl_circ;
      y.cd = cd_e;
      y.cm = cm_e;
    }
    y.cn = y.cl * cos(alpha) + y.cd * sin(alpha);
    y.cc = y.cl * sin(alpha) - y.cd * cos(alpha);
  } else {
    y.circulatory = x4 * se.c_fa;
    y.separated = (1.0 - x4) * se.c_fs;
    y.vortex = x[4];
    y.apparent_mass = kPi * tw;
    const T cn_circ = y.circulatory + y.separated + y.vortex;
    y.cn = cn_circ + y.apparent_mass;
    y.cc = se.coefficients.cl * sin(a_e) - cd_e * cos(a_e);
    y.cl = y.cn * cos(alpha) + y.cc * sin(alpha);
    const T tau_ratio = (s.time_s - s.vortex_begin_s) / tu / opt_.T_VL;
    const T ratio = value(tau_ratio) > 1.5 ? T(1.5) : tau_ratio;
    const T ae = wrap_near(a_e, alpha);
    y.cd = opt_.unsteady_drag ? cd_e + (alpha - ae) * y.cn + (cd_e - p.cd0) * dcd : cd_e;
    y.cm = cm_e - 0.25 * (1.0 - cos(kPi * ratio)) * x[4];
  }
  y.ua_weight = q.weight;
  if (value(y.ua_weight) < 1.0) {
    const SeparationSample<T> st = tables_.at(alpha, p);
    const T wgt = y.ua_weight, r = 1.0 - y.ua_weight;
    const T cn_st = st.coefficients.cl * cos(alpha) + (st.coefficients.cd - p.cd0) * sin(alpha);
    const T cc_st = st.coefficients.cl * sin(alpha) - (st.coefficients.cd - p.cd0) * cos(alpha);
    y.cn = y.cn * wgt + r * cn_st;
    y.cc = y.cc * wgt + r * cc_st;
    y.cm = y.cm * wgt + r * st.coefficients.cm;
    y.cl = y.cl * wgt + r * st.coefficients.cl;
    y.cd = y.cd * wgt + r * st.coefficients.cd;
  }
  return y;
}

template <typename T>
DynamicStallOutput<T> DynamicStallModel::output(const DynamicStallState<T>& s, const DynamicStallInput<T>& u) const {
  return output(s, prepare(u));
}

template <typename T>
bool DynamicStallModel::periodic_states(std::span<const PreparedInput<T>> q, std::span<const double> dt,
                                        std::vector<std::array<T, 5>>* states) const {
  using std::exp;
  const std::size_t n = q.size();
  const WagnerCoefficients& w = opt_.wagner;
  const auto form = opt_.formulation;
  const DynamicStallState<T> s0 = steady_state(q[0], 0.0);
  states->assign(n, s0.x);
  if (n < 2 || dt.size() != n) return false;
  bool exact = form != DynamicStallFormulation::hgm_vortex && opt_.integrator == DynamicStallIntegrator::indicial;
  for (std::size_t j = 0; j < n && exact; ++j) exact = value(q[j].weight) == 1.0;
  std::vector<T> ds(n), a(n), ae(n), x1(n), x2(n), x3(n);
  for (std::size_t j = 0; j < n; ++j) ds[j] = (q[j].veff + q[(j + 1) % n].veff) * dt[j] / chord_;
  // A periodic linear recursion D_{j+1} = D_j g_j^2 + (c_{j+1} - c_j) g_j: march from D_0 = 0, then add the
  // homogeneous part that closes the cycle, D_0 = D_N / (1 - prod g^2). Returns D_j for j = 0 .. n-1.
  auto periodic_deficiency = [&](const std::vector<T>& c, const std::vector<T>& g) {
    std::vector<T> d(n), prod(n);
    T dj = 0.0, pj = 1.0;
    for (std::size_t j = 0; j < n; ++j) {
      d[j] = dj;
      prod[j] = pj;
      dj = dj * (g[j] * g[j]) + (c[(j + 1) % n] - c[j]) * g[j];
      pj *= g[j] * g[j];
    }
    const T d0 = dj / (1.0 - pj);
    for (std::size_t j = 0; j < n; ++j) d[j] = d[j] + d0 * prod[j];
    return d;
  };
  // Shed wake: the continuous angle history and the deficiencies X, Y (MODEL 4.2).
  a[0] = wrap_angle(q[0].u.alpha_34_rad);
  for (std::size_t j = 1; j < n; ++j) a[j] = a[j - 1] + short_step(q[j].u.alpha_34_rad - a[j - 1]);
  if (form != DynamicStallFormulation::oye) {
    std::vector<T> g1(n), g2(n);
    for (std::size_t j = 0; j < n; ++j) {
      g1[j] = exp(-0.5 * w.b1 * ds[j]);
      g2[j] = exp(-0.5 * w.b2 * ds[j]);
    }
    // Targets A1 alpha, A2 alpha on the continuous angle history. The recursion's closing step (sample n-1
    // back to 0) is then A (a_0 - a_{n-1}); if the history turns through 2 pi over the revolution that is not
    // the step the march takes, and x1, x2 start from their steady values instead.
    std::vector<T> c1(n), c2(n);
    for (std::size_t j = 0; j < n; ++j) c1[j] = w.A1 * a[j], c2[j] = w.A2 * a[j];
    std::vector<T> X = periodic_deficiency(c1, g1), Y = periodic_deficiency(c2, g2);
    const T closing = short_step(q[0].u.alpha_34_rad - a[n - 1]);
    if (std::abs(value(a[n - 1] + closing - a[0])) > 1e-12) {
      for (std::size_t j = 0; j < n; ++j) X[j] = Y[j] = 0.0;
      exact = false;
    }
    for (std::size_t j = 0; j < n; ++j) {
      x1[j] = w.A1 * a[j] - X[j];
      x2[j] = w.A2 * a[j] - Y[j];
      ae[j] = a[j] * (1.0 - w.A1 - w.A2) + x1[j] + x2[j];
    }
  } else {
    for (std::size_t j = 0; j < n; ++j) x1[j] = x2[j] = 0.0, ae[j] = a[j];
  }
  // x3 from its targets along alpha_E.
  if (form == DynamicStallFormulation::oye) {
    for (std::size_t j = 0; j < n; ++j) x3[j] = s0.x[2];
  } else {
    std::vector<T> c(n), g(n);
    for (std::size_t j = 0; j < n; ++j) {
      const UaParametersAt<T>& p = q[j].p;
      c[j] = form == DynamicStallFormulation::hgm ? p.c_lalpha * (wrap_near(ae[j], p.alpha0) - p.alpha0) + kPi * q[j].tw
                                                  : tables_.at(ae[j], p).c_fa + kPi * q[j].tw;
      g[j] = exp(-0.5 * ds[j] / opt_.T_p);
    }
    const std::vector<T> d = periodic_deficiency(c, g);
    for (std::size_t j = 0; j < n; ++j) x3[j] = c[j] - d[j];
  }
  std::vector<T> x4(n, T(1.0));
  if (!opt_.hold_attached) {
    std::vector<T> c(n), g(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::array<T, 5> xj{x1[j], x2[j], x3[j], T(0.0), T(0.0)};
      c[j] = tables_.f_st_at(alpha_f(xj, a[j], ae[j], q[j].p), q[j].p);
      g[j] = exp(-0.5 * ds[j] / opt_.T_f0);
    }
    const std::vector<T> d = periodic_deficiency(c, g);
    for (std::size_t j = 0; j < n; ++j) x4[j] = clip01(c[j] - d[j]);
  }
  for (std::size_t j = 0; j < n; ++j) (*states)[j] = {x1[j], x2[j], x3[j], x4[j], T(0.0)};
  return exact;
}

template <typename T>
DynamicStallState<T> DynamicStallModel::periodic_start(std::span<const PreparedInput<T>> q,
                                                       std::span<const double> dt) const {
  DynamicStallState<T> s = steady_state(q[0], 0.0);
  if (q.size() < 2 || dt.size() != q.size()) return s;
  std::vector<std::array<T, 5>> states;
  periodic_states<T>(q, dt, &states);
  s.x = states[0];
  s.targets_valid = false;
  return s;
}

// --- Driver ---

namespace {

void check_series(const AerofoilTimeSeries& s) {
  const std::size_t n = s.time_s.size();
  if (n == 0) throw std::invalid_argument("time series: no samples");
  const std::pair<const char*, const std::vector<double>*> cols[] = {
      {"alpha_34_rad", &s.alpha_34_rad}, {"speed_m_s", &s.speed_m_s}, {"pitch_rate_rad_s", &s.pitch_rate_rad_s},
      {"alpha_ac_rad", &s.alpha_ac_rad}, {"reynolds", &s.reynolds}};
  for (const auto& [name, v] : cols) {
    if (v->size() != n) {
      throw std::invalid_argument("time series: " + std::string(name) + " has " + std::to_string(v->size()) +
                                  " values for " + std::to_string(n) + " times");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto fail = [&](const std::string& what) {
      throw std::invalid_argument("time series sample " + std::to_string(i) + ": " + what);
    };
    if (!std::isfinite(s.time_s[i])) fail("time_s is not finite");
    for (const auto& [name, v] : cols)
      if (!std::isfinite((*v)[i])) fail(std::string(name) + " is not finite");
    if (s.speed_m_s[i] <= 0.0) fail("speed_m_s must be > 0; got " + std::to_string(s.speed_m_s[i]));
    if (s.reynolds[i] <= 0.0) fail("reynolds must be > 0; got " + std::to_string(s.reynolds[i]));
    if (i > 0 && !(s.time_s[i] > s.time_s[i - 1]))
      fail("times must increase; " + std::to_string(s.time_s[i]) + " s follows " + std::to_string(s.time_s[i - 1]) + " s");
  }
}

DynamicStallInput<double> input_at(const AerofoilTimeSeries& s, std::size_t i) {
  return {s.alpha_34_rad[i], s.speed_m_s[i], s.pitch_rate_rad_s[i], s.alpha_ac_rad[i], s.reynolds[i]};
}

}  // namespace

std::vector<DriverSample> run_time_series(const DynamicStallModel& model, const AerofoilTimeSeries& series,
                                          int substeps) {
  check_series(series);
  if (substeps < 1) throw std::invalid_argument("substeps must be >= 1; got " + std::to_string(substeps));
  const std::size_t n = series.time_s.size();
  std::vector<DriverSample> out;
  out.reserve(n);
  PreparedInput<double> q = model.prepare(input_at(series, 0));
  DynamicStallState<double> x = model.steady_state(q, series.time_s[0]);
  for (std::size_t k = 0; k < n; ++k) {
    out.push_back({series.time_s[k], q.u, model.output(x, q)});
    if (k + 1 == n) break;
    const PreparedInput<double> qn = model.prepare(input_at(series, k + 1));
    const double dt = (series.time_s[k + 1] - series.time_s[k]) / substeps;
    PreparedInput<double> qa = q;
    for (int m = 0; m < substeps; ++m) {
      const PreparedInput<double> qb = m + 1 == substeps ? qn : model.prepare(midpoint(q.u, qn.u, double(m + 1) / substeps));
      model.advance(x, qa, qb, dt);
      qa = qb;
    }
    q = qn;
  }
  return out;
}

AerofoilTimeSeries sinusoidal_pitching(const SinusoidalPitching& s, double c) {
  auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) throw std::invalid_argument(std::string(name) + " must be > 0; got " + std::to_string(v));
  };
  positive(c, "chord_m");
  positive(s.speed_m_s, "speed_m_s");
  positive(s.reduced_frequency, "reduced_frequency");
  positive(s.cycles, "cycles");
  positive(s.kinematic_viscosity_m2_s, "kinematic_viscosity_m2_s");
  if (s.steps_per_cycle < 4) throw std::invalid_argument("steps_per_cycle must be >= 4");
  if (!std::isfinite(s.mean_deg) || !std::isfinite(s.amplitude_deg))
    throw std::invalid_argument("mean_deg and amplitude_deg must be finite");
  const double U = s.speed_m_s;
  const double f = s.reduced_frequency * U / (kPi * c);
  const double dt = 1.0 / (f * s.steps_per_cycle);
  const long n = std::lround(s.cycles * s.steps_per_cycle);
  if (n < 2 || n > 100000000L) throw std::invalid_argument("cycles * steps_per_cycle must be 2 .. 1e8 samples");
  const double re = U * c / s.kinematic_viscosity_m2_s;
  AerofoilTimeSeries ts;
  for (long i = 0; i < n; ++i) {
    // The phase from the step index and the rate from it, in the driver's order of operations, so that even
    // the sign of omega where it crosses zero (which switches the UAMod 5 vortex) comes out the same.
    const double phase = double(2L * i) * kPi / s.steps_per_cycle;
    const double a = (s.amplitude_deg * std::sin(phase) + s.mean_deg) * kD2R;
    const double om = s.amplitude_deg * std::cos(phase) * 2.0 * kPi / s.steps_per_cycle / dt * kD2R;
    const double vx_ac = std::sin(a) * U + om * -0.25 * c, vy = std::cos(a) * U;
    const double vx_34 = vx_ac + om * 0.5 * c;
    ts.time_s.push_back(double(i) * dt);
    ts.alpha_34_rad.push_back(std::atan2(vx_34, vy));
    ts.alpha_ac_rad.push_back(std::atan2(vx_ac, vy));
    ts.speed_m_s.push_back(std::sqrt(vx_34 * vx_34 + vy * vy));
    ts.pitch_rate_rad_s.push_back(om);
    ts.reynolds.push_back(re);
  }
  return ts;
}

// --- Periodic solution ---

namespace {

template <typename T>
void march_prepared(const DynamicStallModel& model, std::span<const PreparedInput<T>> q, std::span<const double> dt,
                    const DynamicStallState<T>* given, const PeriodicOptions& options, PeriodicSolution<T>& r) {
  using std::exp;
  const std::size_t n = q.size();
  if (n < 2) throw std::invalid_argument("periodic solution: at least 2 samples are needed");
  if (dt.size() != n) {
    throw std::invalid_argument("periodic solution: " + std::to_string(dt.size()) + " time steps for " +
                                std::to_string(n) + " samples (one per sample, the last back to the first)");
  }
  for (std::size_t j = 0; j < n; ++j) {
    if (!std::isfinite(dt[j]) || dt[j] <= 0.0)
      throw std::invalid_argument("periodic solution: dt_s[" + std::to_string(j) + "] must be > 0");
  }
  if (options.max_revolutions < 2) throw std::invalid_argument("periodic solution: max_revolutions must be >= 2");
  r.revolutions = 0, r.residual = 0.0, r.converged = false;
  const bool may_close = model.options().formulation != DynamicStallFormulation::hgm_vortex &&
                         model.options().integrator == DynamicStallIntegrator::indicial;
  std::optional<DynamicStallState<T>> closed_start;  // the march's start when the closed form is not exact
  if (options.closed_form && may_close) {
    std::vector<std::array<T, 5>> states;
    const bool exact = model.periodic_states<T>(q, dt, &states);
    DynamicStallState<T> s = model.steady_state(q[0], 0.0);
    s.x = states[0];
    s.targets_valid = false;
    if (!exact) closed_start = s;
    if (exact) {
      r.start = s;
      r.outputs.resize(n);  // no allocation when reused
      for (std::size_t j = 0; j < n; ++j) {
        s.x = states[j];
        r.outputs[j] = model.output(s, q[j]);
      }
      r.revolutions = 0;
      r.residual = 0.0;
      r.converged = true;
      return;
    }
  }
  DynamicStallState<T> s = given ? *given : closed_start ? *closed_start : model.periodic_start<T>(q, dt);
  s.targets_valid = false;
  // Two buffers, swapped each revolution (no allocation inside the march); one is the result's own.
  std::vector<DynamicStallOutput<T>> cur = std::move(r.outputs), prev(n);
  cur.resize(n);
  for (int rev = 1; rev <= options.max_revolutions; ++rev) {
    r.start = s;
    for (std::size_t j = 0; j < n; ++j) {
      cur[j] = model.output(s, q[j]);
      model.advance(s, q[j], q[(j + 1) % n], dt[j]);
    }
    r.revolutions = rev;
    if (rev >= 2) {
      double res = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        res = std::max({res, std::abs(value(cur[j].cl) - value(prev[j].cl)), std::abs(value(cur[j].cd) - value(prev[j].cd)),
                        std::abs(value(cur[j].cm) - value(prev[j].cm))});
      }
      r.residual = res;
      if (res < options.tolerance) {
        r.converged = true;
        r.outputs = std::move(cur);
        return;
      }
    }
    std::swap(cur, prev);
  }
  r.outputs = std::move(prev);
}

template <typename T>
PeriodicSolution<T> march_periodic(const DynamicStallModel& model, std::span<const DynamicStallInput<T>> u,
                                   std::span<const double> dt, const DynamicStallState<T>* given,
                                   const PeriodicOptions& options) {
  std::vector<PreparedInput<T>> q;
  q.reserve(u.size());
  for (const auto& v : u) q.push_back(model.prepare(v));
  PeriodicSolution<T> r;
  march_prepared<T>(model, q, dt, given, options, r);
  return r;
}

}  // namespace

template <typename T>
PeriodicSolution<T> periodic_solution(const DynamicStallModel& model, std::span<const DynamicStallInput<T>> u,
                                      std::span<const double> dt, const PeriodicOptions& options) {
  return march_periodic<T>(model, u, dt, nullptr, options);
}

template <typename T>
PeriodicSolution<T> periodic_solution(const DynamicStallModel& model, std::span<const PreparedInput<T>> q,
                                      std::span<const double> dt, const PeriodicOptions& options) {
  PeriodicSolution<T> r;
  march_prepared<T>(model, q, dt, nullptr, options, r);
  return r;
}

template <typename T>
void periodic_solution(const DynamicStallModel& model, std::span<const PreparedInput<T>> q, std::span<const double> dt,
                       const PeriodicOptions& options, PeriodicSolution<T>* out) {
  march_prepared<T>(model, q, dt, nullptr, options, *out);
}

template <typename T>
PeriodicSolution<T> periodic_solution(const DynamicStallModel& model, std::span<const DynamicStallInput<T>> u,
                                      std::span<const double> dt, const DynamicStallState<T>& start,
                                      const PeriodicOptions& options) {
  return march_periodic<T>(model, u, dt, &start, options);
}

#define CYCLO_INSTANTIATE_DYNAMIC_STALL(T)                                                                           \
  template PreparedInput<T> DynamicStallModel::prepare<T>(const DynamicStallInput<T>&) const;                        \
  template PreparedInput<T> DynamicStallModel::prepare<T>(const DynamicStallInput<T>&, const UaParametersAt<T>&) const; \
  template PeriodicSolution<T> periodic_solution<T>(const DynamicStallModel&, std::span<const PreparedInput<T>>,     \
                                                    std::span<const double>, const PeriodicOptions&);                \
  template void periodic_solution<T>(const DynamicStallModel&, std::span<const PreparedInput<T>>,                    \
                                     std::span<const double>, const PeriodicOptions&, PeriodicSolution<T>*);         \
  template DynamicStallState<T> DynamicStallModel::steady_state<T>(const PreparedInput<T>&, double) const;           \
  template void DynamicStallModel::advance<T>(DynamicStallState<T>&, const PreparedInput<T>&, const PreparedInput<T>&, \
                                              double) const;                                                        \
  template DynamicStallOutput<T> DynamicStallModel::output<T>(const DynamicStallState<T>&, const PreparedInput<T>&)  \
      const;                                                                                                        \
  template DynamicStallState<T> DynamicStallModel::steady_state<T>(const DynamicStallInput<T>&, double) const;       \
  template DynamicStallState<T> DynamicStallModel::periodic_start<T>(std::span<const PreparedInput<T>>,               \
                                                                      std::span<const double>) const;               \
  template bool DynamicStallModel::periodic_states<T>(std::span<const PreparedInput<T>>, std::span<const double>,     \
                                                      std::vector<std::array<T, 5>>*) const;                         \
  template void DynamicStallModel::advance<T>(DynamicStallState<T>&, const DynamicStallInput<T>&,                    \
                                              const DynamicStallInput<T>&, double) const;                            \
  template DynamicStallOutput<T> DynamicStallModel::output<T>(const DynamicStallState<T>&, const DynamicStallInput<T>&) \
      const;                                                                                                        \
  template PeriodicSolution<T> periodic_solution<T>(const DynamicStallModel&, std::span<const DynamicStallInput<T>>, \
                                                    std::span<const double>, const PeriodicOptions&);                \
  template PeriodicSolution<T> periodic_solution<T>(const DynamicStallModel&, std::span<const DynamicStallInput<T>>, \
                                                    std::span<const double>, const DynamicStallState<T>&,           \
                                                    const PeriodicOptions&);
CYCLO_INSTANTIATE_DYNAMIC_STALL(double)
CYCLO_INSTANTIATE_DYNAMIC_STALL(Jet<2>)
CYCLO_INSTANTIATE_DYNAMIC_STALL(Jet<4>)
CYCLO_INSTANTIATE_DYNAMIC_STALL(Jet<8>)
CYCLO_INSTANTIATE_DYNAMIC_STALL(Jet<16>)
CYCLO_INSTANTIATE_DYNAMIC_STALL(Jet<34>)
#undef CYCLO_INSTANTIATE_DYNAMIC_STALL

}  // namespace cyclo::rotor
