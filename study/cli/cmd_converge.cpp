// bridgemc converge CONFIG [overrides] [--roads N] [--effects L,...] [--json]
//
// The convergence check of a case's settings, as a command: the case at its settings (chosen
// from its DAF tolerance, or stated) and three times refined, one setting at a time (modes to
// 1.5 times as high, half the step, twice the static basis's elements across (ten more static
// Legendre terms where they are stated) or, on a finite-element deck, elements
// 1 / sqrt(2) the size), each on the same N random roads
// (paired: the road's draw is common, so the change is the settings' alone). Per effect and
// refinement: the mean change of the DAF with its 95 % interval over the roads and the largest
// change, and whether the settings are within the case's tolerance (accuracy.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"
#include "cli_common.hpp"
#include "daf_statistics.hpp"
#include "run_overrides.hpp"

namespace bridgemc::cli {

namespace {

struct Refinement {
  const char* name;  // "modes", "dt", "static_terms", "static_elements", "mesh"
  CaseConfig config;
  std::string what;  // "modes to 147 Hz", ...
};

std::vector<double> Dafs(const CaseRunner& runner, const Crossing& crossing, double speed_kmh,
                         double A_r, std::uint64_t seed, int road, RunWorkspace* ws) {
  const RoadSample sample = runner.DrawRoad(
      A_r, SampleRandom(seed, 0, static_cast<std::uint64_t>(road)), crossing.road_tracks() / 2);
  const RunSummary run = runner.Run(crossing, speed_kmh, sample, ws);
  if (!run.ok)
    throw std::runtime_error("road " + std::to_string(road) + ": the run failed: " + run.error);
  std::vector<double> dafs;
  for (const EffectResult& e : run.effects) dafs.push_back(e.daf);
  return dafs;
}

}  // namespace

int RunConverge(const std::vector<std::string>& args) {
  po::options_description o("converge options");
  o.add_options()("config", po::value<std::string>()->required(), "case configuration (JSON)")(
      "roads", po::value<int>()->default_value(8),
      "random roads, common to every setting (2..200)")(
      "effects", po::value<std::string>(), "effect labels to show, comma-separated (default: all)")(
      "json", "print one JSON object instead of a table");
  AddModeOptions(&o);
  AddRunOptions(&o);
  po::positional_options_description pos;
  pos.add("config", 1);
  po::variables_map vm;
  const char* usage =
      "bridgemc converge CONFIG [--roads N] [--effects L,...] [--json]\n"
      "  [the overrides of simulate: --speed, --road-class, --modes, --dt, ...]";
  if (!Parse(args, o, pos, usage, &vm)) return kOk;

  RunChoice choice;
  const CaseConfig config = LoadRunCase(vm, &choice);
  const int roads = vm["roads"].as<int>();
  if (roads < 2 || roads > 200)
    throw UsageError("--roads: must be 2 .. 200, got " + std::to_string(roads));
  const double A_r = config.road.EffectiveAr();
  if (!(A_r > 0) && !config.road.measured())
    std::cerr << "bridgemc converge: note: a smooth road is one road: the roads are all alike\n";

  const CaseRunner base(config);
  PrintWarnings("converge", base.warnings());
  const int kept = base.modes()->count();
  const double kept_hz = base.modes()->frequencies_hz()(kept - 1);
  std::vector<Refinement> refined(3);
  refined[0] = {"modes", base.config(), ""};
  refined[0].config.deck.modes.count = 0;
  refined[0].config.deck.modes.fmax_hz = 1.5 * kept_hz;
  refined[0].what = "modes to " + Num(1.5 * kept_hz) + " Hz";
  refined[1] = {"dt", base.config(), ""};
  refined[1].config.solver.dt = base.config().solver.dt / 2;
  refined[1].what = "dt = " + Num(refined[1].config.solver.dt) + " s";
  if (config.deck.model == DeckModel::kFiniteElement) {
    // A finite-element deck's static resolution is its mesh: elements 1 / sqrt(2) the size the
    // deck has (its chosen one, or the given), twice the nodes, within kMaxFeNodes.
    refined[2] = {"mesh", base.config(), ""};
    const double h = base.modes()->config().fe.element_size / std::sqrt(2.0);
    refined[2].config.deck.fe.element_size = h;
    refined[2].what = "elements of " + Num(h) + " m";
  } else if (config.deck.basis.StaticLegendre()) {
    // A stated Legendre static basis (deck_config.hpp): ten more terms.
    refined[2] = {"static_terms", base.config(), ""};
    const int terms =
        std::min(base.config().deck.basis.StaticTerms() + 10, limits::kMaxTransverseTerms);
    refined[2].config.deck.basis.static_transverse_terms = terms;
    refined[2].what = std::to_string(terms) + " static terms";
  } else {
    // The static basis's elements across: twice as many, within the bound.
    refined[2] = {"static_elements", base.config(), ""};
    const int elements = std::min(2 * config.deck.basis.StaticElements(config.deck.width),
                                  limits::kMaxStaticElementsAcross);
    refined[2].config.deck.basis.static_elements_across = elements;
    refined[2].what = std::to_string(elements) + " static elements";
  }

  const auto crossing = base.MakeCrossingFor(choice.mass, choice.path_y, config.run.speed_kmh);
  std::vector<std::unique_ptr<CaseRunner>> runners;
  std::vector<std::shared_ptr<Crossing>> crossings;
  for (const Refinement& r : refined) {
    // Half the step keeps the deck: its modes are shared, not computed again.
    runners.push_back(std::make_unique<CaseRunner>(
        r.config, std::string(r.name) == "dt" ? base.modes() : nullptr));
    crossings.push_back(
        runners.back()->MakeCrossingFor(choice.mass, choice.path_y, config.run.speed_kmh));
  }
  std::vector<std::string> labels;
  for (const EffectConfig& e : base.config().effects) labels.push_back(e.label);
  std::vector<char> shown(labels.size(), 1);
  if (vm.count("effects")) {
    std::fill(shown.begin(), shown.end(), 0);
    std::stringstream list(vm["effects"].as<std::string>());
    const std::string given = vm["effects"].as<std::string>();
    if (given.empty() || given.back() == ',')
      throw UsageError("--effects: give effect labels separated by commas, got \"" + given + "\"");
    for (std::string label; std::getline(list, label, ',');) {
      if (label.empty()) throw UsageError("--effects: an empty label in \"" + given + "\"");
      const auto it = std::find(labels.begin(), labels.end(), label);
      if (it == labels.end())
        throw UsageError("--effects: the case has no effect \"" + label + "\"");
      shown[static_cast<std::size_t>(it - labels.begin())] = 1;
    }
  }
  // change[r][e][road] = DAF refined / DAF - 1.
  const std::size_t ne = labels.size();
  std::vector<std::vector<std::vector<double>>> change(refined.size(),
                                                       std::vector<std::vector<double>>(ne));
  RunWorkspace ws;
  const std::uint64_t seed = config.road.seed;
  for (int road = 0; road < roads; ++road) {
    const std::vector<double> at =
        Dafs(base, *crossing, config.run.speed_kmh, A_r, seed, road, &ws);
    for (std::size_t r = 0; r < refined.size(); ++r) {
      const std::vector<double> fine =
          Dafs(*runners[r], *crossings[r], config.run.speed_kmh, A_r, seed, road, &ws);
      for (std::size_t e = 0; e < ne; ++e) change[r][e].push_back(fine[e] / at[e] - 1);
    }
  }
  const double tolerance = config.accuracy.daf_tolerance;
  Json out;
  out["settings"] = SettingsJson(base.accuracy(), kept, kept_hz, base.config().solver.dt);
  out["roads"] = roads;
  out["refinements"] = Json::array();
  for (const Refinement& r : refined)
    out["refinements"].push_back({{"name", r.name}, {"what", r.what}});
  out["effects"] = Json::array();
  bool within = true;
  for (std::size_t e = 0; e < ne; ++e) {
    if (!shown[e]) continue;
    Json row = {{"effect", labels[e]}};
    for (std::size_t r = 0; r < refined.size(); ++r) {
      const std::vector<double>& d = change[r][e];
      double mean = 0, worst = 0;
      for (double x : d) mean += x, worst = std::max(worst, std::abs(x));
      mean /= roads;
      double var = 0;
      for (double x : d) var += (x - mean) * (x - mean);
      const double half = study::StudentT975(roads - 1) * std::sqrt(var / (roads - 1) / roads);
      row[refined[r].name] = {
          {"mean_change", mean}, {"ci95_half_width", half}, {"max_abs_change", worst}};
      within = within && std::abs(mean) + half <= tolerance;
    }
    out["effects"].push_back(row);
  }
  out["within_tolerance"] = within;
  if (vm.count("json")) {
    PrintJson(out);
  } else {
    std::printf("%s\n",
                DescribeSettings(base.accuracy(), kept, kept_hz, base.config().solver.dt).c_str());
    std::printf(
        "DAF change on %d common roads when refined (mean +- 95 %% interval, max |change|):\n",
        roads);
    std::printf("  %-10s", "effect");
    for (const Refinement& r : refined) std::printf("  %-30s", r.what.c_str());
    std::printf("\n");
    for (const Json& row : out["effects"]) {
      std::printf("  %-10s", row["effect"].get<std::string>().c_str());
      for (const Refinement& r : refined) {
        const Json& c = row[r.name];
        char cell[64];
        std::snprintf(
            cell, sizeof cell, "%+.3f %% +- %.3f (max %.3f)", 100 * c["mean_change"].get<double>(),
            100 * c["ci95_half_width"].get<double>(), 100 * c["max_abs_change"].get<double>());
        std::printf("  %-30s", cell);
      }
      std::printf("\n");
    }
    std::printf("%s the %s DAF tolerance\n", within ? "within" : "NOT within",
                (Num(100 * tolerance) + " %").c_str());
  }
  return within ? kOk : kFailed;
}

}  // namespace bridgemc::cli
