// bridgemc: dynamic amplification of bridge decks under trucks on rough roads.
// Dispatches to one subcommand; every error ends here with a message and its exit code.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <new>

#include <Eigen/Core>

#include "bridgemc/config_error.hpp"
#include "cli_common.hpp"
#include "output_file.hpp"
#include "schema.hpp"
#if BRIDGEMC_HAVE_MPI
#include "cluster_runner.hpp"
#endif

namespace {

const char* kUsage =
    "usage: bridgemc <command> [options]\n"
    "\n"
    "commands:\n"
    "  modes CONFIG      natural frequencies and mode shapes of the deck\n"
    "  vehicles [NAME]   the vehicle library; one vehicle's modes and axle loads\n"
    "  simulate CONFIG   one coupled crossing: DAF at every point, wheel forces\n"
    "  converge CONFIG|STUDY\n"
    "                    its settings against finer ones, on common random roads; a study's\n"
    "                    cells on their own samples, and the samples each cell needs\n"
    "  bench [CONFIG]    speed of the engine: sims/s and ns per time step\n"
    "  study run|resume|status|report|verify|replay\n"
    "                    Monte Carlo studies over random roads, stored in SQLite: run, resume,\n"
    "                    watch, report, check every stored number, replay one sample\n"
    "\n"
    "bridgemc <command> --help shows a command's options; bridgemc --version its version;\n"
    "man -l build/bridgemc.1 all of them (installed: man bridgemc, with the shell's completion).";

}  // namespace

int main(int argc, char** argv) {
  using namespace bridgemc::cli;
#if BRIDGEMC_HAVE_MPI
  // MPI starts only under a launcher with more ranks (cluster_runner.hpp); there only `study
  // run` and `study resume` have something for every rank to do.
  bridgemc::study::MpiWorld mpi(&argc, &argv);
  if (mpi.mismatched()) {
    std::cerr << "bridgemc: started by an MPI launcher with " << mpi.launcher_ranks()
              << " ranks, but MPI sees this process alone: a launcher of another MPI than the "
                 "one bridgemc was built with (Open MPI's mpirun starts it); nothing was run"
              << std::endl;
    return kBadInput;
  }
  if (mpi.active() && !(argc >= 3 && !std::strcmp(argv[1], "study") &&
                        (!std::strcmp(argv[2], "run") || !std::strcmp(argv[2], "resume")))) {
    if (mpi.rank() == 0)
      std::cerr << "bridgemc: under an MPI launcher with " << mpi.size()
                << " ranks only `study run` and `study resume` run (on every rank); run "
                   "anything else as one process"
                << std::endl;
    return kBadInput;
  }
#endif
  const std::map<std::string, Command> commands = {
      {"modes", RunModes},       {"vehicles", RunVehicles}, {"simulate", RunSimulate},
      {"converge", RunConverge}, {"bench", RunBench},       {"study", RunStudyCommand}};
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::cout << kUsage << std::endl;
    return argc < 2 ? kBadInput : kOk;
  }
  if (!std::strcmp(argv[1], "--version")) {
    // The program's version (the one a study file records), the study file's schema it writes,
    // and what it was built with.
#if defined(__clang__)
    const std::string compiler = std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
    const std::string compiler = std::string("GCC ") + __VERSION__;
#else
    const std::string compiler = "an unknown compiler";
#endif
    std::cout << "bridgemc " << BRIDGEMC_VERSION << "\n"
              << "study file schema " << bridgemc::storage::kSchemaVersion
              << " (older files are read, and brought to it when resumed)\n"
              << "built " << BRIDGEMC_BUILD_TYPE << " with " << compiler << ", Eigen "
              << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION
              << std::endl;
    return kOk;
  }
  const std::string name = argv[1];
  auto it = commands.find(name);
  if (it == commands.end()) {
    std::cerr << "bridgemc: unknown command '" << name << "'\n" << kUsage << std::endl;
    return kBadInput;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  // What a command printed must have reached its output: a full disk or a closed pipe under
  // stdout is a file that cannot be written (exit 3), not a success.
  auto written = [&](int code) {
    std::cout.flush();
    if (std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout.good()) return code;
    std::cerr << "bridgemc " << name << ": error: its output could not be written ("
              << std::strerror(errno) << ")" << std::endl;
    return static_cast<int>(kIoError);
  };
  try {
    return written(it->second(args));
  } catch (const bridgemc::ConfigError& e) {
    std::cerr << "bridgemc " << name << ": " << e.what() << std::endl;
    return kBadInput;
  } catch (const UsageError& e) {
    std::cerr << "bridgemc " << name << ": " << e.what() << std::endl;
    return kBadInput;
  } catch (const bridgemc::study::FileError& e) {
    std::cerr << "bridgemc " << name << ": " << e.what() << std::endl;
    return kIoError;
  } catch (const std::bad_alloc&) {
    // Every planned size is bounded (limits.hpp); this is a machine with less memory free than
    // the plan assumed.
    std::cerr << "bridgemc " << name
              << ": error: out of memory (the configuration needs more memory than is free)"
              << std::endl;
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "bridgemc " << name << ": error: " << e.what() << std::endl;
    return kFailed;
  }
}
