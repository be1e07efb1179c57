// A rig campaign's documents (thesis 8.4.4), shared by the service's stored campaigns and `cyclo campaign`:
// runs read and reduced against the campaign's case, and the identification from its runs.
//
// A campaign's case is a performance request without hhc (each run states its own inputs). A run is
//
//   {"kind": "baseline" | "perturbation" | "optimum" | "other",
//    "hhc": [{"harmonic": 3, "sine_deg": 2}],          // the inputs its cam applied
//    "cam_id": "...",                                   // optional, the service checks it
//    "vibration": {"z": [...]}  or  "reduction": {reduction request}}
//
// A reduction is measured on the campaign's rotor, in its air, and corrected with its default calibration,
// unless the reduction request gives its own.
#pragma once

#include <functional>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "cyclo/api/cam.h"
#include "cyclo/api/rig.h"

namespace cyclo::api {

/// What a run was made for (thesis 8.4.4); stored and shown by name.
enum class RunKind { kBaseline, kPerturbation, kOptimum, kOther };
const char* to_string(RunKind kind);
/// The kind of a name ("baseline", ...), or nullopt.
std::optional<RunKind> run_kind(std::string_view name);

/// A new campaign as posted: {"name", "case", "harmonics"?, "calibration"?}.
struct CampaignRequest {
  std::string name;                        ///< 1 to 200 characters
  json case_request;                       ///< checked as a performance request without hhc
  json harmonics;                          ///< read_campaign_harmonics
  std::optional<std::string> calibration;  ///< a stored calibration's name, found with `exists`
};
/// Reads and checks the whole document; `exists(name)` says whether a stored calibration of that name is there.
CampaignRequest decode_campaign_request(const json& body, const Limits& limits,
                                        const std::function<bool(const std::string&)>& exists);

/// Checks a campaign's case (errors point under `pointer`); an hhc member is refused.
void check_campaign_case(const json& case_request, const std::string& pointer, const Limits& limits = {});

/// The harmonics a campaign identifies: up to 8 distinct integers in 1..max_harmonic; absent or empty is [3].
json read_campaign_harmonics(Reader& root, const char* member, const Limits& limits = {});

/// {harmonic, sine_deg, cosine_deg} of resolved inputs (the form the decoders take).
json hhc_components(const json& resolved);

/// The resolved inputs ({harmonic, sine_deg, cosine_deg, amplitude_deg, phase_deg}) of a performance or cam
/// request (its "cam" member aside).
json decode_case_hhc(const json& request, const Limits& limits = {});

/// The case with these inputs: a performance (or, with "cam", a cam) request.
json case_with(const json& case_request, const json& hhc);

/// The model's vibration at a run's resolved inputs (the case plus its hhc).
json campaign_model(const json& case_request, const json& hhc_resolved, const Limits& limits = {});

/// One run as read: what a campaign stores.
struct CampaignRun {
  RunKind kind = RunKind::kOther;
  json hhc;                           ///< resolved inputs
  std::optional<std::string> cam_id;  ///< as given
  json vibration;                     ///< measured {labels, z, j, v, source}
  json reduction;                     ///< the reduction document, or null when z was posted
  json model;                         ///< the model's vibration at the run's inputs
  json warnings = json::array();      ///< plausibility warnings [{code, pointer, message, ...}] (not stored)
};

/// Record plausibility (issue 11; README "Record plausibility"). A reduced record's mean speed must be
/// within kRecordSpeedTolerance of the campaign's rpm (else 422 invalid_value at the record's time unit,
/// naming both speeds and the likely cause); a mean thrust outside [1/kRecordThrustFactor,
/// kRecordThrustFactor] times the model's at the run's inputs is a warning; the sample rate is checked by
/// every reduction (kMinSamplesPerPeriod, api/rig.h).
inline constexpr double kRecordSpeedTolerance = 0.05;
inline constexpr double kRecordThrustFactor = 3.0;

/// Throws FieldError at `pointer` when the reduction's mean speed is not the campaign's rpm.
void check_record_speed(const json& reduction, double case_rpm, const std::string& pointer);
/// The warnings about a reduction's mean thrust against the model's (an empty array when plausible).
json record_thrust_warnings(const json& reduction, double model_thrust_n);

/// Reads a run document of the campaign with `case_request`. `default_calibration` (a name or an inline
/// calibration, or null) corrects its record unless the reduction gives its own; `lookup` finds named
/// ones. Errors point into the run document, read at `base` (its pointer in a larger document: "/runs/3").
CampaignRun read_campaign_run(const json& case_request, const json& run, const Limits& limits = {},
                              const CalibrationLookup& lookup = {}, const json& default_calibration = nullptr,
                              const std::string& base = "");

/// A stored or listed run as identification needs it.
struct CampaignRunRef {
  std::string id;  ///< how answers name it (a ULID in the service, "runs/3" in the CLI)
  RunKind kind = RunKind::kOther;
  json hhc;        ///< resolved inputs
  json z;
};

/// Identifies the sensitivity matrix from a campaign's runs: exactly one baseline (without inputs at the
/// identified harmonics) and its perturbation runs; `reference_z` (or null) as in run_identification.
/// Errors point at /runs/k of `runs`. Answers {"baseline_run", "perturbation_runs", "identification"}.
json identify_campaign(const json& case_request, const json& harmonics, const std::vector<CampaignRunRef>& runs,
                       const json& reference_z, const Limits& limits = {});

/// The cam request that carries the single step: the case plus its inputs and the cam options.
json single_step_cam_request(const json& case_request, const json& identification, const json& cam_options);

/// The blade's mass moment m x_g from a campaign's measured runs (issue 13; README "The blade's mass moment from
/// a campaign"): the inertial hub load is linear in m x_g, so with every run's measured z, the aerodynamic model's
/// z at its inputs (model.hub_loads "aerodynamic", whatever the case says) and the inertial z per unit m x_g
/// (rotor/inertial_loads.h), least squares over all the runs' entries (rig::fit_mass_moment). Every run counts,
/// whatever its kind. Answers {"status": "identified", "estimate_kg_m", "sd_kg_m", "ci95_kg_m", "dof", "entries",
/// "residual_rms", "case_kg_m", "runs": [{"run", "residual_norm", "model_z"}]} (model_z: the aerodynamic model
/// plus the identified inertial part). Runs that cannot determine it are 422 infeasible at /runs.
json identify_mass_moment(const json& case_request, const std::vector<CampaignRunRef>& runs, const Limits& limits = {});

/// The case whose model is the total hub load with the blade's mass moment `mass_moment_kg_m`: model.hub_loads
/// "total", the case's blade mass kept, x_g = m x_g / m, and I_p raised to m x_g^2 when below it (the hub force does
/// not depend on I_p). A case with no blade mass is 422 infeasible at `pointer`.
json case_with_mass_moment(const json& case_request, double mass_moment_kg_m, const std::string& pointer,
                           const Limits& limits = {});

/// The parameters of a campaign's identification step: {"order_cam", "cam", "reference_z", "mass_moment"} (the
/// service's body, members of the CLI's campaign file). Reads them from `root` (does not finish it); "cam"
/// without "order_cam" is a conflict. "mass_moment" says which model every comparison uses: "case" (the
/// default: the case as given, its own blade and hub_loads) or "identified" (the total hub load with the mass
/// moment the runs identify: the model matrix, the model's z and the single-step cam).
struct IdentificationParams {
  bool order_cam = false;
  json cam_options = nullptr;  ///< an object, or null
  json reference_z = nullptr;  ///< as given (checked by the identification), or null
  bool identified_mass_moment = false;  ///< "mass_moment": "identified"
};

/// The identification step's mass moment: the report (identify_mass_moment's, or {"status": "undetermined",
/// "reason"} when the runs cannot give it and the case's model is used), with "model": "case" | "identified",
/// and the case every comparison uses. With "identified", undetermined is the 422 of identify_mass_moment.
struct MassMomentStep {
  json report;
  json model_case;
};
MassMomentStep campaign_mass_moment(const json& case_request, const std::vector<CampaignRunRef>& runs,
                                    const IdentificationParams& params, const Limits& limits = {});
/// What a campaign keeps of its identification's mass moment (the service stores it with the campaign, schema 11;
/// `cyclo campaign` prints it as "campaign"."mass_moment"): the report (campaign_mass_moment's) without
/// "model_case" and the per-run model z, with "runs" the ids of the runs it used, in order, and "identified_at"
/// (when not empty).
json mass_moment_record(const json& report, const std::vector<CampaignRunRef>& runs, const std::string& identified_at);
/// The record as a campaign shows it, read without running the model: as kept while `run_ids` (the campaign's
/// runs now, oldest first) are the runs it used; else {"status": "stale", "reason", "identified": record} (a run
/// added or deleted since: the next identification computes it again); null when there is none.
json mass_moment_now(const json& record, const std::vector<std::string>& run_ids);
IdentificationParams decode_identification_params(Reader& root);
/// The same from a whole body (the service's; an empty body is {}), finished.
IdentificationParams decode_identification_params(const json& body);

/// Cuts the single-step cam the way the front end keeps cams (the service stores it, the CLI writes files)
/// and returns the document the answer shows as "cam".
using CamCutter = std::function<json(const json& cam_request)>;

/// The campaign workflow's identification step, for every front end: identify_campaign on the runs and,
/// with order_cam, the single-step cam request handed to `cut`. Single-step inputs a cam cannot carry are
/// 422 infeasible at /order_cam. Answers {"baseline_run", "perturbation_runs", "identification", "cam"?}.
json run_campaign_identification(const json& case_request, const json& harmonics, const std::vector<CampaignRunRef>& runs,
                                 const IdentificationParams& params, const Limits& limits, const CamCutter& cut);

/// One cam of a set: a single-harmonic input on top of the case.
struct CamSetItem {
  std::string component;  ///< "sine" or "cosine" (perturbations), empty for a confirmation cam
  double amplitude_deg = 0;
  json hhc;               ///< the resolved input
  json cam_request;       ///< the case with the input and the cam options
};

/// The perturbation cams of one harmonic (thesis 8.4.4): for each amplitude a sine and a cosine input,
/// in that order. `body` is {harmonic, amplitudes_deg, cam?}; the harmonic must be one of `harmonics`.
std::vector<CamSetItem> perturbation_cam_requests(const json& case_request, const json& harmonics, const json& body,
                                                  const Limits& limits = {});

/// The confirmation cams around an optimum (thesis 8.4.4: "cams at varying HHC input amplitude at constant
/// phase on either side of the calculated optimum amplitude"): one input A sin(n (psi + phase)) per amplitude.
/// `body` is {harmonic, phase_deg, amplitudes_deg, cam?}.
std::vector<CamSetItem> confirmation_cam_requests(const json& case_request, const json& harmonics, const json& body,
                                                  const Limits& limits = {});

}  // namespace cyclo::api
