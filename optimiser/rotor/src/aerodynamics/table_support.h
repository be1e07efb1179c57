// What the two table aerodynamics models ("quasi_steady_table", "dynamic_stall") share (MODEL.md 11.1):
// the aerofoil a case names, the Reynolds number of a sample, the table's lift slope for the lifting-line
// scale, the flow-curvature split of the angle, the moment transfer to the pitch axis and the stall summary.
//
//   Re       = rho V c / mu per sample, or rotor.aerofoil_reynolds when the case fixes it
//   a0(Re)   = the fitted zero-lift slope of each table with a positive one (PolarProperties), linear in
//              log Re between them, the nearest outside their range (a table with a non-positive fitted
//              slope, the default 10,000 one, is skipped: it has no attached lift to scale)
//   s        = a / a0 = 1 / (1 + a0 / (pi AR))     (lifting line: alpha_2D = s alpha, MODEL 11.1)
//   alpha_c  = flow.alpha_curvature when table_angle is virtual_camber, else 0; the table is read at
//              alpha - alpha_c and the attached lift gains a0 s alpha_c (its zero-lift angle moves by -alpha_c)
//   C_M,p    = C_M,c/4 + (x_p - 1/4) (C_L cos(alpha) + C_D sin(alpha))   (the normal force acts at the
//              quarter chord; the chordwise force passes through the pitch axis)
#pragma once

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cyclo/rotor/aerodynamics.h"
#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/jet.h"

namespace cyclo::rotor::table_support {

/// The case's aerofoil: rotor.aerofoil, or the default NACA 0018 when none is given (one shared pointer for
/// the whole process, so the cache below recognises it).
inline std::shared_ptr<const Aerofoil> aerofoil_of(const ModelContext& ctx) {
  const auto& a = ctx.performance_case.rotor.aerofoil;
  if (a) return a;
  static const std::shared_ptr<const Aerofoil> d(&default_aerofoil(), [](const Aerofoil*) {});
  return d;
}

/// What the table models derive from an aerofoil (a validated lookup, separation tables, a dynamic-stall
/// model), built once and shared: RotorModel builds its models for six scalar types, and sweeps and campaigns
/// build many RotorModels on one case. `make` builds the object for `key`; objects are shared while any
/// model holds them and are rebuilt once every holder is gone or the aerofoil itself is (entries keep the
/// aerofoil only weakly, so an address reused by another aerofoil never matches). Thread-safe.
template <class Object, class Key>
class SharedDerived {
 public:
  template <class Make>
  std::shared_ptr<const Object> get(const std::shared_ptr<const Aerofoil>& foil, const Key& key, Make make) {
    std::lock_guard lock(mutex_);
    std::shared_ptr<const Object> found;
    std::erase_if(entries_, [&](const Entry& e) {
      std::shared_ptr<const Object> o = e.object.lock();
      if (!o || e.foil.expired()) return true;
      if (!found && e.foil.lock() == foil && e.key == key) found = std::move(o);
      return false;
    });
    if (found) return found;
    std::shared_ptr<const Object> made = make();
    entries_.push_back({foil, key, made});
    return made;
  }

 private:
  struct Entry {
    std::weak_ptr<const Aerofoil> foil;
    Key key;
    std::weak_ptr<const Object> object;
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

/// Constants a table model copies from its context.
struct TableSetup {
  double chord_m = 0.0, aspect_ratio = 0.0;
  double density_over_viscosity = 0.0;  ///< rho / mu (s / m^2)
  bool fixed_reynolds = false;
  double reynolds = 0.0;                ///< when fixed
  bool virtual_camber = true;
  bool indicial = true, apparent_mass = true;
  double moment_arm = 0.0;              ///< x_p - 1/4 (chords)
  double d_ac_m = 0.0;                  ///< pitch axis to quarter chord along the chord, (1/4 - x_p) c

  static TableSetup of(const ModelContext& ctx) {
    const PerformanceCase& pc = ctx.performance_case;
    TableSetup s;
    s.chord_m = pc.rotor.chord_m;
    s.aspect_ratio = pc.rotor.aspect_ratio();
    s.density_over_viscosity = ctx.density_kg_m3 / pc.air.viscosity_pa_s;
    s.fixed_reynolds = pc.rotor.aerofoil_reynolds.has_value();
    s.reynolds = pc.rotor.aerofoil_reynolds.value_or(0.0);
    s.virtual_camber = pc.model.table_angle == TableAngle::kVirtualCamber;
    s.indicial = pc.model.aero == AeroModel::kIndicial;
    s.apparent_mass = pc.model.apparent_mass;
    s.moment_arm = pc.rotor.pitch_axis_chord_fraction - 0.25;
    s.d_ac_m = (0.25 - pc.rotor.pitch_axis_chord_fraction) * pc.rotor.chord_m;
    return s;
  }

  template <typename T>
  T reynolds_at(const T& speed) const {
    if (fixed_reynolds) return T(reynolds);
    return speed * (density_over_viscosity * chord_m);
  }
  /// s = 1 / (1 + a0 / (pi AR)).
  template <typename T>
  T lifting_line(const T& a0) const {
    return 1.0 / (1.0 + a0 / (kPi * aspect_ratio));
  }
};

/// a0(Re) over the tables with a positive fitted lift slope (see the top). 0 when none has one.
class LiftSlope {
 public:
  explicit LiftSlope(const AerofoilLookup& t) {
    for (std::size_t i = 0; i < t.table_count(); ++i) {
      const PolarProperties& p = t.properties(i);
      if (p.lift_slope_per_rad > 0.0) log_re_.push_back(std::log(p.reynolds)), slope_.push_back(p.lift_slope_per_rad);
    }
  }
  template <typename T>
  T at(const T& reynolds) const {
    using std::log;
    if (slope_.empty()) return T(0.0);
    if (slope_.size() == 1) return T(slope_.front());
    return interpolate_clamped(log_re_, slope_, T(log(reynolds)));
  }

 private:
  std::vector<double> log_re_, slope_;
};

/// The quarter-chord angle of attack (for the dynamic-stall projections): w at the quarter chord, with the
/// curvature part (the frame's turn at omega) left out under virtual camber as it is from alpha.
template <typename T>
T quarter_chord_alpha(const BladeFlow<T>& f, int j, const TableSetup& s, double omega) {
  using std::atan2;
  const T& thd = f.kinematics[j].dtheta_rad_s;
  const T turn = s.virtual_camber ? T(-thd) : T(omega - thd);
  return atan2(f.w_n_pitch_axis[j] - s.d_ac_m * turn, -f.w_c_pitch_axis[j]);
}

/// Blade 1's stall summary from its separation point and table angle series (double values).
template <typename T>
StallSummary summarise_stall(const BladeFlow<T>& f, const std::vector<double>& sep, const std::vector<double>& table_alpha) {
  StallSummary s;
  s.available = true;
  const int n = f.samples;
  int separated = 0;
  for (int j = 0; j < n; ++j) {
    const double a = std::abs(value(f.alpha[j]));
    if (a > s.peak_alpha_rad) s.peak_alpha_rad = a, s.peak_alpha_at_rad = f.grid->psi[j];
    s.peak_table_alpha_rad = std::max(s.peak_table_alpha_rad, std::abs(table_alpha[j]));
    s.min_f = std::min(s.min_f, sep[j]);
    if (sep[j] < StallSummary::kSeparatedBelow) ++separated;
  }
  s.separated_fraction = static_cast<double>(separated) / n;
  auto in = [&](int j) { return sep[((j % n) + n) % n] < StallSummary::kSeparatedBelow; };
  if (separated == n) {
    s.ranges_rad.push_back({f.grid->psi[0], f.grid->psi[n - 1]});
  } else if (separated > 0) {
    int start = 0;  // a sample that is attached, so every run starts after it
    while (in(start)) ++start;
    for (int k = 1; k <= n; ++k) {
      const int j = start + k;
      if (in(j) && !in(j - 1)) {
        int e = j;
        while (in(e + 1)) ++e;
        const double two_pi = 2.0 * kPi;
        auto wrap = [&](double psi) { return psi - two_pi * std::floor(psi / two_pi); };
        s.ranges_rad.push_back({wrap(f.grid->psi[j % n]), wrap(f.grid->psi[e % n])});
        k = e - start;
      }
    }
  }
  return s;
}

/// Channel helper.
template <typename T>
TraceChannel channel(const char* name, const std::vector<T>& v) {
  TraceChannel c{name, std::vector<double>(v.size())};
  for (std::size_t j = 0; j < v.size(); ++j) c.values[j] = value(v[j]);
  return c;
}

}  // namespace cyclo::rotor::table_support
