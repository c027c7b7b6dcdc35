// bridgemc modes CONFIG [--modes N | --fmax HZ] [--json]
#include <cstdio>
#include <iostream>

#include "bridgemc/deck.hpp"
#include "cli_common.hpp"

namespace bridgemc::cli {

int RunModes(const std::vector<std::string>& args) {
  po::options_description o("modes options");
  o.add_options()("config", po::value<std::string>()->required(), "case configuration (JSON)")(
      "json", "print JSON instead of a table");
  AddModeOptions(&o);
  po::positional_options_description pos;
  pos.add("config", 1);
  po::variables_map vm;
  if (!Parse(args, o, pos, "bridgemc modes CONFIG [--modes N | --fmax HZ] [--json]", &vm))
    return kOk;

  CaseConfig config = LoadCaseConfig(vm["config"].as<std::string>());
  ApplyModeOptions(vm, &config);
  // Modes the case leaves to its DAF tolerance: those its run (speed, road) needs.
  if (config.deck.modes.count == 0 && config.deck.modes.fmax_hz == 0)
    ChooseSettings(&config, TopSpeedKmh(config), RoadIsRough(config));
  RequireValid(config.deck);
  const std::shared_ptr<const DeckModes> deck = MakeDeckModes(config.deck);
  const DeckModes& modes = *deck;
  const bool fe = config.deck.model == DeckModel::kFiniteElement;
  std::vector<int> per_span;
  int across = 0;
  // The mesh the deck chose (its configuration holds the element size).
  if (fe) FeMeshDivisions(modes.config(), &per_span, &across);
  const Eigen::VectorXd f = modes.frequencies_hz();

  if (vm.count("json")) {
    Json j;
    j["frequencies_hz"] = std::vector<double>(f.data(), f.data() + f.size());
    Json list = Json::array();
    for (int m = 0; m < modes.count(); ++m) {
      const ModeShapeInfo d = modes.Describe(m);
      list.push_back({{"mode", m + 1},
                      {"frequency_hz", f(m)},
                      {"longitudinal_half_waves", d.longitudinal_half_waves},
                      {"transverse_nodal_lines", d.transverse_nodal_lines},
                      {"kind", d.kind}});
    }
    j["modes"] = list;
    j["model"] = DeckModelName(config.deck.model);
    if (!fe)
      j["basis"] = {{"beam_modes", config.deck.basis.beam_modes},
                    {"transverse_terms", config.deck.basis.transverse_terms},
                    {"elements_per_span", config.deck.basis.elements_per_span},
                    {"stiffness_condition", modes.stiffness_condition()}};
    else
      j["mesh"] = {{"element", "MITC4 Reissner-Mindlin plate"},
                   {"elements_per_span", per_span},
                   {"elements_across", across},
                   {"element_size", modes.config().fe.element_size},
                   {"skew_deg", config.deck.fe.skew_deg},
                   {"stiffness_condition_bound", modes.stiffness_condition()},
                   {"girders", config.deck.fe.girders.size()},
                   {"bearings", config.deck.fe.bearings.size()}};
    if (fe && !config.deck.fe.girders.empty()) {
      // Each girder's section in every span as the elements take it.
      Json girders = Json::array();
      for (const Girder& g : config.deck.fe.girders) {
        Json spans = Json::array();
        for (std::size_t k = 0; k < config.deck.spans.size(); ++k) {
          const GirderSection s = SectionOf(g.In(k), config.deck.fe.slabs[k]);
          spans.push_back({{"area_m2", s.area},
                           {"inertia_m4", s.inertia},
                           {"torsion_m4", s.torsion},
                           {"offset_m", s.offset},
                           {"shear_area_m2", s.shear_area},
                           {"E_pa", s.E}});
        }
        girders.push_back({{"y", g.y}, {"spans", spans}});
      }
      j["girders"] = girders;
    }
    PrintJson(j);
    return kOk;
  }
  if (fe) {
    int along = 0;
    for (int n : per_span) along += n;
    std::printf(
        "deck: %zu spans, L = %.3f m, b = %.3f m, skew %.4g deg; finite elements: %d x %d MITC4 "
        "Reissner-Mindlin plates\n",
        config.deck.spans.size(), config.deck.length(), config.deck.width, config.deck.fe.skew_deg,
        along, across);
    if (!config.deck.fe.girders.empty() || !config.deck.fe.bearings.empty())
      std::printf(
          "%zu girders (eccentric Timoshenko beams, composite with the slab), %zu bearings\n",
          config.deck.fe.girders.size(), config.deck.fe.bearings.size());
  } else {
    std::printf(
        "deck: %zu spans, L = %.3f m, b = %.3f m; Ritz basis %d beam modes x %d transverse "
        "terms\n",
        config.deck.spans.size(), config.deck.length(), config.deck.width,
        config.deck.basis.beam_modes, config.deck.basis.transverse_terms);
  }
  std::printf("\n mode     f (Hz)   half-waves along x   nodal lines across   shape\n");
  for (int m = 0; m < modes.count(); ++m) {
    const ModeShapeInfo d = modes.Describe(m);
    std::printf("%5d %10.4f %20d %20d   %s\n", m + 1, f(m), d.longitudinal_half_waves,
                d.transverse_nodal_lines, d.kind.c_str());
  }
  return kOk;
}

}  // namespace bridgemc::cli
