// The groove centreline of a face cam: the locus of the pitch-pin centre (MODEL.md 9).
//
// Every blade's pin runs in one fixed groove. At rotor azimuth psi the pin centre is
//
//   P(psi) = p - t c,   p = R r(psi),   c = cos(theta) t_hat + sin(theta) r_hat,   theta = theta_s(psi)
//
// and with dr/dpsi = t_hat, dt/dpsi = -r_hat, dc/dpsi = (theta' - 1) n, dn/dpsi = (1 - theta') c
// (n = -sin(theta) t_hat + cos(theta) r_hat the chord normal) the chain rule gives, exactly,
//
//   P'  = R t_hat + t (1 - theta') n
//   P'' = -R r_hat - t theta'' n + t (1 - theta')^2 c
//
// from the schedule's analytic theta' and theta''. Curvature kappa = (P' x P'') / |P'|^3 (positive
// turning left; the locus runs counter-clockwise seen from +Z, so the left normal points inwards).
//
// For the pure eccentric schedule the locus is the circle of radius L about the eccentric point E
// (the four-bar link); harmonic inputs make it depart from that circle.
//
// The inverse: a pin centre P lies on the circle of radius t about its pivot p = R r(psi), so
//
//   cos(psi - phi) = (|P|^2 + R^2 - t^2) / (2 R |P|),  phi = atan2(P)
//
// and the pivot is the intersection ahead of the pin (counter-clockwise; p x P < 0 holds for any
// |theta| < 90 deg). Then c = (p - P) / t and theta = atan2(c . r_hat, c . t_hat).
//
// Units: metres and radians, like the rotor core.
//
//   rotor::PitchSchedule s(linkage, e, 0.0, {{3, 0.02, 0.01}});
//   auto samples = sample_centreline(s, {.chord_tolerance_m = 1e-5, .offset_m = 5.3e-3});
//   auto back = pitch_from_pin(linkage, samples[7].position_m);   // == {samples[7].psi_rad, theta}
#pragma once

#include <span>
#include <vector>

#include "cyclo/rotor/kinematics.h"

namespace cyclo::camgen {

using rotor::Vec2;

/// The centreline and its derivatives at one azimuth, with the pitch state that produced it.
struct CentrelinePoint {
  double psi_rad = 0.0;
  Vec2 position_m;        ///< P
  Vec2 tangent_m;         ///< dP/dpsi (m per rad)
  Vec2 second_m;          ///< d2P/dpsi2
  Vec2 normal;            ///< unit left normal of the tangent (points to the groove's inner side)
  Vec2 chord_normal;      ///< n: the direction the pin can move, perpendicular to the pivot-to-pin arm
  double curvature_per_m = 0.0;  ///< signed, positive turning left
  rotor::PitchState<double> pitch;
};

/// Exact evaluation at one azimuth (throws rotor::GeometryError where the linkage cannot reach).
CentrelinePoint centreline_point(const rotor::PitchSchedule& schedule, double psi_rad);

struct SamplingOptions {
  double chord_tolerance_m = 1e-5;  ///< largest distance between a chord and the exact curve
  /// The groove walls at +-offset_m are held to the same tolerance (0: the centreline only).
  double offset_m = 0.0;
  int initial_segments = 128;       ///< uniform start, so that no feature falls between samples
  int max_points = 1 << 20;
};

/// Adaptive samples psi in [0, 2 pi) (the polyline closes back to the first): each interval is
/// halved until the sagitta bound max|kappa| chord^2 / 8 (from the analytic curvature at both ends
/// and the middle) and the measured midpoint deviation of the centreline and of both walls are
/// within the tolerance.
std::vector<CentrelinePoint> sample_centreline(const rotor::PitchSchedule& schedule, const SamplingOptions& options);

/// Point on the offset curve P + offset * normal (offset > 0: towards the inside).
inline Vec2 offset_point(const CentrelinePoint& c, double offset_m) {
  return {c.position_m.x + offset_m * c.normal.x, c.position_m.y + offset_m * c.normal.y};
}

/// Pivot azimuth and pitch recovered from one pin centre.
struct RecoveredPitch {
  double psi_rad = 0.0;    ///< in [0, 2 pi)
  double theta_rad = 0.0;
  bool reachable = false;  ///< false: no pivot on the pitch circle lies at distance t from this point
};
RecoveredPitch pitch_from_pin(const rotor::EccentricLinkage& linkage, const Vec2& pin_m);

/// A sampled schedule recovered from a centreline polyline (any closed pin locus), sorted by psi.
struct RecoveredSchedule {
  std::vector<double> psi_rad;
  std::vector<double> theta_rad;
  bool complete = true;  ///< every vertex was reachable
  /// theta at any azimuth, periodic linear interpolation between the recovered samples.
  double operator()(double psi_rad) const;
};
RecoveredSchedule schedule_from_centreline(const rotor::EccentricLinkage& linkage, std::span<const Vec2> centreline_m);

/// Arc length of the exact centreline (Gauss-Legendre on |P'|, converged far below the chord tolerance).
double centreline_length_m(const rotor::PitchSchedule& schedule);

}  // namespace cyclo::camgen
