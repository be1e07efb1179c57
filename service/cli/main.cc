// cyclo: command-line front end. Each subcommand reads one JSON request and prints one JSON response.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "cyclo/api/problem.h"

namespace {

using cyclo::cli::Command;

void print_overview(std::ostream& o) {
  o << "usage: cyclo COMMAND [FILE|-] [options]\n\n"
       "cyclo predicts a hovering cycloidal rotor's performance and hub vibration, finds HHC pitch\n"
       "inputs that cancel it, and cuts the schedule into a face cam. Commands:\n\n";
  for (const auto& c : cyclo::cli::commands()) {
    o << "  " << c.name << std::string(c.name.size() < 19 ? 19 - c.name.size() : 1, ' ') << c.summary << "\n";
  }
  o << "\n'cyclo COMMAND --help' explains one command. Exit status: 0 ok, 2 bad input, 1 internal error.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview(std::cout);
    return args.empty() ? 2 : 0;
  }
  const Command* cmd = nullptr;
  for (const auto& c : cyclo::cli::commands())
    if (c.name == args[0]) cmd = &c;
  if (!cmd) {
    std::cerr << "cyclo: unknown command '" << args[0] << "'\n\n";
    print_overview(std::cerr);
    return 2;
  }
  cyclo::cli::Options opt;
  std::string file;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << cmd->usage << "\n";
      return 0;
    } else if (a == "--compact") {
      opt.compact = true;
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (a == "--out" && (cmd->needs_out_dir || cmd->takes_out_dir)) {
      if (i + 1 >= args.size()) {
        std::cerr << "cyclo " << cmd->name << ": --out needs a directory\n";
        return 2;
      }
      opt.out_dir = args[++i];
    } else if (a == "--flow-svg" && cmd->takes_flow_svg) {
      if (i + 1 >= args.size()) {
        std::cerr << "cyclo " << cmd->name << ": --flow-svg needs a directory\n";
        return 2;
      }
      opt.flow_svg_dir = args[++i];
    } else if (a.size() > 1 && a[0] == '-' && a != "-") {
      std::cerr << "cyclo " << cmd->name << ": unknown option '" << a << "' (see --help)\n";
      return 2;
    } else if (file.empty()) {
      file = a;
    } else {
      std::cerr << "cyclo " << cmd->name << ": more than one input file given\n";
      return 2;
    }
  }
  if (cmd->needs_out_dir && opt.out_dir.empty()) {
    std::cerr << "cyclo " << cmd->name << ": --out DIR is required (see --help)\n";
    return 2;
  }
  std::string text;
  if (file.empty() || file == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      std::cerr << "cyclo " << cmd->name << ": cannot read '" << file << "'\n";
      return 2;
    }
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  try {
    const cyclo::api::json request = cyclo::api::parse_json(text);
    const cyclo::api::json response = cmd->run(request, opt);
    std::cout << (opt.compact ? cyclo::api::json_text(response) : response.dump(2, ' ', false, cyclo::api::json::error_handler_t::replace)) << "\n";
    return 0;
  } catch (...) {
    // The service's mapping (api/problem.h): a refusal prints its error document and exits 2, anything
    // unexpected exits 1 with its text.
    const cyclo::api::Problem p = cyclo::api::map_exception(std::current_exception(), cmd->name);
    if (p.status >= 500) {
      std::cerr << "cyclo " << cmd->name << ": internal error: " << p.internal_message << "\n";
      return 1;
    }
    std::cerr << cyclo::api::json{{"error", cyclo::api::problem_error(p)}}.dump(2, ' ', false, cyclo::api::json::error_handler_t::replace) << "\n";
    return 2;
  }
}
