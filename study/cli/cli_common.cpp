#include "cli_common.hpp"

#include <iostream>

namespace bridgemc::cli {

bool Parse(const std::vector<std::string>& args, const po::options_description& options,
           const po::positional_options_description& positional, const std::string& usage,
           po::variables_map* vm) {
  po::options_description all = options;
  all.add_options()("help,h", "print this help");
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), *vm);
    if (vm->count("help")) {
      std::cout << usage << "\n\n" << all << "\n";
      return false;
    }
    po::notify(*vm);
  } catch (const po::error& e) {
    throw UsageError(std::string(e.what()) + "\nusage: " + usage);
  }
  return true;
}

void AddModeOptions(po::options_description* o) {
  o->add_options()("modes", po::value<int>(), "keep the lowest N modes")(
      "fmax", po::value<double>(), "keep every mode up to HZ");
}

void ApplyModeOptions(const po::variables_map& vm, CaseConfig* c) {
  if (vm.count("modes") && vm.count("fmax"))
    throw UsageError("--modes and --fmax exclude each other");
  if (vm.count("modes")) {
    c->deck.modes.count = vm["modes"].as<int>();
    c->deck.modes.fmax_hz = 0;
    if (c->deck.modes.count < 1) throw UsageError("--modes: must be >= 1");
  }
  if (vm.count("fmax")) {
    c->deck.modes.fmax_hz = vm["fmax"].as<double>();
    if (!(c->deck.modes.fmax_hz > 0)) throw UsageError("--fmax: must be > 0");
  }
}

void PrintJson(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

}  // namespace bridgemc::cli
