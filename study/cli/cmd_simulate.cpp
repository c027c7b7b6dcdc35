// bridgemc simulate CONFIG [overrides] [--json] [--history FILE.csv]
#include <cstdio>
#include <fstream>
#include <iostream>

#include "bridgemc/case_runner.hpp"
#include "cli_common.hpp"
#include "history_recorder.hpp"
#include "run_overrides.hpp"

namespace bridgemc::cli {

int RunSimulate(const std::vector<std::string>& args) {
  po::options_description o("simulate options");
  o.add_options()("config", po::value<std::string>()->required(), "case configuration (JSON)")(
      "json", "print one JSON object instead of tables")("history", po::value<std::string>(),
                                                         "write the time history to FILE.csv");
  po::variables_map vm;
  const char* usage =
      "bridgemc simulate CONFIG [--speed KMH] [--path Y_M | --load-case K] [--modes N | --fmax "
      "HZ]\n"
      "  [--dt S] [--damping XI] [--mass KG] [--ar AR | --road-class C] [--seed S] [--phases "
      "FILE]\n"
      "  [--terms N] [--coupling iterative|direct] [--contact linear|unilateral] [--patch M]\n"
      "  [--json] [--history FILE.csv]";
  if (!ParseRunCommand(args, &o, usage, &vm)) return kOk;

  RunChoice choice;
  const CaseConfig config = LoadRunCase(vm, &choice);
  const bool with_history = vm.count("history") > 0;
  const double steps = PlannedSteps(config, config.vehicle, config.run.speed_kmh);
  RequireMemory(PlannedMemoryBytes(config, 1, with_history ? steps : 0),
                with_history ? "--history" : "configuration");
  // The history file is opened before the run: an unwritable path must not cost a run.
  std::unique_ptr<study::OutputFile> history_file;
  if (with_history)
    history_file =
        std::make_unique<study::OutputFile>(vm["history"].as<std::string>(), "--history");

  CaseRunner runner(config);
  std::vector<std::string> warnings = runner.warnings();
  const double A_r = config.road.EffectiveAr();
  for (auto& w : runner.CheckSpeed(config.run.speed_kmh, A_r > 0,
                                   vm.count("speed") ? "--speed" : "run.speed_kmh"))
    warnings.push_back(std::move(w));
  PrintWarnings("simulate", warnings);
  const auto crossing = runner.MakeCrossingFor(choice.mass, choice.path_y, config.run.speed_kmh);
  const SampleRandom random(config.road.seed, 0, 0);
  const RoadSample road = runner.DrawRoad(A_r, random, crossing->road_tracks() / 2);
  RunWorkspace ws;
  HistoryRecorder history(crossing->effects(), crossing->vehicle());
  RunSummary result =
      runner.Run(*crossing, config.run.speed_kmh, road, &ws, with_history ? &history : nullptr);
  if (with_history) history.Write(history_file.get());

  if (vm.count("json")) {
    const double mass =
        config.vehicle.WithMass(choice.mass > 0 ? choice.mass : config.vehicle.ReferenceMass())
            .ReferenceMass();
    Json j = RunJson(result, runner.config(), runner, *crossing, choice.path_y, mass);
    PrintJson(j);
  } else {
    std::printf("%s on a %d-span deck, load path y = %.4f m, %d modes, dt = %g s, %s coupling\n",
                crossing->vehicle().name.c_str(), static_cast<int>(config.deck.spans.size()),
                choice.path_y, runner.modes()->count(), config.solver.dt,
                CouplingName(config.solver.coupling).c_str());
    const int n = runner.modes()->count();
    std::printf("settings: %s\n",
                DescribeSettings(runner.accuracy(), n, runner.modes()->frequencies_hz()(n - 1),
                                 runner.config().solver.dt)
                    .c_str());
    std::cout << result.FullReport();
  }
  return result.ok ? kOk : kFailed;
}

}  // namespace bridgemc::cli
