// The `cyclo` command line: one subcommand per HTTP operation, the same JSON documents (api/ codec).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cyclo/api/reader.h"

namespace cyclo::cli {

struct Options {
  std::string out_dir;  ///< --out DIR (commands that write files)
  bool compact = false; ///< --compact: one-line JSON
  bool quiet = false;   ///< --quiet: no progress on stderr
  std::string flow_svg_dir;  ///< --flow-svg DIR (cyclo performance with the vortex model)
};

struct Command {
  std::string name;
  std::string summary;   ///< one line for `cyclo --help`
  std::string usage;     ///< full text for `cyclo NAME --help`
  bool needs_out_dir = false;
  std::function<api::json(const api::json& request, const Options& options)> run;
  bool takes_out_dir = false;  ///< --out DIR accepted but not required
  bool takes_flow_svg = false; ///< --flow-svg DIR accepted
};

/// Every subcommand, in the order `cyclo --help` lists them.
const std::vector<Command>& commands();

}  // namespace cyclo::cli
