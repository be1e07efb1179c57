#include "commands.h"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "cyclo/api/cam.h"
#include "cyclo/api/performance.h"

namespace cyclo::cli {

namespace {

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// `cyclo cam`: writes the artifacts into --out DIR and returns the manifest. A cam that fails its
/// checks leaves DIR/checks.json and prints the check report before the error document.
api::json run_cam_command(const api::json& req, const Options& opt) {
  const std::filesystem::path dir(opt.out_dir);
  std::filesystem::create_directories(dir);
  try {
    const api::CamArtifacts a = api::run_cam(req);
    write_file(dir / "cam.stl", a.stl);
    write_file(dir / "cam.dxf", a.dxf);
    write_file(dir / "preview.svg", a.svg);
    write_file(dir / "departure.svg", a.departure_svg);
    write_file(dir / "manifest.json", a.manifest.dump(2) + "\n");
    return a.manifest;
  } catch (const api::CamCheckFailed& e) {
    write_file(dir / "checks.json", e.report.dump(2) + "\n");
    if (!opt.quiet) std::cerr << e.report.dump(2) << "\n";
    throw;
  }
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"performance", "mean performance and hub-load harmonics of one operating point",
       R"(usage: cyclo performance [FILE|-] [--compact]

Reads a performance request (JSON) from FILE, or from standard input when FILE is '-' or absent,
and prints the response. Everything is optional; the defaults are the Bath rig at 600 RPM with a
40 deg nominal pitch amplitude. Example:

  echo '{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
         "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]}' | cyclo performance

The contract is api/openapi.yaml (operation performance). Exit status: 0 on success, 2 on bad input
(the error document, with the field's JSON pointer, goes to standard error), 1 on an internal error.)",
       false, [](const api::json& req, const Options&) { return api::run_performance(req); }},
      {"cam", "cut the pitch schedule into a face cam: STL, DXF, SVG previews and a manifest",
       R"(usage: cyclo cam [FILE|-] --out DIR [--compact] [--quiet]

Reads a cam request (JSON) from FILE, or from standard input when FILE is '-' or absent: the
performance request (operating_point, hhc, rotor, air, model) plus an optional "cam" member.
Generates the face-cam groove for the schedule (the pitch-pin centre locus, MODEL.md 9), checks it,
and writes into DIR:

  cam.stl         binary STL of the plate, mm (closed, outward normals, verified)
  cam.dxf         DXF R2000, mm: OUTLINE, BORE, HOLES, NOTCH, GROOVE_INNER, GROOVE_OUTER,
                  CENTRELINE layers (closed polylines) and the schedule on layer TEXT
  preview.svg     plan view seen from +Z with the baseline four-bar circle dashed
  departure.svg   the groove's radial departure from that circle against azimuth (magnified)
  manifest.json   every input, the checks, predicted performance and vibration (also printed)

"cam" members, all optional (defaults for SLS PA12 and a 623 bearing on the pitch pin):
  bearing_od_mm 10, clearance_mm 0.3 (per side), groove_depth_mm 5, plate_thickness_mm 10,
  outer_diameter_mm / bore_diameter_mm (default: from the groove plus min_wall_mm),
  bolts {count 6, diameter_mm 3.4, pitch_circle_mm (default: just outside the groove)},
  min_wall_mm 1.5, chord_tolerance_mm 0.01, pressure_angle_limit_deg 65 (warning above 45),
  draft false.

Checks: centreline closed and simple, radius of curvature > groove half-width (no undercut),
groove walls simple, wall thickness to the outer edge, bore, holes and notch, floor thickness,
pressure angle (groove normal vs the pin's free direction) and pin-load factor, peak pitch and
pitch rate. A failing check stops the cut: the check report goes to standard error and to
DIR/checks.json, and the exit status is 2, unless "cam": {"draft": true}. Example:

  echo '{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
         "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}],
         "cam": {"bearing_od_mm": 10}}' | cyclo cam - --out cam-hhc

The contract is api/openapi.yaml (schemas CamRequest, CamManifest, CamCheck). Exit status: 0 on
success, 2 on bad input or a failed check (error document on standard error), 1 on an internal error.)",
       true, run_cam_command},
  };
  return list;
}

}  // namespace cyclo::cli
