// What every subcommand of the command-line program shares: exit codes, option parsing and the
// loading of a case with its command-line overrides.
#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "bridgemc/case_config.hpp"
#include "bridgemc/case_runner.hpp"
#include "outcome.hpp"

namespace bridgemc::cli {

namespace po = boost::program_options;

// Exit codes, by outcome (study/outcome.hpp, the one table of them).
enum ExitCode {
  kOk = study::ExitCodeOf(study::Outcome::kComplete),
  kFailed = study::ExitCodeOf(study::Outcome::kFailed),
  kBadInput = study::ExitCodeOf(study::Outcome::kBadInput),
  kIoError = study::ExitCodeOf(study::Outcome::kFileError),
  kBusy = study::ExitCodeOf(study::Outcome::kHeld),
  kInterrupted = study::ExitCodeOf(study::Outcome::kInterrupted),
};

// A usage or input error: printed as "bridgemc <cmd>: message", exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses args (after the subcommand) with `options` and `positional`; --help prints `usage`.
// Returns false when help was printed.
bool Parse(const std::vector<std::string>& args, const po::options_description& options,
           const po::positional_options_description& positional, const std::string& usage,
           po::variables_map* vm);

// Deck-level overrides shared by modes, simulate and bench.
void AddModeOptions(po::options_description* o);
void ApplyModeOptions(const po::variables_map& vm, CaseConfig* c);

// A run as `simulate --json` prints it: the summary (RunSummary::ToJson), where it ran (load path,
// vehicle mass), and the settings it ran with (modes, dt, damping, road terms and seed,
// coupling, contact model and patch, approach). `study replay --json` prints the same shape.
// A measured road's data and roughness (EstimateRoughness), for simulate --json's settings.
nlohmann::json MeasuredProfileJson(const CaseConfig& config, const CaseRunner& runner);
nlohmann::json RunJson(const RunSummary& run, const CaseConfig& config, const CaseRunner& runner,
                       const Crossing& crossing, double path_y, double vehicle_mass_kg);

// Writes a JSON value to stdout, indented.
void PrintJson(const nlohmann::json& j);

// Prints each warning to stderr as "bridgemc <command>: warning: ...".
void PrintWarnings(const std::string& command, const std::vector<std::string>& warnings);
// The cores this process may run on (its CPU affinity).
int UsableCores();
// --threads: 1 .. limits::kMaxThreads and kMaxThreadsPerCore x UsableCores(), with a warning
// above the cores.
int ThreadsOption(const po::variables_map& vm, const std::string& command);

using Command = int (*)(const std::vector<std::string>& args);
int RunModes(const std::vector<std::string>& args);
int RunVehicles(const std::vector<std::string>& args);
int RunSimulate(const std::vector<std::string>& args);
int RunConverge(const std::vector<std::string>& args);
int RunBench(const std::vector<std::string>& args);
int RunStudyCommand(const std::vector<std::string>& args);

}  // namespace bridgemc::cli
