// A face cam for a pitch schedule: groove, plate, manufacturability checks and a solid mesh.
//
//   rotor::EccentricLinkage linkage(rotor::RotorGeometry{});
//   rotor::PitchSchedule s(linkage, linkage.eccentricity_for_peak(40 * rotor::kRadPerDeg), 0.0);
//   CamOptions o;                         // 623 bearing, SLS PA12 defaults
//   CamResult cam = generate_cam(s, o, 600.0);
//   if (!cam.passed()) for (const Check* c : cam.failures()) std::puts(c->advice.c_str());
//   std::string stl = stl_binary(cam.mesh, "cam");   // export.h
//
// Frame and units. Millimetres throughout (the schedule itself is SI). The XY frame is MODEL.md 1's,
// seen from +Z; the plate spans 0 <= z <= plate thickness and the grooved face is z = thickness, with
// the rotor on its +Z side. The index notch is cut into the outer edge on the +X axis, the psi = 0
// datum. Every closed polyline is counter-clockwise and does not repeat its first vertex.
//
// Groove. The walls are the centreline offset by +-w, w = bearing OD / 2 + clearance; the inner wall
// is the offset towards the axis. The centreline and both walls are sampled at the same azimuths so
// that each chord is within the chord tolerance of its exact curve.
//
// Plate (defaults). Unless given, the bore is the smallest inner-wall radius less the minimum wall
// (rounded down to 0.1 mm), the bolt pitch circle lies outside the groove with a land of
// max(min wall, hole diameter / 2) between hole and groove, and the outer edge a land as wide again
// beyond the holes (rounded up to 0.1 mm). The holes sit half a pitch off the notch.
//
// Checks never throw: a failed check is a result (severity kError) carrying what to change.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cyclo/rotor/validation.h"
#include "cyclo/rotor/kinematics.h"

namespace cyclo::camgen {

struct Point2 {
  double x = 0.0, y = 0.0;
};

struct BoltPattern {
  int count = 6;                          ///< 0: no holes
  double diameter_mm = 3.4;               ///< M3 clearance (ISO 273 medium)
  std::optional<double> pitch_circle_mm;  ///< diameter; default outside the groove (see above)
};

struct CamOptions {
  double bearing_od_mm = 10.0;        ///< 623 miniature bearing (3 x 10 x 4 mm) on the pitch pin
  double clearance_mm = 0.3;          ///< running clearance per side, SLS PA12 practice
  double groove_depth_mm = 5.0;
  double plate_thickness_mm = 10.0;
  std::optional<double> outer_diameter_mm;
  std::optional<double> bore_diameter_mm;
  BoltPattern bolts;
  double min_wall_mm = 1.5;           ///< thinnest wall SLS PA12 builds reliably
  double chord_tolerance_mm = 0.01;
  double pressure_angle_limit_deg = 65.0;
  double pressure_angle_warning_deg = 45.0;
  double notch_width_mm = 3.0;        ///< index notch at psi = 0
  double notch_depth_mm = 2.0;

  /// The first field no part can have (negative sizes, a pocket through the plate...), by its path from the
  /// options ("groove_depth_mm", "bolts.diameter_mm"; cyclo/rotor/validation.h).
  rotor::Validation validate() const;
  /// False with validate()'s message.
  bool IsValid(std::string* why) const;
};

/// A closed polyline, counter-clockwise, millimetres.
struct Polyline {
  std::vector<Point2> points;
};

/// Triangles counter-clockwise seen from outside the solid (outward normals), millimetres.
struct TriangleMesh {
  std::vector<std::array<double, 3>> vertices_mm;
  std::vector<std::array<int, 3>> triangles;
};

/// What an independent inspection of the mesh found (CGAL Polygon_mesh_processing).
struct MeshReport {
  bool built = false;            ///< false when outlines cross (only a failed draft gets here)
  std::string message;
  bool two_manifold = false;     ///< every edge shared by exactly two triangles, manifold vertices
  bool closed = false;
  bool outward_oriented = false;
  bool self_intersecting = true;
  double volume_mm3 = 0.0;
  double analytic_volume_mm3 = 0.0;  ///< plate - holes - notch - pocket, from the exact curves
  std::size_t vertex_count = 0, triangle_count = 0;
  bool ok() const { return built && two_manifold && closed && outward_oriented && !self_intersecting; }
};

MeshReport inspect_mesh(const TriangleMesh& mesh);

struct CamGeometry {
  double groove_half_width_mm = 0.0;  ///< w = bearing OD / 2 + clearance
  double groove_depth_mm = 0.0;
  double plate_thickness_mm = 0.0;
  double outer_diameter_mm = 0.0;
  double bore_diameter_mm = 0.0;
  double bolt_pitch_circle_mm = 0.0;
  int bolt_count = 0;
  double bolt_diameter_mm = 0.0;
  double notch_width_mm = 0.0, notch_depth_mm = 0.0;
  double chord_tolerance_mm = 0.0;
  Point2 eccentric_mm;        ///< E: centre of the baseline (four-bar) circle
  double link_length_mm = 0.0;  ///< L: its radius
  double centreline_length_mm = 0.0;  ///< exact arc length

  Polyline centreline, inner_wall, outer_wall;  ///< sampled at the same azimuths
  std::vector<double> psi_rad;                  ///< rotor azimuth of each of those vertices
  std::vector<double> departure_mm;             ///< |P - E| - L at each vertex
  Polyline outline;                             ///< outer edge with the notch
  Polyline notch;                               ///< the region the notch removes
  Polyline bore;
  std::vector<Polyline> holes;
  std::vector<Point2> hole_centres;
};

enum class Severity { kOk, kInfo, kWarning, kError };
const char* to_string(Severity s);

/// One manufacturability check. margin > 0 is on the safe side (value - limit for a minimum,
/// limit - value for a maximum); informational figures have no limit.
struct Check {
  std::string name;
  double value = 0.0;
  std::optional<double> limit;
  double margin = 0.0;
  std::string unit;
  bool passed = true;
  Severity severity = Severity::kOk;
  std::string where;                   ///< where the governing value occurs
  std::optional<double> azimuth_deg;   ///< rotor azimuth psi of it, when it belongs to the groove
  std::string advice;                  ///< what to change (empty when nothing needs changing)
};

struct PitchFigures {
  double peak_deg = 0, peak_azimuth_deg = 0, trough_deg = 0, trough_azimuth_deg = 0;
  double max_rate_deg_per_deg = 0, max_rate_azimuth_deg = 0;  ///< |dtheta/dpsi|
  double max_rate_deg_s = 0;                                  ///< at the given rpm
  double max_pressure_angle_deg = 0, max_pressure_angle_azimuth_deg = 0;
  double pin_load_factor = 1.0;                               ///< 1 / cos(max pressure angle)
  double min_radius_of_curvature_mm = 0, min_radius_azimuth_deg = 0;
};

struct CamResult {
  CamGeometry geometry;
  PitchFigures figures;
  std::vector<Check> checks;
  TriangleMesh mesh;
  MeshReport mesh_report;
  bool passed() const;                      ///< no check has severity kError
  std::vector<const Check*> failures() const;
};

/// Builds the cam for a schedule. Throws std::invalid_argument when !options.IsValid(), and
/// rotor::GeometryError where the linkage cannot reach; everything else is reported in checks.
/// rpm only scales the pitch rate figure (deg/s).
CamResult generate_cam(const rotor::PitchSchedule& schedule, const CamOptions& options, double rpm);

}  // namespace cyclo::camgen
