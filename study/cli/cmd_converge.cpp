// bridgemc converge CONFIG [overrides] [--roads N] [--effects L,...] [--json]
// bridgemc converge STUDY.json [--roads N] [--effects L,...] [--ci95-half-width H] [--p95-width W]
//
// The convergence check of a case's settings, as a command: the case at its settings (chosen
// from its DAF tolerance, or stated) and three times refined, one setting at a time (modes to
// 1.5 times as high, half the step, twice the static basis's elements across (ten more static
// Legendre terms where they are stated) or, on a finite-element deck, elements
// 1 / sqrt(2) the size), each on the same N random roads
// (paired: the road's draw is common, so the change is the settings' alone). Per effect and
// refinement: the mean change of the DAF with its 95 % interval over the roads and the largest
// change, and whether the settings are within the case's tolerance (accuracy.hpp). On a study:
// every cell on its own first samples (ReplaySample: the study's bits), the same refinements of
// the study's settings, and the samples each cell needs for its intervals (daf_statistics.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/json_reader.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"
#include "cli_common.hpp"
#include "daf_statistics.hpp"
#include "run_overrides.hpp"
#include "sample_worker.hpp"
#include "study_config.hpp"
#include "study_plan.hpp"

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

// The effects' labels, and which of them --effects shows (all without it).
std::vector<std::string> Labels(const CaseConfig& config) {
  std::vector<std::string> labels;
  for (const EffectConfig& e : config.effects) labels.push_back(e.label);
  return labels;
}

// The items of a comma-separated option (--effects, --cells), each non-empty: `items` names them
// in the errors ("effect labels"), `item` one of them ("label").
std::vector<std::string> ListOption(const po::variables_map& vm, const std::string& option,
                                    const std::string& items, const std::string& item) {
  const std::string given = vm[option].as<std::string>();
  if (given.empty() || given.back() == ',')
    throw UsageError("--" + option + ": give " + items + " separated by commas, got \"" + given +
                     "\"");
  std::vector<std::string> list;
  std::stringstream in(given);
  for (std::string one; std::getline(in, one, ',');) {
    if (one.empty())
      throw UsageError("--" + option + ": an empty " + item + " in \"" + given + "\"");
    list.push_back(one);
  }
  return list;
}

std::vector<char> Shown(const po::variables_map& vm, const std::vector<std::string>& labels) {
  std::vector<char> shown(labels.size(), 1);
  if (!vm.count("effects")) return shown;
  std::fill(shown.begin(), shown.end(), 0);
  for (const std::string& label : ListOption(vm, "effects", "effect labels", "label")) {
    const auto it = std::find(labels.begin(), labels.end(), label);
    if (it == labels.end()) throw UsageError("--effects: the case has no effect \"" + label + "\"");
    shown[static_cast<std::size_t>(it - labels.begin())] = 1;
  }
  return shown;
}

// One effect's DAF changes over the roads: their mean with its 95 % interval (Student's t; 0 for
// one road, which is then all there is) and the largest |change|.
Json ChangeJson(const std::vector<double>& d) {
  const long n = static_cast<long>(d.size());
  double mean = 0, worst = 0;
  for (double x : d) mean += x, worst = std::max(worst, std::abs(x));
  mean /= static_cast<double>(n);
  double var = 0;
  for (double x : d) var += (x - mean) * (x - mean);
  const double half =
      n > 1 ? study::StudentT975(n - 1) * std::sqrt(var / static_cast<double>((n - 1) * n)) : 0.0;
  return {{"mean_change", mean}, {"ci95_half_width", half}, {"max_abs_change", worst}};
}
// How far the refinement may move the DAF: |mean| + its half-width.
double Reach(const Json& change) {
  return std::abs(change["mean_change"].get<double>()) + change["ci95_half_width"].get<double>();
}

// The three refinements of a runner's settings, one setting at a time: modes to 1.5 times as
// high, half the step, and the static resolution (twice the static basis's elements across,
// ten more Legendre terms where they are stated, or finite elements 1 / sqrt(2) the size).
std::vector<Refinement> Refine(const CaseRunner& base) {
  const CaseConfig& config = base.config();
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

  return refined;
}

// What both forms print first: the settings checked and the refinements.
Json Header(const CaseRunner& base, const std::vector<Refinement>& refined) {
  const int kept = base.modes()->count();
  Json out;
  out["settings"] = SettingsJson(base.accuracy(), kept, base.modes()->frequencies_hz()(kept - 1),
                                 base.config().solver.dt);
  out["refinements"] = Json::array();
  for (const Refinement& r : refined)
    out["refinements"].push_back({{"name", r.name}, {"what", r.what}});
  return out;
}

// A study file (its JSON has a grid or a sample budget), not a case.
bool IsStudyFile(const std::string& file) {
  const Json j = ReadJsonFile(file);
  return j.is_object() && (j.contains("grid") || j.contains("samples_per_cell"));
}

// The cells --cells names (indexes, comma-separated), or all of them.
std::vector<char> CheckedCells(const po::variables_map& vm, int count) {
  std::vector<char> checked(count, vm.count("cells") ? 0 : 1);
  if (!vm.count("cells")) return checked;
  for (const std::string& item : ListOption(vm, "cells", "cell indexes", "cell index")) {
    const bool digits = item.size() <= 9 && std::all_of(item.begin(), item.end(), [](char ch) {
                          return ch >= '0' && ch <= '9';
                        });
    const int index = digits ? std::stoi(item) : -1;
    if (index < 0 || index >= count)
      throw UsageError("--cells: \"" + item + "\" is not a cell of the study (0.." +
                       std::to_string(count - 1) + ")");
    checked[index] = 1;
  }
  return checked;
}

// A target given on the command line, or the study's stopping rule's, or a default.
double Target(const po::variables_map& vm, const char* option, double stopping, double fallback) {
  const double t = vm.count(option) ? vm[option].as<double>() : stopping > 0 ? stopping : fallback;
  if (!std::isfinite(t) || !(t > 0))
    throw UsageError(std::string("--") + option + ": must be > 0, got " + Num(t));
  return t;
}

// converge STUDY: each cell's first samples (the study's own roads, vehicles and speeds: what
// `study run` stores for them, bit for bit) at the study's settings and refined, and the samples
// each cell needs for its intervals, estimated from those first samples.
int ConvergeStudy(const po::variables_map& vm, int roads) {
  const std::string file = vm["config"].as<std::string>();
  for (const auto& [name, value] : vm) {
    if (value.defaulted() || name == "config" || name == "roads" || name == "effects" ||
        name == "json" || name == "ci95-half-width" || name == "p95-width" || name == "cells")
      continue;
    throw UsageError("--" + name + ": a case's override; " + file +
                     " is a study, whose cells set their own (edit the study file)");
  }
  Json resolved;
  const study::StudyConfig config = study::LoadStudyConfig(file, &resolved);
  const double half_target = Target(vm, "ci95-half-width", config.stopping.ci95_half_width, 0.005);
  const double width_target = Target(vm, "p95-width", config.stopping.p95_ci_width, 0.02);
  const study::StudyPlan plan(config);
  PrintWarnings("converge", plan.warnings());
  const CaseRunner& base = plan.runner();
  const int kept = base.modes()->count();
  const double kept_hz = base.modes()->frequencies_hz()(kept - 1);
  const std::vector<Refinement> refined = Refine(base);
  std::vector<study::StudyConfig> configs;
  std::vector<std::unique_ptr<study::StudyPlan>> plans;
  for (const Refinement& r : refined) {
    configs.push_back(config);
    configs.back().base = r.config;
    plans.push_back(std::make_unique<study::StudyPlan>(configs.back()));
  }
  const std::vector<std::string> labels = Labels(base.config());
  const std::vector<char> shown = Shown(vm, labels);
  const std::size_t ne = labels.size();
  const std::vector<char> checked = CheckedCells(vm, static_cast<int>(plan.cells().size()));
  auto dafs_of = [&](const study::StudyConfig& c, const study::StudyPlan& p, int cell, int k) {
    const study::ReplayedSample r = study::ReplaySample(c, p, p.cells()[cell], k);
    if (!r.run.ok)
      throw std::runtime_error("cell " + std::to_string(cell) + ", sample " + std::to_string(k) +
                               ": the run failed: " + r.run.error);
    std::vector<double> d;
    for (const EffectResult& e : r.run.effects) d.push_back(e.daf);
    return d;
  };

  Json out = Header(base, refined);
  out["targets"] = {{"ci95_half_width", half_target}, {"p95_ci_width", width_target}};
  out["cells"] = Json::array();
  const double tolerance = config.accuracy.daf_tolerance;
  bool within = true;
  for (const study::Cell& cell : plan.cells()) {
    if (!checked[cell.index]) continue;
    // A smooth road's cell is one deterministic run (CellBudget): one sample is all of it.
    const int n = std::min(roads, study::CellBudget(config, cell));
    std::vector<std::vector<double>> daf(ne);
    std::vector<std::vector<std::vector<double>>> change(refined.size(),
                                                         std::vector<std::vector<double>>(ne));
    for (int k = 0; k < n; ++k) {
      const std::vector<double> at = dafs_of(config, plan, cell.index, k);
      for (std::size_t e = 0; e < ne; ++e) daf[e].push_back(at[e]);
      for (std::size_t r = 0; r < refined.size(); ++r) {
        const std::vector<double> fine = dafs_of(configs[r], *plans[r], cell.index, k);
        for (std::size_t e = 0; e < ne; ++e) change[r][e].push_back(fine[e] / at[e] - 1);
      }
    }
    Json c = {{"cell", cell.index},
              {"road", cell.road_label},
              {"speed_kmh", cell.speed_kmh},
              {"load_path", cell.load_path},
              {"vehicle_mass_kg", cell.vehicle_mass_kg},
              {"traffic", cell.traffic_label},
              {"samples", n}};
    c["effects"] = Json::array();
    long need_mean = n < 2 ? 1 : 0, need_p95 = n < 2 ? 1 : 0;
    for (std::size_t e = 0; e < ne; ++e) {
      if (!shown[e]) continue;
      const study::DafSummary s = study::Summarise(daf[e]);
      Json row = {{"effect", labels[e]}, {"mean_daf", s.mean}};
      for (std::size_t r = 0; r < refined.size(); ++r) {
        row[refined[r].name] = ChangeJson(change[r][e]);
        within = within && Reach(row[refined[r].name]) <= tolerance;
      }
      if (n >= 2) {
        // The Gumbel's scale by maximum likelihood where the pilot allows a fit, else by its
        // moments (scale = std sqrt(6) / pi).
        const study::GumbelFit g = study::FitGumbel(daf[e]);
        const double scale = std::isfinite(g.scale) ? g.scale : s.std * std::sqrt(6.0) / M_PI;
        row["std_daf"] = s.std;
        row["gumbel_scale"] = scale;
        row["samples_for_mean"] = study::SamplesForMeanInterval(s.std, half_target);
        row["samples_for_p95"] =
            study::SamplesForP95Interval(scale, width_target, study::MinSamplesForP95Interval());
        need_mean = std::max(need_mean, row["samples_for_mean"].get<long>());
        need_p95 = std::max(need_p95, row["samples_for_p95"].get<long>());
      }
      c["effects"].push_back(row);
    }
    c["samples_for_mean"] = need_mean;
    c["samples_for_p95"] = need_p95;
    out["cells"].push_back(c);
  }
  out["within_tolerance"] = within;
  if (vm.count("json")) {
    PrintJson(out);
    return within ? kOk : kFailed;
  }
  std::printf("%s\n",
              DescribeSettings(base.accuracy(), kept, kept_hz, base.config().solver.dt).c_str());
  std::printf(
      "DAF change of each cell's first samples when refined (the effect that moves most: mean "
      "+- 95 %% interval), and the samples a cell needs (from those samples' spread, a Gumbel "
      "law's at the p95) for its mean's +- %s and its p95 interval %s wide:\n",
      Num(half_target).c_str(), Num(width_target).c_str());
  std::printf("  %-4s %-12s %-9s %-14s", "cell", "road", "km/h", "path");
  for (const Refinement& r : refined) std::printf("  %-32s", r.what.c_str());
  std::printf("  %s\n", "samples: mean / p95");
  for (const Json& c : out["cells"]) {
    std::printf("  %-4d %-12s %-9s %-14s", c["cell"].get<int>(),
                c["road"].get<std::string>().c_str(), Num(c["speed_kmh"].get<double>()).c_str(),
                c["load_path"].get<std::string>().c_str());
    for (const Refinement& r : refined) {
      const Json* worst = nullptr;
      for (const Json& row : c["effects"])
        if (!worst || Reach(row[r.name]) > Reach((*worst)[r.name])) worst = &row;
      char text[96] = "";
      if (worst) {
        const Json& w = (*worst)[r.name];
        std::snprintf(text, sizeof text, "%+.3f %% +- %.3f (%s)",
                      100 * w["mean_change"].get<double>(),
                      100 * w["ci95_half_width"].get<double>(),
                      (*worst)["effect"].get<std::string>().c_str());
      }
      std::printf("  %-32s", text);
    }
    std::printf("  %ld / %ld (%d run)\n", c["samples_for_mean"].get<long>(),
                c["samples_for_p95"].get<long>(), c["samples"].get<int>());
  }
  std::printf("%s the %s DAF tolerance\n", within ? "within" : "NOT within",
              (Num(100 * tolerance) + " %").c_str());
  return within ? kOk : kFailed;
}

}  // namespace

int RunConverge(const std::vector<std::string>& args) {
  po::options_description o("converge options");
  o.add_options()("config", po::value<std::string>()->required(),
                  "case or study configuration (JSON)")(
      "roads", po::value<int>()->default_value(8),
      "random roads, common to every setting (2..200); a study: its cells' first samples")(
      "effects", po::value<std::string>(), "effect labels to show, comma-separated (default: all)")(
      "ci95-half-width", po::value<double>(),
      "a study: the mean's 95 % half-width the samples are counted for (default: the study's "
      "stopping rule, else 0.005)")(
      "cells", po::value<std::string>(),
      "a study: the cells to check, by index, comma-separated (default: every cell)")(
      "p95-width", po::value<double>(),
      "a study: the p95 interval's width the samples are counted for (default: the study's "
      "stopping rule, else 0.02)")("json", "print one JSON object instead of a table");
  po::variables_map vm;
  const char* usage =
      "bridgemc converge CONFIG|STUDY [--roads N] [--effects L,...] [--json]\n"
      "  [a case: the overrides of simulate: --speed, --road-class, --modes, --dt, ...]\n"
      "  [a study: --cells I,J,..., --ci95-half-width H, --p95-width W]";
  if (!ParseRunCommand(args, &o, usage, &vm)) return kOk;
  const int roads = vm["roads"].as<int>();
  if (roads < 2 || roads > 200)
    throw UsageError("--roads: must be 2 .. 200, got " + std::to_string(roads));
  if (IsStudyFile(vm["config"].as<std::string>())) return ConvergeStudy(vm, roads);
  for (const char* study_only : {"ci95-half-width", "p95-width", "cells"})
    if (vm.count(study_only))
      throw UsageError(std::string("--") + study_only + ": a study's option; " +
                       vm["config"].as<std::string>() + " is a case");

  RunChoice choice;
  const CaseConfig config = LoadRunCase(vm, &choice);
  const double A_r = config.road.EffectiveAr();
  if (!(A_r > 0) && !config.road.measured())
    std::cerr << "bridgemc converge: note: a smooth road is one road: the roads are all alike\n";

  const CaseRunner base(config);
  PrintWarnings("converge", base.warnings());
  const int kept = base.modes()->count();
  const double kept_hz = base.modes()->frequencies_hz()(kept - 1);
  const std::vector<Refinement> refined = Refine(base);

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
  const std::vector<std::string> labels = Labels(base.config());
  const std::vector<char> shown = Shown(vm, labels);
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
  Json out = Header(base, refined);
  out["roads"] = roads;
  out["effects"] = Json::array();
  bool within = true;
  for (std::size_t e = 0; e < ne; ++e) {
    if (!shown[e]) continue;
    Json row = {{"effect", labels[e]}};
    for (std::size_t r = 0; r < refined.size(); ++r) {
      row[refined[r].name] = ChangeJson(change[r][e]);
      within = within && Reach(row[refined[r].name]) <= tolerance;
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
