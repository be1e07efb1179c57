// A stored campaign driven by the closed-loop controller (hhc/controller.h) instead of the one-pass batch
// identification: the service's POST /v1/campaigns/{id}/identification when the campaign has a controller.
//
// The settings (PUT /v1/campaigns/{id}/controller) are the simulation's "controller" object without
// "harmonics" (the campaign's are used) plus "start":
//
//   {"identification": "kalman", "update": "deterministic", "start": "model_matrix" | "perturbations",
//    "measurement_sd": 6.7e-4, ...}
//
// Every identification replays the campaign's runs in their stored order through the controller: the
// baseline (u = 0) first, perturbation runs as perturbations, optimum and other runs as control runs. A
// recursive estimator fed the same runs in the same order gives the same estimate, so a new run updates the
// estimate as it would on line. The answer is the next input with the controller's confidence: the predicted J
// and its standard deviation from the estimator's covariance (controller.h), and the loop's status.
#pragma once

#include <vector>

#include "cyclo/api/campaign.h"
#include "cyclo/api/simulation.h"

namespace cyclo::api {

struct CampaignControllerSettings {
  hhc::ControllerOptions options;
  hhc::Start start = hhc::Start::kModelMatrix;
};

/// Reads and checks the settings against the campaign's case and harmonics; errors point into `settings`, read
/// at `base` (its pointer in a larger document: a campaign file's "/controller").
CampaignControllerSettings decode_campaign_controller(const json& settings, const json& case_request,
                                                      const json& harmonics, const Limits& limits = {},
                                                      const std::string& base = "");

/// The controller's step for a campaign's runs: {"controller": {identification, update, start, status,
/// runs_used, control_runs, measured_j, estimate, next}, "cam"?}. Errors point at /runs/k of `runs`; with
/// order_cam, the next input's cam is handed to `cut` (an input the controller cannot propose is 422 infeasible
/// at /order_cam).
json run_campaign_controller(const json& case_request, const json& harmonics, const json& settings,
                             const std::vector<CampaignRunRef>& runs, const IdentificationParams& params,
                             const Limits& limits, const CamCutter& cut);

}  // namespace cyclo::api
