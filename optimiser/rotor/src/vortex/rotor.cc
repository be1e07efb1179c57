#include "cyclo/rotor/vortex/rotor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>

namespace cyclo::rotor::vortex {
namespace {

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Mean and harmonics 1..h of C_Tx and C_Ty of one revolution (C_T units).
VortexRevolutionLoads revolution_loads(const std::vector<double>& ctx, const std::vector<double>& cty, int h,
                                       const TrigTable& trig) {
  VortexRevolutionLoads l;
  for (std::size_t j = 0; j < ctx.size(); ++j) l.ctx += ctx[j], l.cty += cty[j];
  l.ctx /= static_cast<double>(ctx.size()), l.cty /= static_cast<double>(cty.size());
  l.ctx_harmonics = fourier(ctx, h, trig);
  l.cty_harmonics = fourier(cty, h, trig);
  return l;
}

// The same as one vector, the signature the convergence criteria look at: mean C_Tx, mean C_Ty, then
// the sine and cosine parts of harmonics 1..h of C_Tx, then of C_Ty.
std::vector<double> signature(const VortexRevolutionLoads& l) {
  std::vector<double> s{l.ctx, l.cty};
  for (const auto* hs : {&l.ctx_harmonics, &l.cty_harmonics})
    for (const Harmonic& hh : *hs) s.push_back(hh.sine), s.push_back(hh.cosine);
  return s;
}

// Standard error of the mean of each column over the rows (revolutions, in order; n >= 2): the
// sample standard deviation over sqrt(n), times sqrt((1 + r1) / (1 - r1)) for the column's lag-1
// autocorrelation r1 (clamped to [0, kMaxLag1]): the variance of the mean of an AR(1) series, so that
// revolutions that remember the last one count for less. *lag1 gets the largest r1 used.
constexpr double kMaxLag1 = 0.9;

std::vector<double> standard_errors(const std::deque<std::vector<double>>& rows, double* lag1) {
  const std::size_t n = rows.size(), m = rows.front().size();
  std::vector<double> se(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    double mean = 0.0, ss = 0.0, s1 = 0.0;
    for (const auto& r : rows) mean += r[i];
    mean /= static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      ss += (rows[k][i] - mean) * (rows[k][i] - mean);
      if (k + 1 < n) s1 += (rows[k][i] - mean) * (rows[k + 1][i] - mean);
    }
    const double r1 = ss > 0.0 ? std::clamp(s1 / ss, 0.0, kMaxLag1) : 0.0;
    if (lag1) *lag1 = std::max(*lag1, r1);
    se[i] = std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n) * (1.0 + r1) / (1.0 - r1));
  }
  return se;
}

}  // namespace

bool VortexRotorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (steps_per_revolution < 16 || steps_per_revolution > 100000)
    return fail("steps per revolution must be in [16, 100000], got " + std::to_string(steps_per_revolution));
  if (chord_points < 8 || chord_points > 1000)
    return fail("chord points must be in [8, 1000], got " + std::to_string(chord_points));
  if (fourier_terms < 3 || fourier_terms > chord_points - 2)
    return fail("Fourier terms must be in [3, chord points - 2], got " + std::to_string(fourier_terms));
  if (!(lesp_critical > 0.0)) return fail("critical LESP must be > 0, got " + num(lesp_critical));
  if (!(core_radius_factor > 0.0))
    return fail("core radius factor must be > 0, got " + num(core_radius_factor));
  if (!(shed_fraction > 0.0 && shed_fraction < 1.0))
    return fail("shed fraction must be in (0, 1), got " + num(shed_fraction));
  if (!(newborn_core_factor > 0.0))
    return fail("newborn core factor must be > 0, got " + num(newborn_core_factor));
  if (!(amalgamation_tolerance >= 0.0)) return fail("amalgamation tolerance must be >= 0");
  if (!(amalgamation_min_distance_chords >= 0.0)) return fail("amalgamation minimum distance must be >= 0");
  if (!(drop_radius_radii == 0.0 || drop_radius_radii > 2.0))
    return fail("drop radius must be 0 (never) or more than 2 rotor radii, got " + num(drop_radius_radii));
  if (min_revolutions < 2)
    return fail("minimum revolutions must be >= 2, got " + std::to_string(min_revolutions));
  if (max_revolutions < min_revolutions)
    return fail("maximum revolutions must be >= minimum revolutions, got " + std::to_string(max_revolutions));
  if (!(periodicity_tolerance > 0.0)) return fail("periodicity tolerance must be > 0");
  if (harmonic_count < 1) return fail("harmonic count must be >= 1");
  if (vibration_harmonic_count < 1) return fail("vibration harmonic count must be >= 1");
  if (average_revolutions < 1)
    return fail("averaged revolutions must be >= 1, got " + std::to_string(average_revolutions));
  if (!(standard_error_tolerance > 0.0))
    return fail("standard error tolerance must be > 0, got " + num(standard_error_tolerance));
  if (transient_revolutions < 0)
    return fail("transient revolutions must be >= 0, got " + std::to_string(transient_revolutions));
  if (periodicity == Periodicity::kStandardError && max_revolutions < transient_revolutions + 3)
    return fail("maximum revolutions must be at least transient revolutions + 3 (the standard error needs 3 "
                "averaged revolutions), got " +
                std::to_string(max_revolutions) + " with " + std::to_string(transient_revolutions) +
                " transient");
  if (snapshot_count < 0 || snapshot_count > steps_per_revolution)
    return fail("snapshot count must be in [0, steps per revolution], got " + std::to_string(snapshot_count));
  std::string s;
  if (!summation.IsValid(&s)) return fail(s);
  return true;
}

VortexRotorResult run_vortex_rotor(const RotorGeometry& g, const AirProperties& air, double rpm,
                                   const PitchSchedule& schedule, const VortexRotorOptions& o) {
  if (!o.IsValid(nullptr) || !(rpm > 0.0) || !std::isfinite(rpm) || !g.IsValid(nullptr))
    return run_vortex_rotor(g, air, rpm, BladePitch{}, o);  // throws, naming the field
  const int nb = g.blade_count, n = o.steps_per_revolution;
  // Every azimuth the blades visit, checked once so that a schedule the linkage cannot reach fails
  // before the march (GeometryError, with the reachable range).
  for (int j = 0; j < n; ++j) (void)schedule(2.0 * kPi * j / n);
  return run_vortex_rotor(
      g, air, rpm,
      [&](int q, int j) {
        return schedule(2.0 * kPi * (static_cast<double>(j) / n + static_cast<double>(q) / nb));
      },
      o);
}

VortexRotorResult run_vortex_rotor(const RotorGeometry& g, const AirProperties& air, double rpm,
                                   const BladePitch& pitch, const VortexRotorOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!g.IsValid(&why)) throw std::invalid_argument("rotor: " + why);
  if (!air.IsValid(&why)) throw std::invalid_argument("air: " + why);
  if (!(rpm > 0.0) || !std::isfinite(rpm)) throw std::invalid_argument("rpm must be > 0, got " + num(rpm));
  if (!o.IsValid(&why)) throw std::invalid_argument("vortex options: " + why);

  const int nb = g.blade_count, n = o.steps_per_revolution;
  const double omega = 2.0 * kPi * rpm / 60.0, R = g.radius_m, c = g.chord_m, S = g.span_m;
  const double dt = 2.0 * kPi / (omega * n);
  const double rho = air.density_kg_m3();
  if (!pitch) throw std::invalid_argument("vortex rotor: no pitch given");

  LdvmOptions lo;
  lo.time_step_s = dt;
  lo.reference_speed_m_s = omega * R;
  lo.density_kg_m3 = rho;
  lo.free_stream_m_s = o.free_stream_m_s;
  lo.chord_points = o.chord_points;
  lo.fourier_terms = o.fourier_terms;
  lo.leading_edge_shedding = o.leading_edge_shedding;
  lo.start_vortex_at_infinity = o.start_vortex_at_infinity;
  lo.lesp_critical = o.lesp_critical;
  lo.core_radius_m = o.core_radius_factor * omega * R * dt;
  lo.shed_fraction = o.shed_fraction;
  lo.newborn_core_factor = o.newborn_core_factor;
  lo.amalgamation_tolerance = o.amalgamation_tolerance;
  lo.amalgamation_min_distance_m = o.amalgamation_min_distance_chords * c;
  lo.protected_circle = true;
  lo.protected_centre_m = {0.0, 0.0};
  lo.protected_radius_m = R;
  lo.drop_radius_m = o.drop_radius_radii * R;
  lo.summation = o.summation;
  std::vector<PlateGeometry> plates(
      nb, PlateGeometry{c, g.pitch_axis_chord_fraction, o.finite_span ? S / c : 0.0});
  LdvmSolver solver(plates, lo);

  VortexRotorResult r;
  r.omega_rad_s = omega, r.tip_speed_m_s = omega * R, r.density_kg_m3 = rho, r.time_step_s = dt;
  r.core_radius_m = lo.core_radius_m;
  const double force_ref = rho * g.planform_area_m2() * (omega * R) * (omega * R);
  const double torque_ref = force_ref * R;

  r.blades.assign(nb, {});
  for (auto& b : r.blades) {
    for (auto* v : {&b.psi_rad, &b.theta_rad, &b.normal_n, &b.chordwise_n, &b.fx_n, &b.fy_n, &b.moment_n_m,
                    &b.circulation_m2_s, &b.a0, &b.a1, &b.a2, &b.a3})
      v->assign(n, 0.0);
    b.lev.assign(n, 0);
  }
  for (auto* v :
       {&r.hub.psi_rad, &r.hub.fx_n, &r.hub.fy_n, &r.hub.torque_n_m, &r.hub.ctx, &r.hub.cty, &r.hub.cq})
    v->assign(n, 0.0);
  for (int j = 0; j < n; ++j) r.hub.psi_rad[j] = 2.0 * kPi * j / n;
  std::vector<int> frame_steps;
  for (int k = 0; k < o.snapshot_count; ++k)
    frame_steps.push_back(static_cast<int>((static_cast<long>(k) * n) / o.snapshot_count));
  std::vector<FlowSnapshot> frames(o.snapshot_count);

  const TrigTable trig(n);
  const bool by_standard_error = o.periodicity == VortexRotorOptions::Periodicity::kStandardError;
  r.convergence.criterion = by_standard_error ? "standard_error" : "change";
  // The revolutions of the phase average: kChange the last average_revolutions, kStandardError every
  // one after the transient. Their histories, signatures and mean C_T.
  const std::size_t window =
      by_standard_error ? static_cast<std::size_t>(o.max_revolutions) : static_cast<std::size_t>(o.average_revolutions);
  std::vector<double> previous;
  std::deque<std::pair<std::vector<VortexBladeHistory>, VortexHubHistory>> recent;  // for the phase average
  std::deque<std::vector<double>> recent_signatures;
  std::deque<double> recent_ct;
  const int passage = nb <= o.harmonic_count ? nb : 0;  // the blade-passage harmonic in the signature
  std::vector<PlateMotion> motion(nb);
  std::vector<double> psi_q(nb), theta_q(nb);
  Vec2 impulse_start = solver.impulse(), drag_sum;
  for (int rev = 1; rev <= o.max_revolutions; ++rev) {
    if (o.on_revolution) o.on_revolution(rev - 1, o.max_revolutions);
    impulse_start = solver.impulse();
    drag_sum = {0.0, 0.0};
    for (int s = 1; s <= n; ++s) {
      const long step = static_cast<long>(rev - 1) * n + s;
      const double t = step * dt;
      const int j = s % n;  // sample index: blade 1 at 2 pi j / n
      for (int q = 0; q < nb; ++q) {
        const double psi = 2.0 * kPi * (static_cast<double>(j) / n + static_cast<double>(q) / nb);
        const PitchState<double> ps = pitch(q, j);
        const double cp = std::cos(psi), sp = std::sin(psi);
        motion[q].pivot_m = {R * cp, R * sp};
        motion[q].pivot_velocity_m_s = {-omega * R * sp, omega * R * cp};
        motion[q].chord_angle_rad = psi + 0.5 * kPi - ps.theta;
        motion[q].chord_angle_rate_rad_s = omega - omega * ps.dtheta_dpsi;
        psi_q[q] = psi, theta_q[q] = ps.theta;
      }
      solver.advance(motion);
      const CirculationBudget cb = solver.circulation();
      r.convergence.kelvin_residual_max = std::max(r.convergence.kelvin_residual_max, std::abs(cb.total()));
      r.wake.max_free_vortices = std::max(r.wake.max_free_vortices, solver.free_vortex_count());
      double fx = 0, fy = 0, qz = 0;
      for (int q = 0; q < nb; ++q) {
        const PlateLoads& l = solver.loads()[q];
        VortexBladeHistory& b = r.blades[q];
        const Vec2 f{l.force_n_per_m.x * S, l.force_n_per_m.y * S};
        b.psi_rad[j] = std::remainder(psi_q[q], 2.0 * kPi);
        if (b.psi_rad[j] < 0) b.psi_rad[j] += 2.0 * kPi;
        b.theta_rad[j] = theta_q[q];
        b.normal_n[j] = l.normal_n_per_m * S, b.chordwise_n[j] = l.chordwise_n_per_m * S;
        b.fx_n[j] = f.x, b.fy_n[j] = f.y;
        b.moment_n_m[j] = l.moment_n * S;
        b.circulation_m2_s[j] = l.bound_circulation_m2_s;
        b.a0[j] = l.a[0], b.a1[j] = l.a[1], b.a2[j] = l.a[2], b.a3[j] = l.a[3];
        b.lev[j] = l.lev ? 1 : 0;
        fx += f.x, fy += f.y;
        drag_sum.x -= l.induced_drag_n_per_m * S * (std::cos(motion[q].chord_angle_rad));
        drag_sum.y -= l.induced_drag_n_per_m * S * (std::sin(motion[q].chord_angle_rad));
        qz += motion[q].pivot_m.x * f.y - motion[q].pivot_m.y * f.x - b.moment_n_m[j];
      }
      r.hub.fx_n[j] = fx, r.hub.fy_n[j] = fy, r.hub.torque_n_m[j] = qz;
      r.hub.ctx[j] = fx / force_ref, r.hub.cty[j] = fy / force_ref, r.hub.cq[j] = qz / torque_ref;
      for (int k = 0; k < o.snapshot_count; ++k) {
        if (frame_steps[k] != j) continue;
        FlowSnapshot& fs = frames[k];
        fs.time_s = t, fs.psi_rad = 2.0 * kPi * j / n, fs.rotor_radius_m = R;
        fs.blades = solver.plate_edges();
        fs.pivots.clear();
        for (const PlateMotion& m : motion) fs.pivots.push_back(m.pivot_m);
        fs.vortices = solver.free_vortices();
      }
    }
    r.steps = static_cast<long>(rev) * n;
    r.convergence.revolutions = rev;
    {
      const Vec2 p1 = solver.impulse();
      const double period = n * dt;
      r.convergence.impulse_force_n = {-S * (p1.x - impulse_start.x) / period,
                                       -S * (p1.y - impulse_start.y) / period};
      r.convergence.induced_drag_force_n = {drag_sum.x / n, drag_sum.y / n};
    }
    r.convergence.per_revolution.push_back(revolution_loads(r.hub.ctx, r.hub.cty, o.harmonic_count, trig));
    const VortexRevolutionLoads& loads = r.convergence.per_revolution.back();
    const double ct = std::hypot(loads.ctx, loads.cty);
    r.convergence.ct_per_revolution.push_back(ct);
    std::vector<double> sig = signature(loads);
    if (!by_standard_error || rev > o.transient_revolutions) {
      recent.emplace_back(r.blades, r.hub);
      recent_signatures.push_back(sig);
      recent_ct.push_back(ct);
      if (recent.size() > window) recent.pop_front(), recent_signatures.pop_front(), recent_ct.pop_front();
      r.convergence.first_averaged_revolution = rev + 1 - static_cast<int>(recent.size());
      double se_max = 0.0;
      if (recent_signatures.size() >= 2) {
        double lag1 = 0.0;
        const std::vector<double> se = standard_errors(recent_signatures, &lag1);
        r.convergence.lag1_correlation = lag1;
        se_max = *std::max_element(se.begin(), se.end());
        r.convergence.standard_error_blade_passage = 0.0;
        if (passage > 0) {
          const std::size_t hx = 2 + 2 * (passage - 1), hy = hx + 2 * o.harmonic_count;
          r.convergence.standard_error_blade_passage = std::max({se[hx], se[hx + 1], se[hy], se[hy + 1]});
        }
        std::deque<std::vector<double>> cts;
        for (double c : recent_ct) cts.push_back({c});
        r.convergence.standard_error_ct = standard_errors(cts, nullptr)[0];
      }
      r.convergence.standard_error = se_max;
      r.convergence.standard_error_per_revolution.push_back(se_max);
    }
    if (!previous.empty()) {
      double change = 0.0;
      for (std::size_t i = 0; i < sig.size(); ++i) change = std::max(change, std::abs(sig[i] - previous[i]));
      r.convergence.change_per_revolution.push_back(change);
      r.convergence.last_change = change;
      const bool settled = by_standard_error ? recent_signatures.size() >= 3 &&
                                                   r.convergence.standard_error < o.standard_error_tolerance
                                             : change < o.periodicity_tolerance;
      if (rev >= o.min_revolutions && settled) {
        r.convergence.converged = true;
        break;
      }
    }
    previous = std::move(sig);
  }

  // Phase average over the last revolutions (leading-edge flags: the last revolution's).
  r.convergence.averaged_revolutions = static_cast<int>(recent.size());
  if (recent.size() > 1) {
    const double w = 1.0 / static_cast<double>(recent.size());
    auto average = [&](auto member_of) {
      std::vector<double>& out = member_of(recent.back());
      std::vector<double> sum(out.size(), 0.0);
      for (auto& rv : recent) {
        const std::vector<double>& v = member_of(rv);
        for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += w * v[j];
      }
      return sum;
    };
    for (int q = 0; q < nb; ++q) {
      VortexBladeHistory& b = r.blades[q];
      using Rv = std::pair<std::vector<VortexBladeHistory>, VortexHubHistory>;
      b.normal_n = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].normal_n; });
      b.chordwise_n = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].chordwise_n; });
      b.fx_n = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].fx_n; });
      b.fy_n = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].fy_n; });
      b.moment_n_m = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].moment_n_m; });
      b.circulation_m2_s =
          average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].circulation_m2_s; });
      b.a0 = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].a0; });
      b.a1 = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].a1; });
      b.a2 = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].a2; });
      b.a3 = average([q](Rv& rv) -> std::vector<double>& { return rv.first[q].a3; });
    }
    using Rv = std::pair<std::vector<VortexBladeHistory>, VortexHubHistory>;
    r.hub.fx_n = average([](Rv& rv) -> std::vector<double>& { return rv.second.fx_n; });
    r.hub.fy_n = average([](Rv& rv) -> std::vector<double>& { return rv.second.fy_n; });
    r.hub.torque_n_m = average([](Rv& rv) -> std::vector<double>& { return rv.second.torque_n_m; });
    r.hub.ctx = average([](Rv& rv) -> std::vector<double>& { return rv.second.ctx; });
    r.hub.cty = average([](Rv& rv) -> std::vector<double>& { return rv.second.cty; });
    r.hub.cq = average([](Rv& rv) -> std::vector<double>& { return rv.second.cq; });
  }

  // Mean loads and harmonics of the reported revolution.
  MeanLoads& m = r.mean;
  for (int j = 0; j < n; ++j)
    m.fx_n += r.hub.fx_n[j], m.fy_n += r.hub.fy_n[j], m.torque_n_m += r.hub.torque_n_m[j];
  m.fx_n /= n, m.fy_n /= n, m.torque_n_m /= n;
  m.thrust_n = std::hypot(m.fx_n, m.fy_n);
  m.thrust_direction_rad = std::atan2(m.fy_n, m.fx_n);
  m.ctx = m.fx_n / force_ref, m.cty = m.fy_n / force_ref, m.ct = m.thrust_n / force_ref;
  m.cq = m.torque_n_m / torque_ref;
  m.aero_power_w = -omega * m.torque_n_m;
  m.power_w = m.aero_power_w;
  m.torque_n_m = -m.torque_n_m;  // shaft torque required, positive driving (MeanLoads' convention)
  m.cp = m.power_w / (force_ref * omega * R);
  m.power_loading_n_per_w = m.power_w > 0 ? m.thrust_n / m.power_w : 0.0;
  m.disc_loading_n_per_m2 = m.thrust_n / g.planform_area_m2();
  const int count = std::max(o.harmonic_count, o.vibration_harmonic_count * nb);
  r.ctx = fourier(r.hub.ctx, count, trig);
  r.cty = fourier(r.hub.cty, count, trig);
  r.cq = fourier(r.hub.cq, count, trig);
  for (int k = 1; k <= o.vibration_harmonic_count; ++k) {
    const int h = k * nb;
    const std::string s = std::to_string(h);
    const Harmonic& hx = r.ctx[h - 1];
    const Harmonic& hy = r.cty[h - 1];
    r.vibration.labels.insert(r.vibration.labels.end(),
                              {"ctx_s_" + s, "ctx_c_" + s, "cty_s_" + s, "cty_c_" + s});
    r.vibration.z.insert(r.vibration.z.end(), {hx.sine, hx.cosine, hy.sine, hy.cosine});
  }
  for (double z : r.vibration.z) r.vibration.j += z * z;
  r.vibration.v = std::sqrt(r.vibration.j);

  const WakeStatistics& ws = solver.statistics();
  r.wake.free_vortices = solver.free_vortex_count();
  r.wake.merged = ws.merged, r.wake.dropped = ws.dropped;
  r.wake.dropped_circulation_m2_s = solver.circulation().dropped;
  r.wake.max_coupling_sweeps = ws.max_sweeps;
  r.wake.coupling_converged = ws.sweeps_converged;
  // Frames in azimuth order, the reported revolution's.
  r.snapshots = std::move(frames);
  r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace cyclo::rotor::vortex
