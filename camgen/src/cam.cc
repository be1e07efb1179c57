// The cam: options, the three stages (layout, checks, solid) and the result (cam.h).
#include "cyclo/camgen/cam.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "internal.h"

namespace cyclo::camgen {
namespace {

using detail::fmt;
using rotor::kPi;

/// Area the rectangular notch {x >= Ro - d, |y| <= h} removes from the disc of radius Ro.
double notch_area(double ro, double d, double h) {
  auto prim = [ro](double y) { return 0.5 * (y * std::sqrt(ro * ro - y * y) + ro * ro * std::asin(y / ro)); };
  return 2.0 * prim(h) - 2.0 * h * (ro - d);
}

}  // namespace

namespace detail {

void build_solid(const CamOptions& o, const CamLayout& l, CamResult* res) {
  const CamGeometry& g = res->geometry;
  const double plate_area = kPi * l.ro_edge * l.ro_edge -
                            (l.notch_fits ? notch_area(l.ro_edge, o.notch_depth_mm, l.hn) : 0.0) -
                            kPi * l.rb * l.rb - l.nb * kPi * l.rh * l.rh;
  const double pocket_area = 2.0 * l.w * g.centreline_length_mm;  // exact for an offset band without cusps
  std::string why_mesh;
  MeshReport& mr = res->mesh_report;
  if (build_mesh(g, &res->mesh, &why_mesh)) {
    mr = inspect_mesh(res->mesh);
  } else {
    res->mesh = {};
    mr.built = false;
    mr.message = why_mesh;
  }
  mr.analytic_volume_mm3 = plate_area * o.plate_thickness_mm - pocket_area * o.groove_depth_mm;
  res->checks.push_back(make_check(
      {.name = "solid_valid", .value = mr.ok() ? 1.0 : 0.0, .unit = "bool", .bound = Bound::kAtLeast, .limit = 1,
       .where = mr.ok() ? fmt("closed, 2-manifold, outward, no self-intersection; %.0f triangles, volume %.1f mm^3",
                              double(mr.triangle_count), mr.volume_mm3)
                        : mr.message,
       .advice_fail = "fix the failed geometry checks above: the outlines overlap"}));
}

}  // namespace detail

const char* to_string(Severity s) {
  switch (s) {
    case Severity::kOk: return "ok";
    case Severity::kInfo: return "info";
    case Severity::kWarning: return "warning";
    case Severity::kError: return "error";
  }
  return "?";
}

rotor::Validation CamOptions::validate() const {
  using rotor::FieldIssue;
  using rotor::quote;
  const auto fail = [](std::vector<std::string> path, std::string expected, double got, std::string message,
                       rotor::Violation kind = rotor::Violation::kOutOfRange) {
    return FieldIssue{std::move(path), std::move(expected), quote(got), std::move(message), kind};
  };
  if (!(bearing_od_mm > 0)) return fail({"bearing_od_mm"}, "a number > 0 (mm)", bearing_od_mm, "bearing OD must be > 0 mm");
  if (!(clearance_mm >= 0)) return fail({"clearance_mm"}, "a number >= 0 (mm)", clearance_mm, "clearance must be >= 0 mm");
  if (!(plate_thickness_mm > 0))
    return fail({"plate_thickness_mm"}, "a number > 0 (mm)", plate_thickness_mm, "plate thickness must be > 0 mm");
  if (!(groove_depth_mm > 0 && groove_depth_mm < plate_thickness_mm)) {
    return fail({"groove_depth_mm"}, "a groove shallower than the plate thickness " + quote(plate_thickness_mm) + " mm (and > 0)",
                groove_depth_mm, fmt("groove depth must lie in (0, plate thickness %.3g) mm", plate_thickness_mm));
  }
  if (!(min_wall_mm > 0)) return fail({"min_wall_mm"}, "a number > 0 (mm)", min_wall_mm, "minimum wall must be > 0 mm");
  if (!(chord_tolerance_mm >= 1e-4 && chord_tolerance_mm <= 1.0))
    return fail({"chord_tolerance_mm"}, "a number in [0.0001, 1] (mm)", chord_tolerance_mm, "chord tolerance must lie in [1e-4, 1] mm");
  if (!(pressure_angle_limit_deg > 0 && pressure_angle_limit_deg < 90))
    return fail({"pressure_angle_limit_deg"}, "a number in (0, 90) (deg)", pressure_angle_limit_deg,
                "pressure-angle limit must lie in (0, 90) deg");
  if (!(pressure_angle_warning_deg > 0 && pressure_angle_warning_deg <= pressure_angle_limit_deg)) {
    return fail({"pressure_angle_warning_deg"}, "a number in (0, pressure_angle_limit_deg] (deg)", pressure_angle_warning_deg,
                "pressure-angle warning must lie in (0, limit] deg");
  }
  if (outer_diameter_mm && !(*outer_diameter_mm > 0))
    return fail({"outer_diameter_mm"}, "a number > 0 (mm)", *outer_diameter_mm, "outer diameter must be > 0 mm");
  if (bore_diameter_mm && !(*bore_diameter_mm > 0))
    return fail({"bore_diameter_mm"}, "a number > 0 (mm)", *bore_diameter_mm, "bore diameter must be > 0 mm");
  if (outer_diameter_mm && bore_diameter_mm && !(*bore_diameter_mm < *outer_diameter_mm)) {
    return fail({"bore_diameter_mm"}, "a bore smaller than the outer diameter " + quote(*outer_diameter_mm) + " mm",
                *bore_diameter_mm, "bore diameter must be smaller than the outer diameter", rotor::Violation::kConflict);
  }
  if (bolts.count < 0) return fail({"bolts", "count"}, "an integer >= 0", bolts.count, "bolt count must be >= 0");
  if (bolts.count > 0 && !(bolts.diameter_mm > 0))
    return fail({"bolts", "diameter_mm"}, "a number > 0 (mm)", bolts.diameter_mm, "bolt hole diameter must be > 0 mm");
  if (bolts.pitch_circle_mm && !(*bolts.pitch_circle_mm > 0))
    return fail({"bolts", "pitch_circle_mm"}, "a number > 0 (mm)", *bolts.pitch_circle_mm, "bolt pitch circle must be > 0 mm");
  if (!(notch_width_mm > 0)) return fail({"notch_width_mm"}, "a number > 0 (mm)", notch_width_mm, "notch width and depth must be > 0 mm");
  if (!(notch_depth_mm > 0)) return fail({"notch_depth_mm"}, "a number > 0 (mm)", notch_depth_mm, "notch width and depth must be > 0 mm");
  return std::nullopt;
}

bool CamOptions::IsValid(std::string* why) const {
  const rotor::Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

bool CamResult::passed() const {
  return std::none_of(checks.begin(), checks.end(), [](const Check& c) { return c.severity == Severity::kError; });
}

std::vector<const Check*> CamResult::failures() const {
  std::vector<const Check*> out;
  for (const Check& c : checks)
    if (c.severity == Severity::kError) out.push_back(&c);
  return out;
}

CamResult generate_cam(const rotor::PitchSchedule& schedule, const CamOptions& o, double rpm) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("cam options: " + why);
  CamResult res;
  const detail::CamLayout layout = detail::layout_cam(schedule, o, &res.geometry);
  detail::check_cam(schedule, o, rpm, layout, &res);
  detail::build_solid(o, layout, &res);
  return res;
}

}  // namespace cyclo::camgen
