#include "commands.h"

#include "cyclo/api/performance.h"

namespace cyclo::cli {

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
  };
  return list;
}

}  // namespace cyclo::cli
