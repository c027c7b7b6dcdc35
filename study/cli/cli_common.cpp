#include "cli_common.hpp"

#include <sched.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "bridgemc/limits.hpp"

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

void PrintWarnings(const std::string& command, const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::cerr << "bridgemc " << command << ": warning: " << w << "\n";
  std::cerr.flush();
}

int UsableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int ThreadsOption(const po::variables_map& vm, const std::string& command) {
  const int threads = vm["threads"].as<int>();
  if (threads < 1) throw UsageError("--threads: must be >= 1, got " + std::to_string(threads));
  if (threads > limits::kMaxThreads)
    throw UsageError("--threads: must be <= " + std::to_string(limits::kMaxThreads) + ", got " +
                     std::to_string(threads));
  const int cores = UsableCores();
  if (threads > limits::kMaxThreadsPerCore * cores)
    throw UsageError("--threads: must be <= " + std::to_string(limits::kMaxThreadsPerCore * cores) +
                     " (" + std::to_string(limits::kMaxThreadsPerCore) +
                     " per core: this process " + "may run on " + std::to_string(cores) +
                     " cores), got " + std::to_string(threads));
  if (threads > cores)
    PrintWarnings(
        command, {"--threads: " + std::to_string(threads) + " threads on " + std::to_string(cores) +
                  " cores run no faster than " + std::to_string(cores)});
  return threads;
}

nlohmann::json MeasuredProfileJson(const CaseConfig& config, const CaseRunner& runner) {
  const MeasuredProfile& p = config.road.profile;
  const MeasuredSpectrum& m = runner.measured();
  nlohmann::json tracks = nlohmann::json::array();
  for (int side = 0; side < (p.two_tracks() ? 2 : 1); ++side) {
    const ProfileRoughness& r = runner.roughness(side);
    tracks.push_back({{"track", p.two_tracks() ? (side == 0 ? "left" : "right") : "both"},
                      {"grade_removed", m.trend_slope[side]},
                      {"gd_0_1_m3", r.gd_0_1},
                      {"A_r", r.A_r},
                      {"iso_class", r.iso_class},
                      {"waviness", r.waviness},
                      {"fit_n_low", r.n_low},
                      {"fit_n_high", r.n_high},
                      {"fit_bands", r.bands}});
  }
  return {{"source", p.source},     {"stations", p.x.size()}, {"spacing_m", p.Spacing()},
          {"x_first_m", m.x_first}, {"x_last_m", m.x_last},   {"n_max", config.road.n_max},
          {"tracks", tracks}};
}

nlohmann::json RunJson(const RunSummary& run, const CaseConfig& config, const CaseRunner& runner,
                       const Crossing& crossing, double path_y, double vehicle_mass_kg) {
  nlohmann::json j = run.ToJson();
  j["load_path_y"] = path_y;
  j["vehicle_mass_kg"] = vehicle_mass_kg;
  j["modes"] = runner.modes()->count();
  j["road_terms"] = runner.terms();
  j["coupling"] = CouplingName(config.solver.coupling);
  j["acceleration_mps2"] = crossing.vehicle().acceleration;
  j["contact"] = ContactModelName(config.contact.model);
  j["settings"] = {
      {"dt_s", config.solver.dt},
      {"modes", runner.modes()->count()},
      {"damping_ratio",
       config.deck.rayleigh.given ? Json(nullptr) : Json(config.deck.damping_ratio)},
      {"road_terms", runner.terms()},
      {"road_period_m", runner.period()},
      {"road_seed", config.road.seed},
      {"road_tracks", RoadTracksName(config.road.tracks)},
      {"coupling", CouplingName(config.solver.coupling)},
      {"contact", ContactModelName(config.contact.model)},
      {"patch_length_m", config.contact.patch_length},
      {"approach_m", crossing.Approach(run.speed_kmh / 3.6)},
      {"static_correction", config.solver.static_correction},
      {"accuracy", SettingsJson(runner.accuracy(), runner.modes()->count(),
                                runner.modes()->frequencies_hz()(runner.modes()->count() - 1),
                                config.solver.dt)}};
  if (config.deck.rayleigh.given) {
    const RayleighDamping& r = config.deck.rayleigh;
    Json modes = Json::array();
    for (int n = 0; n < runner.modes()->count(); ++n)
      modes.push_back(r.RatioAt(runner.modes()->omega()(n)));
    j["settings"]["rayleigh_damping"] = {
        {"f1_hz", r.f1_hz},         {"zeta1", r.zeta1},   {"f2_hz", r.f2_hz},    {"zeta2", r.zeta2},
        {"alpha_per_s", r.Alpha()}, {"beta_s", r.Beta()}, {"mode_ratios", modes}};
  }
  if (config.road.measured()) j["settings"]["road_profile"] = MeasuredProfileJson(config, runner);
  return j;
}

}  // namespace bridgemc::cli
