#include "commands.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cyclo/api/cam.h"
#include "cyclo/api/campaign.h"
#include "cyclo/api/campaign_controller.h"
#include "cyclo/api/hhc.h"
#include "cyclo/api/operations.h"
#include "cyclo/api/performance.h"
#include "cyclo/api/rig.h"

namespace cyclo::cli {

namespace {

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// Cuts one cam into `dir` and returns its manifest. A cam that fails its checks leaves dir/checks.json
/// and prints the check report before the error document.
api::json cut_cam(const api::json& req, const std::filesystem::path& dir, const Options& opt) {
  std::filesystem::create_directories(dir);
  try {
    // "label" and "notes" (as for POST /v1/cams) are not part of the cut request: taken out, checked, and
    // written into manifest.json beside what the cut gives.
    api::json body = req;
    const api::CamLabel label = api::take_cam_label(body);
    api::CamArtifacts a = api::run_cam(body);
    if (label.label && !label.label->empty()) a.manifest["label"] = *label.label;
    if (label.notes && !label.notes->empty()) a.manifest["notes"] = *label.notes;
    write_file(dir / "cam.stl", a.stl);
    if (!a.threemf.empty()) write_file(dir / "cam.3mf", a.threemf);
    write_file(dir / "cam.dxf", a.dxf);
    write_file(dir / "preview.svg", a.svg);
    write_file(dir / "departure.svg", a.departure_svg);
    write_file(dir / "loads.svg", a.loads_svg);
    write_file(dir / "manifest.json", a.manifest.dump(2, ' ', false, cyclo::api::json::error_handler_t::replace) + "\n");
    return a.manifest;
  } catch (const api::CamCheckFailed& e) {
    write_file(dir / "checks.json", e.report.dump(2, ' ', false, cyclo::api::json::error_handler_t::replace) + "\n");
    if (!opt.quiet) std::cerr << e.report.dump(2, ' ', false, cyclo::api::json::error_handler_t::replace) << "\n";
    throw;
  }
}

/// A command that is one of the shared operations (api/operations.h), unbounded, without stored calibrations.
std::function<api::json(const api::json&, const Options&)> run_op(const char* name) {
  const api::Operation& op = api::operation(name);
  return [&op](const api::json& req, const Options&) { return op.run(req, {}).document; };
}

/// `cyclo performance`, with --flow-svg DIR: the vortex model's flow pictures written into DIR.
api::json run_performance_command(const api::json& req, const Options& opt) {
  const api::Operation& op = api::operation("performance");
  if (opt.flow_svg_dir.empty()) return op.run(req, {}).document;
  api::json body = req;
  const api::json* model = body.is_object() && body.contains("model") ? &body["model"] : nullptr;
  if (!model || !model->is_object() || model->value("aerodynamics", "") != "vortex")
    throw api::FieldError(api::code::kConflict, "/model/aerodynamics",
                          "\"vortex\" with --flow-svg (the flow pictures are the vortex model's)",
                          model && model->is_object() && model->contains("aerodynamics") ? api::brief((*model)["aerodynamics"], 40)
                                                                                          : "absent");
  api::json& m = body["model"];
  if (!m.contains("vortex")) m["vortex"] = api::json::object();
  if (m["vortex"].is_object() && !m["vortex"].contains("flow_frames")) m["vortex"]["flow_frames"] = 24;
  api::json out = op.run(body, {}).document;
  if (out.contains("flow") && out["flow"].contains("svg")) {
    std::filesystem::create_directories(opt.flow_svg_dir);
    api::json files = api::json::array();
    const api::json& svg = out["flow"]["svg"];
    for (std::size_t k = 0; k < svg.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "flow-%03zu.svg", k);
      write_file(std::filesystem::path(opt.flow_svg_dir) / name, svg[k].get<std::string>());
      files.push_back((std::filesystem::path(opt.flow_svg_dir) / name).string());
    }
    out["flow"].erase("svg");
    out["flow"]["files"] = files;
  }
  return out;
}

/// `cyclo cam`: writes the artifacts into --out DIR and returns the manifest.
api::json run_cam_command(const api::json& req, const Options& opt) { return cut_cam(req, opt.out_dir, opt); }

/// A campaign file's case and harmonics, read and checked.
struct CampaignFile {
  api::json case_request, harmonics;
};

CampaignFile read_campaign_head(api::Reader& root) {
  const api::json* c = root.raw("case");
  if (!c) throw api::FieldError(api::code::kMissingField, "/case", "the case {operating_point, rotor, air, model}", "absent");
  api::check_campaign_case(*c, "/case");
  return {*c, api::read_campaign_harmonics(root, "harmonics")};
}

/// `cyclo campaign`: a whole campaign from one file, as the service does it for a stored one.
api::json run_campaign_command(const api::json& req, const Options& opt) {
  api::Reader root(req);
  const CampaignFile head = read_campaign_head(root);
  const api::json* calibration = root.raw("calibration");
  if (calibration && !calibration->is_object())
    throw api::FieldError(api::code::kWrongType, "/calibration", "an inline calibration {fx, fy, mz} (from `cyclo calibrate`)",
                          cyclo::api::brief(*calibration, 64));
  const api::IdentificationParams params = api::decode_identification_params(root);
  if (params.order_cam && opt.out_dir.empty())
    throw api::FieldError(api::code::kConflict, "/order_cam", "--out DIR to write the cam into", "no --out");
  // A controller drives the identification as it does a stored campaign's (PUT /v1/campaigns/{id}/controller).
  const api::json controller = root.has("controller") ? *root.raw("controller") : api::json(nullptr);
  if (!controller.is_null())
    (void)api::decode_campaign_controller(controller, head.case_request, head.harmonics, {}, "/controller");
  if (!root.has("runs")) throw api::FieldError(api::code::kMissingField, "/runs", "the campaign's runs, a baseline first", "absent");
  const api::json& runs = root.array("runs", 1000);
  root.finish();

  api::json listed = api::json::array();
  std::vector<api::CampaignRunRef> refs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string ptr = api::pointer_index("/runs", i);
    if (!opt.quiet) std::cerr << "cyclo campaign: run " << i + 1 << " of " << runs.size() << "\n";
    const api::CampaignRun run =
        api::read_campaign_run(head.case_request, runs[i], {}, {}, calibration ? *calibration : api::json(nullptr), ptr);
    refs.push_back({ptr.substr(1), run.kind, run.hhc, run.vibration.at("z")});
    api::json doc = {{"run", ptr.substr(1)}, {"kind", api::to_string(run.kind)}, {"hhc", run.hhc},
                     {"cam_id", run.cam_id ? api::json(*run.cam_id) : api::json(nullptr)}, {"reduced", !run.reduction.is_null()},
                     {"measured", run.vibration}, {"model", run.model}};
    if (!run.reduction.is_null()) doc["reduction"] = run.reduction;
    if (!run.warnings.empty()) doc["warnings"] = run.warnings;
    listed.push_back(doc);
  }
  api::json out = {{"runs", listed}};
  // The workflow is the api's (the service's stored campaigns run the same); the cam is cut into --out.
  const auto cut = [&](const api::json& request) { return cut_cam(request, opt.out_dir, opt); };
  out.update(controller.is_null() ? api::run_campaign_identification(head.case_request, head.harmonics, refs, params, {}, cut)
                                  : api::run_campaign_controller(head.case_request, head.harmonics, controller, refs, params, {}, cut));
  if (params.order_cam) out["cam_dir"] = opt.out_dir;
  // What a stored campaign keeps of it (GET /v1/campaigns/{id}'s "mass_moment"): the runs named by position.
  if (out["mass_moment"].is_object()) out["campaign"] = {{"mass_moment", api::mass_moment_record(out["mass_moment"], refs, "")}};
  if (const api::json& mm = out["mass_moment"]; !opt.quiet && mm.is_object()) {
    if (mm.value("status", "") == "identified")
      std::fprintf(stderr, "cyclo campaign: blade mass moment m x_g %.4g +- %.2g kg m (95 %%; the case's %.4g), model side: %s\n",
                   mm["estimate_kg_m"].get<double>(), mm["ci95_kg_m"].get<double>(), mm["case_kg_m"].get<double>(),
                   mm["model"].get<std::string>().c_str());
    else
      std::fprintf(stderr, "cyclo campaign: blade mass moment not determined: %s\n", mm.value("reason", "").c_str());
  }
  return out;
}

/// A set of cams on the case, one directory each: `cyclo perturbation-cams` (sine and cosine per amplitude,
/// sine-3-2deg/ ...) and `cyclo confirmation-cams` (one per amplitude at the given phase, amplitude-3-2deg/ ...).
api::json run_cam_set_command(const api::json& req, const Options& opt, const char* command, bool confirmation) {
  api::Reader root(req);
  const CampaignFile head = read_campaign_head(root);
  api::json set_body = api::json::object();
  for (const char* k : {"harmonic", "phase_deg", "amplitudes_deg", "cam"})
    if ((confirmation || std::string(k) != "phase_deg") && root.has(k)) set_body[k] = *root.raw(k);
  root.finish();
  const auto set = confirmation ? api::confirmation_cam_requests(head.case_request, head.harmonics, set_body)
                                : api::perturbation_cam_requests(head.case_request, head.harmonics, set_body);
  api::json items = api::json::array();
  for (const auto& p : set) {
    char name[64];
    std::snprintf(name, sizeof name, "%s-%d-%gdeg", confirmation ? "amplitude" : p.component.c_str(),
                  set_body["harmonic"].get<int>(), p.amplitude_deg);
    if (!opt.quiet) std::cerr << "cyclo " << command << ": " << name << "\n";
    const api::json manifest = cut_cam(p.cam_request, std::filesystem::path(opt.out_dir) / name, opt);
    api::json item = api::json::object();
    if (!confirmation) item["component"] = p.component;
    item["amplitude_deg"] = p.amplitude_deg;
    item["hhc"] = p.hhc;
    item["dir"] = name;
    item["checks_passed"] = manifest.value("passed", true);
    items.push_back(item);
  }
  api::json out = {{"harmonic", set_body["harmonic"]}};
  if (confirmation) out["phase_deg"] = set_body["phase_deg"];
  out["items"] = items;
  return out;
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"performance", "mean performance and hub-load harmonics of one operating point",
       R"(usage: cyclo performance [FILE|-] [--compact] [--flow-svg DIR]

Reads a performance request (JSON) from FILE, or from standard input when FILE is '-' or absent,
and prints the response. Everything is optional; the defaults are the Bath rig at 600 RPM with a
40 deg nominal pitch amplitude. Example:

  echo '{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
         "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}]}' | cyclo performance

With "model": {"aerodynamics": "vortex"} (the 2D discrete-vortex rotor, ~10 s an evaluation) --flow-svg DIR
writes pictures of the flow over the last revolution marched, DIR/flow-000.svg, flow-001.svg, ...
(model.vortex.flow_frames of them, 24 when the request does not say), and the printed "flow" lists
the files in place of the SVG text. Example:

  echo '{"model": {"aerodynamics": "vortex", "vortex": {"steps_per_revolution": 120}}}' |
    cyclo performance --flow-svg flow

The contract is api/openapi.yaml (operation performance). Exit status: 0 on success, 2 on bad input
(the error document, with the field's JSON pointer, goes to standard error), 1 on an internal error.)",
       false, run_performance_command, false, true},
      {"sensitivity", "HHC sensitivity matrix dz/du of the hub vibration to harmonic pitch inputs",
       R"(usage: cyclo sensitivity [FILE|-] [--compact]

Reads a sensitivity request (JSON): the performance request (operating_point, hhc, rotor, air,
model) plus an optional "sensitivity" member, and prints the matrix T = dz/du (MODEL.md 8): one row
per vibration-vector entry (ctx_s_4, ctx_c_4, cty_s_4, ...), one column per input (1s, 1c, 2s, ...),
per degree of input, beside the baseline's pitch, mean and vibration objects.

"sensitivity" members, all optional:
  harmonics         [1, ..., 16]   input harmonics n (two columns each: sine, cosine)
  perturbation_deg  1.0            difference step (forward and central schemes)
  scheme            "forward"      "forward" | "central" | "exact" (derivatives through the model)

Example (the thesis figure 8.3 layout, 32 columns, exact):

  echo '{"sensitivity": {"scheme": "exact"}}' | cyclo sensitivity

The contract is api/openapi.yaml (operation sensitivity). Exit status: 0 on success, 2 on bad input
(the error document, with the field's JSON pointer, goes to standard error), 1 on an internal error.)",
       false, run_op("sensitivity")},
      {"optimise", "HHC inputs that minimise hub vibration: single step, Ipopt or NLopt",
       R"(usage: cyclo optimise [FILE|-] [--compact]

Reads an optimisation request (JSON): the performance request plus an optional "optimisation"
member, and minimises J = U^T Wz U + u^T Wu u, U = z_ref - z(u), over the sine and cosine inputs of
the chosen harmonics (MODEL.md 8). Prints the inputs, the baseline and optimised pitch, mean and
vibration objects, both reductions (1 - J/J_bl and 1 - V/V_bl), thrust/power/power-loading ratios,
constraint margins, solver status and statistics; a single step also prints its linear prediction.

"optimisation" members, all optional:
  method               "single_step"  "single_step" | "ipopt" | "nlopt"
  harmonics            [3]            input harmonics, e.g. [3, 5]
  max_amplitude_deg    10             A_max, one number or one per harmonic
  reference_z          zeros          z_ref, one entry per z entry
  output_weights       1              diagonal of Wz, one number or one per z entry
  input_weight_per_deg2 0             diagonal of Wu (u in deg), one number or one per input
  constraints          {}             min_thrust_ratio, min_power_loading_ratio (to the baseline),
                                      max_abs_pitch_deg (peak |theta_s|)
  nlopt_algorithm      "LD_SLSQP"     "LN_COBYLA" | "LD_SLSQP" | "LD_MMA" | "GN_ISRES" (method nlopt)
  start                "zero"         "zero" | "single_step"
  gradient             "exact"        "exact" | "finite_difference"
  finite_difference_step_deg 0.05 (central differences)
  tolerance 1e-8, constraint_tolerance 1e-6, max_iterations 100 (Ipopt),
  max_evaluations 2000 (NLopt), sensitivity_scheme "exact" and perturbation_deg 1.0 (single step),
  rank_tolerance 1e-10 (pseudo-inverse), seed (GN_ISRES)

status is one of converged, iteration_limit (the best point found is returned), infeasible, failed.
Example:

  echo '{"optimisation": {"method": "ipopt", "harmonics": [3],
                          "constraints": {"min_thrust_ratio": 1.0}}}' | cyclo optimise

The contract is api/openapi.yaml (operation optimisation). Exit status: 0 on success (whatever the
status), 2 on bad input (error document on standard error), 1 on an internal error.)",
       false, run_op("optimisation")},
      {"sweep", "amplitude x phase grids of single HHC harmonics: J, V and reductions",
       R"(usage: cyclo sweep [FILE|-] [--compact] [--quiet]

Reads a sweep request (JSON): the performance request plus an optional "sweep" member. For each
harmonic n, runs the model over amplitudes A and phases phi in [0, 360/n) deg of
theta_n = A sin(n (psi + phi)), and prints J = z^T z, V = sqrt(J) and both reductions at every grid
point (rows: amplitudes, columns: phases) and the best point per harmonic (thesis figures 8.5, 8.7).
Uses two threads; progress goes to standard error unless --quiet.

"sweep" members, all optional:
  harmonics        [1, ..., 16]
  amplitudes_deg   {"min": 0, "max": 10, "count": 11}
  phase_count      24

Example:

  echo '{"sweep": {"harmonics": [3, 5], "amplitudes_deg": {"max": 6, "count": 13}}}' | cyclo sweep

The contract is api/openapi.yaml (operation sweep; the result is the SweepResult schema). Exit
status: 0 on success, 2 on bad input (error document on standard error), 1 on an internal error.)",
       false, [](const api::json& req, const Options& opt) {
         std::function<void(double)> progress;
         if (!opt.quiet) {
           progress = [](double f) {
             std::fprintf(stderr, "\rsweep: %5.1f%%", 100.0 * f);
             if (f >= 1.0) std::fprintf(stderr, "\n");
             std::fflush(stderr);
           };
         }
         return api::operation("sweep").run(req, {.progress = progress}).document;
       }},
      {"cam", "cut the pitch schedule into a face cam: STL, 3MF, DXF, SVG previews and a manifest",
       R"(usage: cyclo cam [FILE|-] --out DIR [--compact] [--quiet]

Reads a cam request (JSON) from FILE, or from standard input when FILE is '-' or absent: the
performance request (operating_point, hhc, rotor, air, model) plus an optional "cam" member.
Generates the face-cam groove for the schedule (the pitch-pin centre locus, MODEL.md 9), checks it,
and writes into DIR:

  cam.stl         binary STL of the plate, mm (closed, outward normals, verified)
  cam.3mf         the same mesh as 3MF: unit millimetre, material PA12, the cam's name, request hash, date
  cam.dxf         DXF R2000, mm: OUTLINE, BORE, HOLES, NOTCH, GROOVE_INNER, GROOVE_OUTER,
                  CENTRELINE layers (closed polylines) and the schedule on layer TEXT
  preview.svg     plan view seen from +Z with the baseline four-bar circle dashed
  departure.svg   the groove's radial departure from that circle against azimuth (magnified)
  loads.svg       M_pin, the groove force (by wall) and the contact pressure against azimuth
  manifest.json   every input, the checks, predicted performance and vibration (also printed)

"label" (at most 120 characters) and "notes" (at most 4000), optional, beside "cam": the cam's label,
written into manifest.json; not part of the request that is cut and hashed (POST /v1/cams stores them).

"cam" members, all optional (defaults for SLS PA12 and a 623 bearing on the pitch pin):
  bearing_od_mm 10, clearance_mm 0.3 (per side), groove_depth_mm 5, plate_thickness_mm 10,
  outer_diameter_mm / bore_diameter_mm (default: from the groove plus min_wall_mm),
  bolts {count 6, diameter_mm 3.4, pitch_circle_mm (default: just outside the groove)},
  min_wall_mm 1.5, chord_tolerance_mm 0.01, pressure_angle_limit_deg 65 (warning above 45),
  bearing_width_mm 4, allowable_contact_pressure_mpa 40 (PA12), bearing_load_rating_n (checked
  when given), friction_coefficient 0 (pin and groove loads, MODEL.md 11.4),
  draft false.

Checks: centreline closed and simple, radius of curvature > groove half-width (no undercut),
groove walls simple, wall thickness to the outer edge, bore, holes and notch, floor thickness,
pressure angle (groove normal vs the pin's free direction) and pin-load factor, peak pitch and
pitch rate; contact pressure against the allowable, bearing load against its rating, groove wall
changes (warning) and pin self-locking. A failing check stops the cut: the check report goes to standard error and to
DIR/checks.json, and the exit status is 2, unless "cam": {"draft": true}. Example:

  echo '{"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
         "hhc": [{"harmonic": 3, "amplitude_deg": 2, "phase_deg": 10}],
         "cam": {"bearing_od_mm": 10}}' | cyclo cam - --out cam-hhc

The contract is api/openapi.yaml (schemas CamRequest, CamManifest, CamCheck). Exit status: 0 on
success, 2 on bad input or a failed check (error document on standard error), 1 on an internal error.)",
       true, run_cam_command},
      {"reduce", "reduce a measured force-torque record: phase average, harmonics with 95 % intervals",
       R"(usage: cyclo reduce [FILE|-] [--compact]

Reduces a rig record (thesis 4.3-4.6): finds each revolution from the once-per-revolution pulse (or
an encoder angle), resamples it onto the azimuth grid, phase-averages, and extracts harmonics 1..16
of Fx, Fy and Mz with 95 % confidence half-widths (1.96 sigma / sqrt(N) over revolutions). Tare
records before and after are subtracted (interpolated in time) and their drift reported. With the
measured air, the mean loads and the vibration vector z come out in the model's coefficients, so a
run's z can be fed to `cyclo identify`. With a calibration (transfer functions per axis, as tables
or shaker records) the harmonics are corrected, G_n = F_n / H(n f_rev), refusing frequencies the
table does not cover and flagging those near a resonance.

  {"record": {"units": {"time": "s", "force": "N", "torque": "N m"},
              "csv": "time,fx,fy,mz,pulse\n0.0000,-0.09,0.55,0.046,5\n..."},
   "tare_before": {"units": {...}, "time": [...], "fx": [...], "fy": [...], "mz": [...]},
   "air": {"pressure_pa": 100800, "temperature_k": 291.2},
   "rotor": {"blade_count": 4},
   "calibration": {"fx": {"points": [{"frequency_hz": 0, "magnitude": 1, "phase_deg": 0}, ...]},
                   "fy": {"shaker": [{"frequency_hz": 40, "units": {"time": "s", "force": "N"},
                                      "time": [...], "input": [...], "output": [...]}]}}}

Units must be stated: time s|ms, force N|kN|lbf|kgf, torque "N m"|"N mm"|"lbf in", encoder angle
rad|deg. Arrays "time", "fx", "fy", "mz" and "pulse" or "angle", or the same as "csv" text with a
header line. Malformed records (unsorted time, NaN, missing pulses, unknown units) are rejected
with the field's JSON pointer. The "axes" that `cyclo calibrate` prints can be the "calibration" as
they are; a calibration's name works only in the service, which stores them. Exit status: 0 ok,
2 bad input, 1 internal error.)",
       false, run_op("reduction")},
      {"calibrate", "resolve the rig's transfer functions (tables or shaker records) into tables",
       R"(usage: cyclo calibrate [FILE|-] [--compact]

Dynamic calibration of the test rig (thesis 4.5): per axis (fx, fy, mz), a transfer function
H(f) = F_out / F_in given as a table or computed from shaker records (input and output force at
each test frequency, each phase-averaged over whole excitation periods, single-frequency ratio).

  {"name": "rig-a-2026-12", "description": "after re-mounting the balance",
   "fx": {"points": [{"frequency_hz": 0, "magnitude": 1, "phase_deg": 0}, ...]},
   "fy": {"shaker": [{"frequency_hz": 40, "units": {"time": "s", "force": "N"},
                      "time": [...], "input": [...], "output": [...]}, ...]}}

Prints the tables: {"name", "description", "axes": {axis: {"source", "min_hz", "max_hz",
"near_resonance_hz", "points"}}}. The "axes" object can be given as a reduction's "calibration"
as it is; POST /v1/calibrations stores the same document under its name for the service's
reductions and campaigns. Exit status: 0 ok, 2 bad input, 1 internal error.)",
       false, run_op("calibration")},
      {"identify", "identify the sensitivity matrix from perturbation runs and solve the single step",
       R"(usage: cyclo identify [FILE|-] [--compact]

Identifies T = dz/du from measured runs by least squares (thesis 8.4.4): a baseline run and
perturbation runs, each with the HHC inputs its cam applied and its measured z (from
`cyclo reduce`). Reports the matrix (per degree), the fit residuals and the input matrix's
condition number; too few or collinear perturbations are an error. Beside it, the model's exact
matrix for the same rotor and operating point, and the single-step inputs u = T^+ (z_ref - z_0)
with the identified prediction and the model's prediction at those inputs.

  {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}},
   "identification": {
     "harmonics": [3],
     "baseline": {"z": [...16 values...]},
     "runs": [{"hhc": [{"harmonic": 3, "sine_deg": 3}], "z": [...]},
              {"hhc": [{"harmonic": 3, "cosine_deg": 3}], "z": [...]}],
     "reference_z": [...], "compare_model": true}}

The single-step inputs can be cut into the next cam with `cyclo cam`. Exit status: 0 ok, 2 bad
input, 1 internal error.)",
       false, run_op("identification")},
      {"simulate-campaign", "simulate closed-loop HHC campaigns: how many cams until the vibration is down",
       R"(usage: cyclo simulate-campaign [FILE|-] [--compact] [--quiet]

Simulates rig campaigns run by the closed-loop controller (Johnson 1982's T-matrix loop): a plant (the
rotor as the rig measures it) and a controller model (the model the lab believes), a baseline run, then
perturbation cams or the model's matrix, then one cam per control iteration until the stopping rule.

  {"plant": {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}},
   "controller_model": {"model": {"apparent_mass": false}},   the plant's document with these members
                                                              changed; absent: the plant itself
   "rig": {"measurement_sd": 6.7e-4, "cam_error_deg": 0.1,   noise in z units, per z entry or one for all
           "gains": [{"magnitude": 1.05, "phase_deg": -8}, ...]},   one per (sine, cosine) pair of z
   "start": {"strategy": "model_matrix"},                     or "perturbations", perturbation_deg 3
   "controller": {"identification": "kalman",                 fixed, batch, rls (forgetting_factor), kalman
                  "update": "deterministic",                  or cautious
                  "harmonics": [3], "max_iterations": 20, "target_reduction_j": 0.99},
   "seeds": {"first": 1, "count": 1}}                         count > 1: Monte Carlo over seeds

Prints, for the first seed, every run (inputs commanded and applied, measured and true J and V, the
controller's prediction with its standard deviation, the matrix error against the plant's) and the
totals (cams printed, cams to 50/90/99 % of V, the final power-loading change); for several seeds the
median and 90th percentile of the cams needed. Progress goes to standard error unless --quiet. The same
document as POST /v1/campaign-simulations (a job). Exit status: 0 on success (whatever the loop's
outcome), 2 on bad input (error document on standard error), 1 on an internal error.)",
       false, [](const api::json& req, const Options& opt) {
         std::function<void(double)> progress;
         if (!opt.quiet) {
           progress = [](double f) {
             std::fprintf(stderr, "\rsimulate-campaign: %5.1f%%", 100.0 * f);
             if (f >= 1.0) std::fprintf(stderr, "\n");
             std::fflush(stderr);
           };
         }
         return api::operation("campaign_simulation").run(req, {.progress = progress}).document;
       }},
      {"aerofoil-response", "drive the aerofoil's aerodynamics (table or dynamic stall) with a time series",
       R"(usage: cyclo aerofoil-response [FILE|-] [--compact]

The blade section on its own, as OpenFAST's UnsteadyAero driver runs it: the chosen aerodynamics
("dynamic_stall", the default, or "quasi_steady_table") driven by a time series, returning C_L, C_D,
C_M (quarter chord, nose up) and the dynamic-stall states per sample, to set against wind-tunnel data.

  {"aerodynamics": "dynamic_stall",
   "dynamic_stall": {"formulation": "hgm", "f_st": "monotone", "integrator": "indicial",
                     "T_f0": 3, "T_p": 1.7, "T_V0": 6, "T_VL": 11},
   "aerofoil": {"format": "aerodyn", "text": "..."},     (absent: the NACA 0018 tables)
   "chord_m": 0.05,
   "time_series": {"time_s": [...], "alpha_deg": [...], "speed_m_s": [...], "pitch_rate_deg_s": [...]}}

"time_series" may instead be {"csv": "time_s,alpha_deg,speed_m_s,pitch_rate_deg_s
0,0,6.8,0
..."};
alpha_deg is the three-quarter-chord angle; alpha_ac_deg (quarter chord) and reynolds are optional
columns (defaults alpha_34 - omega c / (2 V) and V c / kinematic_viscosity_m2_s, 1.5e-5). Or the
sinusoidal shorthand (OpenFAST driver SimMod 1, pitching about mid-chord):

  echo '{"sinusoidal": {"mean_deg": 10, "amplitude_deg": 10, "reduced_frequency": 0.1, "cycles": 6}}' \
    | cyclo aerofoil-response

The contract is api/openapi.yaml (operation aerofoilResponse). Exit status: 0 ok, 2 bad input, 1
internal error.)",
       false, run_op("aerofoil_response")},
      {"campaign", "a whole rig campaign from one file: runs reduced, matrix identified, the next cam",
       R"(usage: cyclo campaign [FILE|-] [--out DIR] [--compact] [--quiet]

The experimental loop of thesis 8.4.4 from one file, as the service runs a stored campaign:

  {"case": {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}},
   "harmonics": [3],
   "calibration": {"fx": {...}, "fy": {...}},          optional: inline, as `cyclo calibrate` prints
   "runs": [{"kind": "baseline", "reduction": {"record": {...}}},
            {"kind": "perturbation", "hhc": [{"harmonic": 3, "sine_deg": 3}], "vibration": {"z": [...]}},
            ...],
   "reference_z": [...],                                optional target, default 0
   "controller": {"identification": "kalman"},          optional: the closed-loop controller instead
   "order_cam": true, "cam": {"bearing_od_mm": 10}}    optional, needs --out DIR

Each run states its kind (baseline, perturbation, optimum, other), the HHC inputs its cam applied,
and either its measured z or a reduction request for its record (the case's rotor and air, and the
file's calibration, unless the reduction gives its own). Prints every run's measured vibration
beside the model's at its inputs, the identified matrix (least squares over the perturbation runs,
exactly one baseline), the model's matrix, the single step and, with "order_cam", the manifest of
its cam, cut into DIR as `cyclo cam` does. With "controller" (the settings PUT /v1/campaigns/{id}/controller
takes) the runs are replayed through the closed-loop controller instead, which answers the next input with
its predicted J and standard deviation. Errors point into the file (/runs/2/reduction/record/time/17).
Exit status: 0 ok, 2 bad input or a failed cam check, 1 internal error.)",
       false, run_campaign_command, true},
      {"perturbation-cams", "the sine and cosine perturbation cams of one harmonic, at several amplitudes",
       R"(usage: cyclo perturbation-cams [FILE|-] --out DIR [--compact] [--quiet]

The cams a campaign's identification needs (thesis 8.4.4): for each amplitude, a sine and a cosine
input at one harmonic on top of the case, each cut into its own directory of DIR
(sine-3-2deg/, cosine-3-2deg/, ...; files as `cyclo cam` writes them).

  {"case": {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}},
   "harmonics": [3], "harmonic": 3, "amplitudes_deg": [2, 4], "cam": {"bearing_od_mm": 10}}

The same set as POST /v1/campaigns/{id}/perturbation-cams. A cam failing its checks stops the set
(its checks.json is left in its directory). Exit status: 0 ok, 2 bad input or a failed check,
1 internal error.)",
       true, [](const api::json& req, const Options& opt) { return run_cam_set_command(req, opt, "perturbation-cams", false); }},
      {"confirmation-cams", "cams at several amplitudes of one harmonic at constant phase, around the optimum",
       R"(usage: cyclo confirmation-cams [FILE|-] --out DIR [--compact] [--quiet]

The confirmation of an experimental optimum (thesis 8.4.4): cams at varying HHC amplitude at the
constant phase of the single step, on either side of its amplitude, each cut into its own
directory of DIR (amplitude-3-1.1deg/, amplitude-3-2.2deg/, ...; files as `cyclo cam` writes them).

  {"case": {"operating_point": {"rpm": 600, "pitch": {"amplitude_deg": 40}}},
   "harmonics": [3], "harmonic": 3, "phase_deg": 9.12, "amplitudes_deg": [1.1, 2.2, 3.3],
   "cam": {"bearing_od_mm": 10}}

The same set as POST /v1/campaigns/{id}/confirmation-cams; their runs go into `cyclo campaign` as
kind other. A cam failing its checks stops the set. Exit status: 0 ok, 2 bad input or a failed
check, 1 internal error.)",
       true, [](const api::json& req, const Options& opt) { return run_cam_set_command(req, opt, "confirmation-cams", true); }},
  };
  return list;
}

}  // namespace cyclo::cli
