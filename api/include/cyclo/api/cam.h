// The cam operation's documents: a performance request plus "cam" -> camgen options; the generated
// cam -> a manifest and the file artifacts. The CLI (`cyclo cam`) and the HTTP service share these.
//
//   {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
//    "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}],
//    "cam": {"bearing_od_mm": 10, "clearance_mm": 0.3, "bolts": {"count": 6}, "draft": false}}
//
// Every "cam" member is optional (defaults in camgen/cam.h and the contract, api/openapi.yaml
// CamRequest). A cam that fails a manufacturability check is not cut: run_cam throws CamCheckFailed
// with the whole check report, unless the request says "draft": true, in which case the artifacts
// are produced and the manifest says which checks failed.
#pragma once

#include <optional>
#include <string>

#include "cyclo/api/performance.h"
#include "cyclo/camgen/cam.h"
#include "cyclo/camgen/loads.h"

namespace cyclo::api {

struct CamRequest {
  PerformanceRequest performance;
  camgen::CamOptions cam;
  camgen::CamLoadOptions loads;  ///< pin and groove loads (MODEL 11.4): "cam" members bearing_width_mm, ...
  bool draft = false;
};

/// Reads the whole document (the performance members plus "cam"); every bad field is a FieldError.
CamRequest decode_cam_request(const json& body, const Limits& limits = {});

/// A cam that fails its checks: code "infeasible", pointer "/cam"; report holds
/// {"passed": false, "failed": [names], "checks": [CamCheck...]} for a 422 response body.
class CamCheckFailed : public FieldError {
 public:
  CamCheckFailed(std::string got, std::string detail, json report);
  const json report;
};

struct CamArtifacts {
  json manifest;
  std::string stl;            ///< binary STL, mm
  std::string threemf;        ///< 3MF package of the same mesh: mm, PA12, named, request id/hash and date;
                              ///< empty when there is no mesh (a draft whose outlines cross)
  std::string dxf;            ///< DXF R2000, mm
  std::string svg;            ///< plan preview
  std::string departure_svg;  ///< radial departure from the baseline circle against azimuth
  std::string loads_svg;      ///< M_pin, groove force and contact pressure against azimuth (MODEL 11.4)
};

/// The check list as documents (CamCheck in the contract).
json encode_cam_checks(const std::vector<camgen::Check>& checks);

/// The size of the cam a request asks for, before it is cut: the polygon vertices camgen's chord rule gives
/// the outline, bore, bolt holes and both groove walls (the groove counted at twice the uniform-curvature
/// estimate, for its adaptive refinement), triangles = 4 x vertices (both faces and the walls), bytes =
/// 50 per STL triangle + 80 per vertex for the DXF and SVGs. It errs high: 0.9 to 1.3 times the generated
/// mesh from the default plate to a 5 m plate at 1e-4 mm (tests/api/robustness_test.cc). The bytes include
/// the 3MF package, about 15 per triangle.
struct CamSizeEstimate {
  long vertices = 0;
  long triangles = 0;
  std::size_t bytes = 0;
};
CamSizeEstimate estimate_cam_size(const CamRequest& request);

/// Who a cam is for, written into its 3MF. The service gives the stored cam's id and creation time; the CLI
/// gives nothing (no id; the time is now).
struct CamStamp {
  std::string request_id;  ///< empty: none (the 3MF's part number is then "sha256:" + the hash's first 16 digits)
  std::string created_at;  ///< RFC 3339 UTC; empty: the current time, to the second
};

/// Hex SHA-256 of the request's canonical text: compact JSON with every object's members sorted by name, so
/// the same request always gives the same hash whatever its member order or spacing. The 3MF carries it.
std::string request_sha256(const json& body);

/// Decode, generate, check, evaluate the schedule with the rotor model, write the files. A cam larger than
/// limits.max_cam_triangles or max_cam_bytes is refused (422 output_too_large at /cam/chord_tolerance_mm):
/// up front from estimate_cam_size, and again from the generated mesh and files (STL, 3MF, DXF, SVGs: the files
/// the service stores). `stamp` is written into the 3MF (the service gives the stored cam's id and time).
CamArtifacts run_cam(const json& body, const Limits& limits = {}, const CamStamp& stamp = {});

/// A cam's label and notes: metadata about the stored cam (how a researcher tells cams apart), not part of the
/// request it is cut from, its hash, its files or its manifest. Both are UTF-8 text without control characters
/// other than newline and tab; the label at most kMaxCamLabelChars characters (code points), the notes at most
/// kMaxCamNotesChars. An empty string is no label (no notes).
inline constexpr std::size_t kMaxCamLabelChars = 120;
inline constexpr std::size_t kMaxCamNotesChars = 4000;
struct CamLabel {
  std::optional<std::string> label;  ///< absent: not given (a PATCH leaves it); "" clears it
  std::optional<std::string> notes;
};

/// Reads and removes the optional "label" and "notes" members of a cam request (POST /v1/cams, `cyclo cam`), so
/// that what is left is the request run_cam cuts and hashes. A bad member is a FieldError at /label or /notes.
CamLabel take_cam_label(json& body);

/// A label edit (PATCH /v1/cams/{id}): an object with "label" and/or "notes" (a string; null or "" clears it);
/// any other member is unknown_field, an object with neither is missing_field.
CamLabel decode_cam_label_edit(const json& body);

/// A preview before ordering: the same request cut as a draft (checks reported, not enforced).
CamArtifacts run_cam_preview(const json& body, const Limits& limits = {});

/// The loads plot (CamArtifacts::loads_svg, the CLI's loads.svg) drawn again from a manifest's "loads" (per
/// azimuth M_pin, groove force, wall and contact pressure, the wall changes and the allowable) and its "pitch"
/// (the caption): the same SVG as the cut wrote, so a front end that keeps only the manifest (the service) can
/// serve it. nullopt when the manifest has no loads (a cam stored before cams carried them).
std::optional<std::string> loads_svg_from_manifest(const json& manifest);

}  // namespace cyclo::api
