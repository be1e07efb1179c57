#include "cyclo/rotor/vortex/ldvm.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace cyclo::rotor::vortex {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInvTwoPi = 0.5 / kPi;

// Plate-to-plate coupling through multipole expansions of the bound sheet (about the mid-chord)
// when the target plate lies beyond this ratio of the source's half chord: the truncation error is
// below ratio^(order + 1) ~ 2e-8 of the sheet's circulation over the distance.
constexpr double kCouplingRatio = 0.35;
constexpr int kCouplingOrder = 16;
constexpr double kCouplingCoreClearance = 8.0;
constexpr double kMaxAnchorSteps = 4.0;

double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

bool LdvmOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(time_step_s > 0.0) || !std::isfinite(time_step_s))
    return fail("time step must be > 0, got " + num(time_step_s));
  if (!(reference_speed_m_s > 0.0) || !std::isfinite(reference_speed_m_s))
    return fail("reference speed must be > 0, got " + num(reference_speed_m_s));
  if (!(density_kg_m3 > 0.0)) return fail("density must be > 0, got " + num(density_kg_m3));
  if (!std::isfinite(free_stream_m_s.x) || !std::isfinite(free_stream_m_s.y))
    return fail("free stream must be finite");
  if (chord_points < 8 || chord_points > 1000)
    return fail("chord points must be in [8, 1000], got " + std::to_string(chord_points));
  if (fourier_terms < 3 || fourier_terms > chord_points - 2)
    return fail("Fourier terms must be in [3, chord points - 2], got " + std::to_string(fourier_terms));
  if (!(shed_fraction > 0.0 && shed_fraction < 1.0))
    return fail("shed fraction must be in (0, 1), got " + num(shed_fraction));
  if (!(lesp_critical > 0.0)) return fail("critical LESP must be > 0, got " + num(lesp_critical));
  if (!(core_radius_m > 0.0)) return fail("vortex core radius must be > 0, got " + num(core_radius_m));
  if (!(newborn_core_factor > 0.0) || !std::isfinite(newborn_core_factor))
    return fail("newborn vortex core factor must be > 0, got " + num(newborn_core_factor));
  if (!(coupling_tolerance > 0.0)) return fail("coupling tolerance must be > 0");
  if (max_coupling_sweeps < 1) return fail("coupling sweeps must be >= 1");
  if (!(amalgamation_tolerance >= 0.0)) return fail("amalgamation tolerance must be >= 0");
  if (!(amalgamation_min_distance_m >= 0.0)) return fail("amalgamation minimum distance must be >= 0");
  if (protected_circle && !(protected_radius_m >= 0.0)) return fail("protected circle radius must be >= 0");
  if (amalgamation_keep_newest < 1)
    return fail("amalgamation must keep at least the newest vortex of a sheet");
  if (!(drop_radius_m >= 0.0)) return fail("drop radius must be >= 0 (0 = never)");
  std::string s;
  if (!summation.IsValid(&s)) return fail(s);
  return true;
}

LdvmSolver::LdvmSolver(std::vector<PlateGeometry> plates, LdvmOptions options)
    : geom_(std::move(plates)), o_(options) {
  std::string why;
  if (!o_.IsValid(&why)) throw std::invalid_argument("vortex model: " + why);
  if (geom_.empty()) throw std::invalid_argument("vortex model: at least one plate is needed");
  for (std::size_t p = 0; p < geom_.size(); ++p) {
    const PlateGeometry& g = geom_[p];
    const std::string which = "vortex model: plate " + std::to_string(p) + ": ";
    if (!(g.chord_m > 0.0)) throw std::invalid_argument(which + "chord must be > 0, got " + num(g.chord_m));
    if (!(g.pivot_chord_fraction >= 0.0 && g.pivot_chord_fraction <= 1.0))
      throw std::invalid_argument(which + "pivot must lie on the chord (fraction in [0, 1]), got " +
                                  num(g.pivot_chord_fraction));
    if (!(g.aspect_ratio >= 0.0)) throw std::invalid_argument(which + "aspect ratio must be >= 0 (0 = 2D)");
  }
  m_ = o_.chord_points;
  k_ = o_.fourier_terms;
  theta_.resize(m_), cos_theta_.resize(m_), xi_.resize(m_), xi_mid_.resize(m_ - 1);
  std::vector<double> weight(m_);
  const double dth = kPi / (m_ - 1);
  for (int j = 0; j < m_; ++j) {
    theta_[j] = j * dth;
    cos_theta_[j] = std::cos(theta_[j]);
    xi_[j] = 0.5 * (1.0 - cos_theta_[j]);
    weight[j] = (j == 0 || j == m_ - 1) ? 0.5 * dth : dth;
  }
  xi_[0] = 0.0, xi_[m_ - 1] = 1.0;
  for (int j = 0; j + 1 < m_; ++j) xi_mid_[j] = 0.5 * (xi_[j] + xi_[j + 1]);
  proj_.assign(static_cast<std::size_t>(k_ + 1) * m_, 0.0);
  sinsin_.assign(static_cast<std::size_t>(k_) * m_, 0.0);
  for (int j = 0; j < m_; ++j) {
    proj_[j] = weight[j] / kPi;
    for (int n = 1; n <= k_; ++n) {
      proj_[static_cast<std::size_t>(n) * m_ + j] = -2.0 / kPi * weight[j] * std::cos(n * theta_[j]);
      sinsin_[static_cast<std::size_t>(n - 1) * m_ + j] = std::sin(n * theta_[j]) * std::sin(theta_[j]);
    }
  }
  plates_.resize(geom_.size());
  for (Plate& p : plates_) {
    p.cx.assign(m_, 0.0), p.cy.assign(m_, 0.0), p.bx.assign(m_ - 1, 0.0), p.by.assign(m_ - 1, 0.0);
    p.bg.assign(m_ - 1, 0.0), p.bg_prev.assign(m_ - 1, 0.0), p.bg_prev2.assign(m_ - 1, 0.0);
    p.a.assign(k_ + 1, 0.0), p.a_prev.assign(k_ + 1, 0.0);
    p.w_kin.assign(m_, 0.0), p.w_t.assign(m_, 0.0), p.w_l.assign(m_, 0.0);
    p.ux.assign(m_, 0.0), p.uy.assign(m_, 0.0), p.ox.assign(m_, 0.0), p.oy.assign(m_, 0.0);
  }
  sheets_.resize(2 * geom_.size());
  loads_.resize(geom_.size());
}

void LdvmSolver::set_frames(std::span<const PlateMotion> motion) {
  for (std::size_t i = 0; i < plates_.size(); ++i) {
    Plate& p = plates_[i];
    const PlateMotion& mo = motion[i];
    const double c = geom_[i].chord_m;
    p.pivot = mo.pivot_m, p.vp = mo.pivot_velocity_m_s, p.omega = mo.chord_angle_rate_rad_s;
    p.c_hat = {std::cos(mo.chord_angle_rad), std::sin(mo.chord_angle_rad)};
    p.n_hat = {p.c_hat.y, -p.c_hat.x};
    const double xp = geom_[i].pivot_chord_fraction * c;
    p.le = {p.pivot.x + xp * p.c_hat.x, p.pivot.y + xp * p.c_hat.y};
    p.te = {p.le.x - c * p.c_hat.x, p.le.y - c * p.c_hat.y};
    for (int j = 0; j < m_; ++j) {
      p.cx[j] = p.le.x - xi_[j] * c * p.c_hat.x;
      p.cy[j] = p.le.y - xi_[j] * c * p.c_hat.y;
    }
    for (int j = 0; j + 1 < m_; ++j) {
      p.bx[j] = p.le.x - xi_mid_[j] * c * p.c_hat.x;
      p.by[j] = p.le.y - xi_mid_[j] * c * p.c_hat.y;
    }
  }
}

// Bound blob circulations from A: clockwise dGamma_j = trapezoid of U c [A0 (1 + cos) + sum An sin(n th) sin
// th].
void LdvmSolver::set_bound_blobs(Plate& p, std::size_t index) const {
  const double uc = o_.reference_speed_m_s * geom_[index].chord_m;
  const double dth = kPi / (m_ - 1);
  double f_prev = 0.0;
  for (int j = 0; j < m_; ++j) {
    double f = p.a[0] * (1.0 + cos_theta_[j]);
    for (int n = 1; n <= k_; ++n) f += p.a[n] * sinsin_[static_cast<std::size_t>(n - 1) * m_ + j];
    f *= uc;
    if (j > 0) p.bg[j - 1] = -0.5 * (f + f_prev) * dth;
    f_prev = f;
  }
}

void LdvmSolver::other_plates_velocity(std::size_t target, std::vector<double>& ux,
                                       std::vector<double>& uy) const {
  std::fill(ux.begin(), ux.end(), 0.0), std::fill(uy.begin(), uy.end(), 0.0);
  const Plate& t = plates_[target];
  const double rc = o_.core_radius_m;
  const double ct = geom_[target].chord_m;
  for (std::size_t q = 0; q < plates_.size(); ++q) {
    if (q == target) continue;
    const Plate& s = plates_[q];
    const double cs = geom_[q].chord_m;
    // New shed vortices of plate q (their current strengths).
    auto point = [&](const Vec2& z, double g) {
      if (g == 0.0) return;
      for (int j = 0; j < m_; ++j) {
        double u, v;
        blob_velocity(t.cx[j] - z.x, t.cy[j] - z.y, g, rc, &u, &v);
        ux[j] += u, uy[j] += v;
      }
    };
    if (!s.tev_far) point(s.tev_pos, s.tev);
    if (s.lev_now) point(s.lev_pos, s.lev);
    // Bound sheet of plate q.
    const Vec2 mid{s.le.x - 0.5 * cs * s.c_hat.x, s.le.y - 0.5 * cs * s.c_hat.y};
    const Vec2 tmid{t.le.x - 0.5 * ct * t.c_hat.x, t.le.y - 0.5 * ct * t.c_hat.y};
    const double dist = std::hypot(tmid.x - mid.x, tmid.y - mid.y) - 0.5 * ct;
    if (dist > 0.0 && 0.5 * cs < kCouplingRatio * dist && dist - 0.5 * cs > kCouplingCoreClearance * rc) {
      // a_m = sum_j (g_j / 2 pi) zeta_j^m, zeta_j = -(xi_j - 1/2) c e^{i phi}.
      double mu[kCouplingOrder + 1] = {};
      for (int j = 0; j + 1 < m_; ++j) {
        const double s1 = xi_mid_[j] - 0.5;
        double pw = s.bg[j] * kInvTwoPi;
        for (int mm = 0; mm <= kCouplingOrder; ++mm) mu[mm] += pw, pw *= s1;
      }
      double are[kCouplingOrder + 1], aim[kCouplingOrder + 1];
      const double er = -cs * s.c_hat.x, ei = -cs * s.c_hat.y;  // -c e^{i phi}
      double pr = 1.0, pi = 0.0;
      for (int mm = 0; mm <= kCouplingOrder; ++mm) {
        are[mm] = mu[mm] * pr, aim[mm] = mu[mm] * pi;
        const double nr = pr * er - pi * ei, ni = pr * ei + pi * er;
        pr = nr, pi = ni;
      }
      for (int j = 0; j < m_; ++j) {
        const double dx = t.cx[j] - mid.x, dy = t.cy[j] - mid.y, inv = 1.0 / (dx * dx + dy * dy);
        const double zr = dx * inv, zi = -dy * inv;  // 1 / (z - z_c)
        double sr = are[kCouplingOrder], si = aim[kCouplingOrder];
        for (int mm = kCouplingOrder - 1; mm >= 0; --mm) {
          const double nr = sr * zr - si * zi + are[mm], ni = sr * zi + si * zr + aim[mm];
          sr = nr, si = ni;
        }
        const double wr = sr * zr - si * zi, wi = sr * zi + si * zr;
        ux[j] += wi, uy[j] += wr;  // u - i v = -i w
      }
    } else {
      for (int j = 0; j < m_; ++j) {
        double su = 0.0, sv = 0.0;
        for (int b = 0; b + 1 < m_; ++b) {
          double u, v;
          blob_velocity(t.cx[j] - s.bx[b], t.cy[j] - s.by[b], s.bg[b], rc, &u, &v);
          su += u, sv += v;
        }
        ux[j] += su, uy[j] += sv;
      }
    }
  }
}

// One plate's Kelvin / LESP solve for the normal velocity w_kin + (ox, oy).n_hat of everything else.
void LdvmSolver::solve_plate(Plate& p, std::size_t index, bool decide_lev) {
  const double U = o_.reference_speed_m_s;
  const double c = geom_[index].chord_m;
  const double ar = geom_[index].aspect_ratio;
  std::vector<double> wn(m_);
  for (int j = 0; j < m_; ++j) wn[j] = p.w_kin[j] + p.ox[j] * p.n_hat.x + p.oy[j] * p.n_hat.y;
  auto proj = [&](const std::vector<double>& f, int n) {
    double s = 0.0;
    const double* row = &proj_[static_cast<std::size_t>(n) * m_];
    for (int j = 0; j < m_; ++j) s += row[j] * f[j];
    return s / U;
  };
  // 2D projections (primed) of the known part and of unit trailing / leading vortices.
  const double a0s = proj(wn, 0), a1s = proj(wn, 1);
  const double a0t = proj(p.w_t, 0), a1t = proj(p.w_t, 1);
  // Lifting line: A0 = kappa (A0' - A1'/AR), Gamma_b / (pi c U) = kappa A0' + (1/2 - kappa/AR) A1'.
  const double kappa = ar > 0.0 ? 1.0 / (1.0 + 2.0 / ar) : 1.0;
  const double inv_ar = ar > 0.0 ? 1.0 / ar : 0.0;
  auto eff_a0 = [&](double a0p, double a1p) { return kappa * (a0p - a1p * inv_ar); };
  auto gamma_b = [&](double a0p, double a1p) {
    return kPi * c * U * (kappa * a0p + (0.5 - kappa * inv_ar) * a1p);
  };
  // Kelvin: -Gamma_b + G_T + G_L + shed = 0, Gamma_b linear in G_T, G_L.
  const double gb0 = gamma_b(a0s, a1s), gbt = gamma_b(a0t, a1t);
  double gt = (gb0 - p.shed_total) / (1.0 - gbt);
  double gl = 0.0;
  if (decide_lev) {
    p.lev_now =
        o_.leading_edge_shedding && std::abs(eff_a0(a0s + gt * a0t, a1s + gt * a1t)) > o_.lesp_critical;
  }
  if (p.lev_now) {
    for (int n = 0; n < 4; ++n) {
      std::vector<double> wt(m_);
      for (int j = 0; j < m_; ++j) wt[j] = wn[j] + gt * p.w_t[j];
      p.a_trial[n] = proj(wt, n);
    }
    p.a_trial[0] = eff_a0(p.a_trial[0], p.a_trial[1]);
    const double a0l = proj(p.w_l, 0), a1l = proj(p.w_l, 1);
    const double gbl = gamma_b(a0l, a1l);
    const double target = std::copysign(o_.lesp_critical, eff_a0(a0s + gt * a0t, a1s + gt * a1t));
    // [1 - gbt, 1 - gbl] [gt; gl] = gb0 - shed;  eff_a0 linear: e0 + et gt + el gl = target.
    const double e0 = eff_a0(a0s, a1s), et = eff_a0(a0t, a1t), el = eff_a0(a0l, a1l);
    const double m11 = 1.0 - gbt, m12 = 1.0 - gbl, r1 = gb0 - p.shed_total;
    const double m21 = et, m22 = el, r2 = target - e0;
    const double det = m11 * m22 - m12 * m21;
    if (std::abs(det) > 1e-300) {
      gt = (r1 * m22 - m12 * r2) / det;
      gl = (m11 * r2 - m21 * r1) / det;
    } else {
      p.lev_now = false;
    }
  }
  p.tev = gt, p.lev = p.lev_now ? gl : 0.0;
  // Full coefficients.
  for (int j = 0; j < m_; ++j) wn[j] += gt * p.w_t[j] + (p.lev_now ? gl * p.w_l[j] : 0.0);
  for (int n = 0; n <= k_; ++n) p.a[n] = proj(wn, n);
  p.a0_2d = p.a[0];
  p.a[0] = eff_a0(p.a[0], p.a[1]);
  set_bound_blobs(p, index);
}

void LdvmSolver::advance(std::span<const PlateMotion> motion) {
  if (motion.size() != plates_.size())
    throw std::invalid_argument("vortex model: " + std::to_string(motion.size()) +
                                " plate motions given for " + std::to_string(plates_.size()) + " plates");
  for (const PlateMotion& mo : motion)
    if (!std::isfinite(mo.pivot_m.x) || !std::isfinite(mo.pivot_m.y) ||
        !std::isfinite(mo.pivot_velocity_m_s.x) || !std::isfinite(mo.pivot_velocity_m_s.y) ||
        !std::isfinite(mo.chord_angle_rad) || !std::isfinite(mo.chord_angle_rate_rad_s))
      throw std::invalid_argument("vortex model: plate motion must be finite");
  ++step_;
  const double dt = o_.time_step_s, U = o_.reference_speed_m_s, rc = o_.core_radius_m;
  const double f = o_.shed_fraction, beta = f / (1.0 - f);
  const double rc_new = o_.newborn_core_factor * U * dt;
  const std::size_t np = plates_.size();
  for (Plate& p : plates_) {
    p.a_prev = p.a;
    p.bg_prev2 = p.bg_prev;
    p.bg_prev = p.bg;
  }
  set_frames(motion);
  keep_off_plates();

  // 1. The free vortices' velocity at every collocation point.
  BlobSet field;
  field.reserve(free_vortex_count());
  for (const auto& sheet : sheets_)
    for (const FreeVortex& f : sheet) field.push_back(f.x, f.y, f.gamma, f.core);
  {
    std::vector<double> tx(np * m_), ty(np * m_), u(np * m_), v(np * m_);
    for (std::size_t i = 0; i < np; ++i)
      for (int j = 0; j < m_; ++j) tx[i * m_ + j] = plates_[i].cx[j], ty[i * m_ + j] = plates_[i].cy[j];
    induced_velocities(field, tx, ty, u, v, o_.summation);
    for (std::size_t i = 0; i < np; ++i)
      for (int j = 0; j < m_; ++j) plates_[i].ux[j] = u[i * m_ + j], plates_[i].uy[j] = v[i * m_ + j];
  }

  // 2. Kinematic normal velocity, new vortex positions and their unit influences.
  for (std::size_t i = 0; i < np; ++i) {
    Plate& p = plates_[i];
    const double c = geom_[i].chord_m, xp = geom_[i].pivot_chord_fraction * c;
    const Vec2 vinf = o_.free_stream_m_s;
    for (int j = 0; j < m_; ++j) {
      const Vec2 rel{vinf.x + p.ux[j] - p.vp.x, vinf.y + p.uy[j] - p.vp.y};
      p.w_kin[j] = dot(rel, p.n_hat) + p.omega * (xp - xi_[j] * c);
    }
    // Relative air velocity at an edge: air minus (v_p - Omega (x_p c - x) n_hat).
    auto rel_at = [&](int j) {
      const double s = p.omega * (xp - xi_[j] * c);
      return Vec2{vinf.x + p.ux[j] - p.vp.x + s * p.n_hat.x, vinf.y + p.uy[j] - p.vp.y + s * p.n_hat.y};
    };
    // The previous vortex of the sheet anchors the new one unless the flow has carried it farther
    // than kMaxAnchorSteps steps' relative travel (or core radii) from the edge: then the new one
    // starts the sheet afresh rather than land far from its edge.
    auto place = [&](const Vec2& edge, int j, const std::vector<FreeVortex>& sheet, bool shed_last) {
      const Vec2 r = rel_at(j);
      const double reach = kMaxAnchorSteps * std::max(std::sqrt(r.x * r.x + r.y * r.y) * dt, rc);
      if (shed_last && !sheet.empty() && sheet.back().birth_step == step_ - 1) {
        const double dx = sheet.back().x - edge.x, dy = sheet.back().y - edge.y;
        if (dx * dx + dy * dy <= reach * reach) return Vec2{edge.x + f * dx, edge.y + f * dy};
      }
      return Vec2{edge.x + beta * dt * r.x, edge.y + beta * dt * r.y};
    };
    p.tev_pos = place(p.te, m_ - 1, sheets_[2 * i], true);
    p.lev_pos = place(p.le, 0, sheets_[2 * i + 1], p.lev_last);
    p.tev_far = o_.start_vortex_at_infinity && step_ == 1;
    for (int j = 0; j < m_; ++j) {
      double u, v;
      blob_velocity(p.cx[j] - p.tev_pos.x, p.cy[j] - p.tev_pos.y, 1.0, rc_new, &u, &v);
      p.w_t[j] = p.tev_far ? 0.0 : u * p.n_hat.x + v * p.n_hat.y;
      blob_velocity(p.cx[j] - p.lev_pos.x, p.cy[j] - p.lev_pos.y, 1.0, rc, &u, &v);
      p.w_l[j] = u * p.n_hat.x + v * p.n_hat.y;
    }
    // First guess of this step's strengths for the other plates: extrapolated from the last two steps.
    if (step_ >= 3) {
      for (int b = 0; b + 1 < m_; ++b) p.bg[b] = 2.0 * p.bg_prev[b] - p.bg_prev2[b];
    }
    p.tev = p.tev_last;
    p.lev_now = p.lev_last;
    p.lev = p.lev_last ? p.lev_strength_last : 0.0;
  }

  // 3. Gauss-Seidel sweeps over the plates.
  int sweeps = 0;
  bool converged = np == 1;
  for (sweeps = 1; sweeps <= o_.max_coupling_sweeps; ++sweeps) {
    double change = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < np; ++i) {
      Plate& p = plates_[i];
      const double gb_old = -std::accumulate(p.bg.begin(), p.bg.end(), 0.0);
      if (np > 1) {
        other_plates_velocity(i, p.ox, p.oy);
      } else {
        std::fill(p.ox.begin(), p.ox.end(), 0.0), std::fill(p.oy.begin(), p.oy.end(), 0.0);
      }
      solve_plate(p, i, sweeps == 1);
      const double gb = kPi * geom_[i].chord_m * U * (p.a[0] + 0.5 * p.a[1]);
      change = std::max(change, std::abs(gb - gb_old));
      scale = std::max(scale, std::abs(gb));
    }
    if (np == 1) break;
    if (sweeps > 1 && change <= o_.coupling_tolerance * std::max(scale, 1e-12 * U * geom_[0].chord_m)) {
      converged = true;
      break;
    }
  }
  sweeps = std::min(sweeps, o_.max_coupling_sweeps);
  stats_.last_sweeps = sweeps;
  stats_.max_sweeps = std::max(stats_.max_sweeps, sweeps);
  if (!converged) stats_.sweeps_converged = false;

  // 4. Loads, with the velocities of everything else at the collocation points.
  for (std::size_t i = 0; i < np; ++i) compute_loads(i);

  // 5. Shed the new vortices. The newborn core enters only the plate's own boundary condition and
  // loads: moved with the field, and moving the others, every free vortex has the full core.
  for (std::size_t i = 0; i < np; ++i) {
    Plate& p = plates_[i];
    if (p.tev_far) {
      dropped_circulation_ += p.tev;  // at infinity: no impulse change is kept for it
    } else {
      sheets_[2 * i].push_back(
          {p.tev_pos.x, p.tev_pos.y, p.tev, rc, static_cast<int>(i), Edge::kTrailing, step_});
    }
    p.shed_total += p.tev;
    if (p.lev_now) {
      sheets_[2 * i + 1].push_back(
          {p.lev_pos.x, p.lev_pos.y, p.lev, rc, static_cast<int>(i), Edge::kLeading, step_});
      p.shed_total += p.lev;
    }
    p.tev_last = p.tev;
    p.lev_last = p.lev_now;
    p.lev_strength_last = p.lev;
  }

  // 6. Convect the free vortices with the field at this step (forward Euler).
  BlobSet all;
  std::size_t nfree = free_vortex_count();
  all.reserve(nfree + np * (m_ - 1));
  for (const auto& sheet : sheets_)
    for (const FreeVortex& f : sheet) all.push_back(f.x, f.y, f.gamma, f.core);
  for (const Plate& p : plates_)
    for (int b = 0; b + 1 < m_; ++b) all.push_back(p.bx[b], p.by[b], p.bg[b], rc);
  {
    std::vector<double> u(all.size()), v(all.size());
    self_induced_velocities(all, u, v, o_.summation);
    std::size_t k = 0;
    for (auto& sheet : sheets_)
      for (FreeVortex& f : sheet) {
        f.x += dt * (u[k] + o_.free_stream_m_s.x);
        f.y += dt * (v[k] + o_.free_stream_m_s.y);
        ++k;
      }
  }
  amalgamate();
  drop_far();
}

void LdvmSolver::compute_loads(std::size_t i) {
  Plate& p = plates_[i];
  const double U = o_.reference_speed_m_s, dt = o_.time_step_s, rho = o_.density_kg_m3;
  const double rc = o_.newborn_core_factor * U * dt;
  const double c = geom_[i].chord_m, xp = geom_[i].pivot_chord_fraction * c;
  // Everything except this plate's own bound sheet: free vortices, all new ones, other plates.
  std::vector<double> ux(m_), uy(m_);
  if (plates_.size() > 1) {
    other_plates_velocity(i, ux, uy);
  } else {
    std::fill(ux.begin(), ux.end(), 0.0), std::fill(uy.begin(), uy.end(), 0.0);
  }
  for (int j = 0; j < m_; ++j) {
    double u = 0.0, v = 0.0;
    if (!p.tev_far) blob_velocity(p.cx[j] - p.tev_pos.x, p.cy[j] - p.tev_pos.y, p.tev, rc, &u, &v);
    ux[j] += u + p.ux[j], uy[j] += v + p.uy[j];
    if (p.lev_now) {
      blob_velocity(p.cx[j] - p.lev_pos.x, p.cy[j] - p.lev_pos.y, p.lev, o_.core_radius_m, &u, &v);
      ux[j] += u, uy[j] += v;
    }
  }
  const Vec2 xhat{-p.c_hat.x, -p.c_hat.y};
  const Vec2 rel{o_.free_stream_m_s.x - p.vp.x, o_.free_stream_m_s.y - p.vp.y};
  const double ut_kin = dot(rel, xhat);
  // Induced tangential velocity at the blobs (mean of the neighbouring collocation points).
  double ind = 0.0, ind_x = 0.0;
  for (int b = 0; b + 1 < m_; ++b) {
    const double ut = 0.5 * ((ux[b] + ux[b + 1]) * xhat.x + (uy[b] + uy[b + 1]) * xhat.y);
    const double dg = -p.bg[b];  // clockwise
    ind += ut * dg;
    ind_x += ut * dg * xi_mid_[b] * c;
  }
  const std::vector<double>& a = p.a;
  const std::vector<double>& ap = p.a_prev;
  const double gb = kPi * c * U * (a[0] + 0.5 * a[1]);
  const bool ldvm_rates = p.lev_now && o_.leading_edge_pressure == LdvmOptions::LeadingEdgePressure::kLdvm;
  const double* ar = ldvm_rates ? p.a_trial.data() : a.data();
  const double da0 = (ar[0] - ap[0]) / dt, da1 = (ar[1] - ap[1]) / dt, da2 = (ar[2] - ap[2]) / dt,
               da3 = (ar[3] - ap[3]) / dt;
  const double steady = ut_kin * gb + ind;
  const double rate = kPi * c * c * U * (0.75 * da0 + 0.25 * da1 + 0.125 * da2);
  // Leading-edge shedding: the potential jump at the leading edge is the circulation shed there so
  // far (clockwise positive), so its rate adds rho dGamma_LE/dt uniformly along the chord.
  const double le_rate = p.lev_now && !ldvm_rates ? -p.lev / dt : 0.0;
  const double normal = rho * (steady + rate + c * le_rate);
  const double int_x_kin = ut_kin * kPi * U * c * c * (0.25 * a[0] + 0.25 * a[1] - 0.125 * a[2]);
  const double rate_x =
      kPi * c * c * c * U * (7.0 / 16.0 * da0 + 11.0 / 64.0 * da1 + 1.0 / 16.0 * da2 - 1.0 / 64.0 * da3);
  const double moment =
      rho * (xp * steady - (int_x_kin + ind_x) + xp * rate - rate_x + le_rate * c * (xp - 0.5 * c));
  const double suction = rho * kPi * c * U * U * a[0] * a[0];
  // Lifting-line induced drag along -c_hat: rho Gamma_b w_i, w_i = U (A0 - A0').
  const double wi = U * (a[0] - p.a0_2d);
  const double chordwise = suction + rho * gb * wi;
  PlateLoads& l = loads_[i];
  l.normal_n_per_m = normal;
  l.chordwise_n_per_m = chordwise;
  l.induced_drag_n_per_m = -rho * gb * wi;
  l.force_n_per_m = {normal * p.n_hat.x + chordwise * p.c_hat.x, normal * p.n_hat.y + chordwise * p.c_hat.y};
  l.moment_n = moment;
  l.bound_circulation_m2_s = gb;
  for (int n = 0; n < 4; ++n) l.a[n] = a[n];
  l.lev = p.lev_now;
  l.tev_circulation_m2_s = p.tev;
  l.lev_circulation_m2_s = p.lev_now ? p.lev : 0.0;
}

// A free vortex closer to a plate's chord than half a core radius is moved out to that distance on
// the side it is on: a vortex sitting on (or passing through) the bound sheet would otherwise take
// velocities from blobs that stand for the surface it cannot cross.
void LdvmSolver::keep_off_plates() {
  const double dmin = 0.5 * o_.core_radius_m;
  for (std::size_t i = 0; i < plates_.size(); ++i) {
    const Plate& p = plates_[i];
    const double c = geom_[i].chord_m;
    const double ex = p.te.x - p.le.x, ey = p.te.y - p.le.y;
    for (auto& sheet : sheets_)
      for (FreeVortex& f : sheet) {
        const double rx = f.x - p.le.x, ry = f.y - p.le.y;
        if (std::abs(rx) > c + dmin || std::abs(ry) > c + dmin) continue;
        const double s = std::clamp((rx * ex + ry * ey) / (c * c), 0.0, 1.0);
        const double qx = rx - s * ex, qy = ry - s * ey, d2 = qx * qx + qy * qy;
        if (d2 >= dmin * dmin) continue;
        double nx, ny;
        if (s > 0.0 && s < 1.0) {
          const double side = qx * p.n_hat.x + qy * p.n_hat.y >= 0.0 ? 1.0 : -1.0;
          nx = side * p.n_hat.x, ny = side * p.n_hat.y;
        } else if (d2 > 0.0) {
          const double d = std::sqrt(d2);
          nx = qx / d, ny = qy / d;
        } else {
          nx = (s == 0.0 ? p.c_hat.x : -p.c_hat.x), ny = (s == 0.0 ? p.c_hat.y : -p.c_hat.y);
        }
        const double x = p.le.x + s * ex + dmin * nx, y = p.le.y + s * ey + dmin * ny;
        stats_.kept_off_impulse.x += o_.density_kg_m3 * f.gamma * (y - f.y);
        stats_.kept_off_impulse.y -= o_.density_kg_m3 * f.gamma * (x - f.x);
        f.x = x, f.y = y;
        ++stats_.kept_off;
      }
  }
}

double LdvmSolver::wake_distance(double x, double y) const {
  // The nearest chord segment by squared distance, one square root (sqrt is monotone and correctly
  // rounded: the same result as the minimum of the distances).
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < plates_.size(); ++i) {
    const Plate& p = plates_[i];
    const double c = geom_[i].chord_m;
    const double ex = p.te.x - p.le.x, ey = p.te.y - p.le.y;
    double s = ((x - p.le.x) * ex + (y - p.le.y) * ey) / (c * c);
    s = std::clamp(s, 0.0, 1.0);
    const double qx = x - (p.le.x + s * ex), qy = y - (p.le.y + s * ey);
    d2 = std::min(d2, qx * qx + qy * qy);
  }
  double d = std::sqrt(d2);
  if (o_.protected_circle) {
    const double rx = x - o_.protected_centre_m.x, ry = y - o_.protected_centre_m.y;
    const double r = std::sqrt(rx * rx + ry * ry);
    d = std::min(d, std::abs(r - o_.protected_radius_m));
  }
  return d;
}

void LdvmSolver::amalgamate() {
  if (!(o_.amalgamation_tolerance > 0.0)) return;
  const double limit = o_.amalgamation_tolerance;
  for (auto& sheet : sheets_) {
    const int n = static_cast<int>(sheet.size()) - o_.amalgamation_keep_newest;
    if (n < 2) continue;
    std::vector<char> dead(sheet.size(), 0);
    std::vector<double> dist(n + 1);
    for (int i = 0; i <= n && i < static_cast<int>(sheet.size()); ++i)
      dist[i] = wake_distance(sheet[i].x, sheet[i].y);
    bool any = false;
    for (int i = 0; i + 1 < n; ++i) {
      FreeVortex& a = sheet[i];
      FreeVortex& b = sheet[i + 1];
      const double d = std::min(dist[i], dist[i + 1]);
      if (d < o_.amalgamation_min_distance_m || !(d > 0.0)) continue;
      const double gsum = a.gamma + b.gamma;
      if (gsum == 0.0) continue;
      const double s2 = (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
      // Quadrupole velocity the merge drops, over the merged vortex's own velocity, at distance d.
      const double err = std::abs(a.gamma * b.gamma) / (gsum * gsum) * s2 / (d * d);
      if (!(err < limit)) continue;
      const double wa = std::abs(a.gamma), wb = std::abs(b.gamma), w = wa + wb;
      if (!(w > 0.0)) continue;
      double x, y;
      if (a.gamma * b.gamma >= 0.0) {
        x = (a.gamma * a.x + b.gamma * b.x) / gsum, y = (a.gamma * a.y + b.gamma * b.y) / gsum;
      } else {
        x = (wa * a.x + wb * b.x) / w, y = (wa * a.y + wb * b.y) / w;
      }
      // Opposite signs: the |Gamma|-weighted centroid changes the impulse; keep the change in the books.
      const double rho = o_.density_kg_m3;
      dropped_impulse_.x += rho * (a.gamma * a.y + b.gamma * b.y - gsum * y);
      dropped_impulse_.y -= rho * (a.gamma * a.x + b.gamma * b.x - gsum * x);
      const double core2 = (wa * a.core * a.core + wb * b.core * b.core) / w + wa * wb * s2 / (w * w);
      b.x = x, b.y = y, b.gamma = gsum, b.core = std::sqrt(core2);
      dist[i + 1] = std::min(wake_distance(x, y), dist[i + 1]);
      dead[i] = 1;
      any = true;
      ++stats_.merged;
      ++i;  // the merged vortex waits for the next step
    }
    if (!any) continue;
    std::size_t w = 0;
    for (std::size_t i = 0; i < sheet.size(); ++i)
      if (!dead[i]) sheet[w++] = sheet[i];
    sheet.resize(w);
  }
}

void LdvmSolver::drop_far() {
  if (!(o_.drop_radius_m > 0.0)) return;
  const double r2 = o_.drop_radius_m * o_.drop_radius_m;
  for (auto& sheet : sheets_) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < sheet.size(); ++i) {
      const double dx = sheet[i].x - o_.drop_centre_m.x, dy = sheet[i].y - o_.drop_centre_m.y;
      if (dx * dx + dy * dy > r2) {
        dropped_circulation_ += sheet[i].gamma;
        dropped_impulse_.x += o_.density_kg_m3 * sheet[i].gamma * sheet[i].y;
        dropped_impulse_.y -= o_.density_kg_m3 * sheet[i].gamma * sheet[i].x;
        ++stats_.dropped;
      } else {
        sheet[w++] = sheet[i];
      }
    }
    sheet.resize(w);
  }
}

std::size_t LdvmSolver::free_vortex_count() const {
  std::size_t n = 0;
  for (const auto& s : sheets_) n += s.size();
  return n;
}

std::vector<FreeVortex> LdvmSolver::free_vortices() const {
  std::vector<FreeVortex> out;
  out.reserve(free_vortex_count());
  for (const auto& s : sheets_) out.insert(out.end(), s.begin(), s.end());
  return out;
}

std::vector<std::array<Vec2, 2>> LdvmSolver::plate_edges() const {
  std::vector<std::array<Vec2, 2>> e;
  for (const Plate& p : plates_) e.push_back({p.le, p.te});
  return e;
}

BlobSet LdvmSolver::bound_blobs() const {
  BlobSet b;
  for (const Plate& p : plates_)
    for (int j = 0; j + 1 < m_; ++j) b.push_back(p.bx[j], p.by[j], p.bg[j], o_.core_radius_m);
  return b;
}

Vec2 LdvmSolver::impulse() const {
  Vec2 p = dropped_impulse_;
  const double rho = o_.density_kg_m3;
  for (const Plate& pl : plates_)
    for (int j = 0; j + 1 < m_; ++j) p.x += rho * pl.bg[j] * pl.by[j], p.y -= rho * pl.bg[j] * pl.bx[j];
  for (const auto& s : sheets_)
    for (const FreeVortex& f : s) p.x += rho * f.gamma * f.y, p.y -= rho * f.gamma * f.x;
  return p;
}

CirculationBudget LdvmSolver::circulation() const {
  CirculationBudget c;
  for (const Plate& p : plates_)
    for (double g : p.bg) c.bound += g;
  for (const auto& s : sheets_)
    for (const FreeVortex& f : s) c.free += f.gamma;
  c.dropped = dropped_circulation_;
  return c;
}

}  // namespace cyclo::rotor::vortex
