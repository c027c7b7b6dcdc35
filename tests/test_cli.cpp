// The program as a user runs it: output formats, exit codes, and errors that name the field.
#include <catch2/catch.hpp>

#include "bridgemc/vehicle_library.hpp"
#include "test_util.hpp"

using nlohmann::json;
using testutil::Exe;
using testutil::Run;

TEST_CASE("bridgemc --version prints the project's version, and the help lists every command",
          "[cli]") {
  // The version CMake's project() gives is the one a study file records (study_runner.cpp).
  const auto v = Run(Exe() + " --version");
  CHECK(v.exit_code == 0);
  // Its first line is the version; then the schema it writes and the build.
  CHECK(v.std_out.rfind(std::string("bridgemc ") + BRIDGEMC_PROJECT_VERSION + "\n", 0) == 0);
  CHECK_THAT(v.std_out, Catch::Contains("study file schema 7"));
  CHECK_THAT(v.std_out, Catch::Contains("built "));
  CHECK_THAT(v.std_out, Catch::Contains("Eigen 3."));
  const auto h = Run(Exe() + " --help");
  CHECK(h.exit_code == 0);
  for (const char* command : {"modes", "vehicles", "simulate", "converge", "bench", "run", "resume",
                              "status", "report", "verify", "replay", "--version"})
    CHECK_THAT(h.std_out, Catch::Contains(command));
}

TEST_CASE("bridgemc modes prints a table and ascending JSON frequencies", "[cli]") {
  const std::string cfg = testutil::Source("examples/paper.json");
  const auto table = Run(Exe() + " modes " + cfg);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("bending") && Catch::Contains("torsion"));
  const auto js = Run(Exe() + " modes " + cfg + " --json --modes 12");
  REQUIRE(js.exit_code == 0);
  const json j = json::parse(js.std_out);
  const auto f = j["frequencies_hz"].get<std::vector<double>>();
  REQUIRE(f.size() == 12);
  CHECK(std::is_sorted(f.begin(), f.end()));
  CHECK(f[0] == Approx(4.1212).epsilon(1e-4));
  CHECK(j["modes"][1]["kind"] == "torsion");
  CHECK(j["modes"][0]["longitudinal_half_waves"] == 3);
  const auto fmax = json::parse(Run(Exe() + " modes " + cfg + " --json --fmax 30").std_out);
  CHECK(fmax["frequencies_hz"].size() == 25);
}

TEST_CASE("bad configurations stop with exit code 2 and the field's name", "[cli]") {
  testutil::TempDir dir;
  json j = testutil::PaperJson();
  j["deck"]["spans"][1] = 0;
  testutil::WriteJson(dir.File("bad.json"), j);
  const auto r = Run(Exe() + " modes " + dir.File("bad.json"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("deck.spans[1]: must be > 0"));
  CHECK(Run(Exe() + " modes").exit_code == 2);
  CHECK(Run(Exe() + " modes " + dir.File("none.json")).exit_code == 2);
  CHECK(Run(Exe() + " modes " + testutil::Source("examples/paper.json") + " --modes 0").exit_code ==
        2);
  CHECK(Run(Exe() + " frobnicate").exit_code == 2);
}

TEST_CASE("bridgemc simulate --json carries the documented fields", "[cli]") {
  const std::string cfg = testutil::Source("examples/paper.json");
  const auto r =
      Run(Exe() + " simulate " + cfg + " --json --speed 90 --load-case 1 --road-class B --seed 4");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.std_out);
  for (const char* key : {"points", "wheels", "lift_off_steps", "steps", "wall_s"})
    CHECK(j.contains(key));
  REQUIRE(j["points"].size() == 15);
  for (const char* key : {"label", "x", "y", "daf", "w_dyn_max_abs", "w_sta_max_abs"})
    CHECK(j["points"][0].contains(key));
  REQUIRE(j["wheels"].size() == 6);
  for (const char* key : {"wheel", "static_N", "max_N", "min_N", "dlc"})
    CHECK(j["wheels"][0].contains(key));
  CHECK(j["load_path_y"].get<double>() == Approx(1.3715));
  CHECK(j["speed_kmh"].get<double>() == Approx(90.0));
  CHECK(j["steps"].get<long>() == 3378);  // 84.45 m / (25 m/s * 1 ms): the last axle leaves at 3378
  // Same inputs, same numbers.
  const json again = json::parse(
      Run(Exe() + " simulate " + cfg + " --json --speed 90 --load-case 1 --road-class B --seed 4")
          .std_out);
  CHECK(again["points"] == j["points"]);
}

TEST_CASE("bridgemc simulate --history writes every step, --phases replays a road", "[cli]") {
  testutil::TempDir dir;
  const std::string cfg = testutil::Source("examples/paper.json");
  const auto r = Run(Exe() + " simulate " + cfg + " --history " + dir.File("h.csv"));
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir.File("h.csv"));
  std::string header, line;
  std::getline(in, header);
  CHECK_THAT(header,
             Catch::StartsWith("t_s,front_x_m,w_S1G1_m,") &&
                 Catch::Contains(",P_5_N,P_6_N,a_z_v_m_per_s2,a_theta_v_rad_per_s2,") &&
                 Catch::EndsWith(",a_z_5_m_per_s2,a_z_6_m_per_s2,F_s1L_N,F_s1R_N,F_s2L_N,F_s2R_N"));
  CHECK_THAT(header, Catch::Contains(",w_S3G5_m,Mx:S1G1_N_m_per_m,") &&
                         Catch::Contains(",M:P2_N_m,") && Catch::Contains(",R:P1_N,"));
  // Which column is the pier moment over support 2?
  std::vector<std::string> columns;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
  }
  const auto pier = std::find(columns.begin(), columns.end(), "M:P2_N_m") - columns.begin();
  long rows = 0;
  double pier_max = -1e300, pier_min = 1e300;
  while (std::getline(in, line)) {
    ++rows;
    std::stringstream ls(line);
    std::string cell;
    for (long c = 0; std::getline(ls, cell, ','); ++c)
      if (c == pier) {
        pier_max = std::max(pier_max, std::stod(cell));
        pier_min = std::min(pier_min, std::stod(cell));
      }
  }
  CHECK(rows == 3042);  // t = 0 and 3041 steps
  // The history is the run the summary describes: its pier-moment extremes are the summary's
  // (the CSV holds 9 significant digits).
  const json js = json::parse(Run(Exe() + " simulate " + cfg + " --json").std_out);
  for (const auto& e : js["effects"])
    if (e["label"] == "M:P2") {
      CHECK(pier_max == Approx(e["dyn_max"].get<double>()).epsilon(1e-8));
      CHECK(pier_min == Approx(e["dyn_min"].get<double>()).epsilon(1e-8));
      CHECK(pier_min < 0);  // hogging over the pier
    }

  std::vector<double> phases(120);
  for (std::size_t i = 0; i < phases.size(); ++i)
    phases[i] = 0.37 * static_cast<double>(i * i % 17);
  testutil::WriteJson(dir.File("phases.json"), phases);
  const auto a = Run(Exe() + " simulate " + cfg + " --json --phases " + dir.File("phases.json"));
  const auto b = Run(Exe() + " simulate " + cfg + " --json --phases " + dir.File("phases.json") +
                     " --seed 99");
  REQUIRE(a.exit_code == 0);
  const json ja = json::parse(a.std_out), jb = json::parse(b.std_out);
  CHECK(ja["road_terms"] == 120);
  CHECK(ja["points"] == jb["points"]);  // explicit phases make the seed irrelevant
}

TEST_CASE("bridgemc simulate refuses bad input with exit code 2 and names it", "[cli]") {
  const std::string sim = Exe() + " simulate " + testutil::Source("examples/paper.json");
  auto check = [&](const std::string& args, const std::string& message) {
    const auto r = Run(sim + " " + args);
    INFO(args << " -> " << r.out);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out, Catch::Contains(message));
  };
  check("--speed -5", "--speed: must be > 0");
  check("--load-case 4", "run.load_case: there are only 3 load paths");
  check("--road-class Q", "road.class: must be one of A, B, C, D, E, F, G, H");
  check("--coupling fast", "--coupling: must be \"direct\" or \"iterative\"");
  check("--path 20", "--path: must be on the deck");
  check("--path 0.2", "wheel 4 runs at y = -0.7 m, off the deck");
  check("--dt 0", "--dt: must be > 0");
  check("--damping 1.5", "deck.damping_ratio: must be in [0, 1)");
  check("--ar 1e-4 --road-class C", "--ar and --road-class exclude each other");
  check("--terms 10 --phases /nonexistent.json", "/nonexistent.json: cannot open file");
}

TEST_CASE("a run that fails exits 1 and prints no number for it", "[cli]") {
  // The paper's iterative coupling allowed one iteration a step cannot converge: a legal
  // configuration whose run fails (a diverging road is refused before it runs).
  testutil::TempDir dir;
  json c = testutil::PaperJson();
  c["solver"]["coupling"] = "iterative";
  c["solver"]["max_iterations"] = 1;
  testutil::WriteJson(dir.File("strict.json"), c);
  const auto r = Run(Exe() + " simulate " + dir.File("strict.json") + " --json");
  CHECK(r.exit_code == 1);
  const json j = json::parse(r.std_out);
  CHECK(j["ok"] == false);
  CHECK_THAT(j["error"].get<std::string>(), Catch::Contains("did not converge"));
  CHECK(j["points"][0]["daf"].is_null());
}

TEST_CASE("bridgemc bench reports sims/s and ns per step", "[cli]") {
  const auto r = Run(Exe() + " bench --seconds 0.3 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.std_out);
  CHECK(j["sims_per_s"].get<double>() > 0);
  CHECK(j["ns_per_step"].get<double>() > 0);
  CHECK(j["modes"] == 25);
  CHECK(j["failed"] == 0);
  CHECK(j["steps_per_sim"].get<double>() == 3041.0);
  CHECK(j["effects"] == 58);
  const auto d = Run(Exe() + " bench --sims 16 --deflections-only --json");
  REQUIRE(d.exit_code == 0);
  CHECK(json::parse(d.std_out)["effects"] == 15);
  // The writer's benchmark (a measurement, not a timed test): it commits every record it makes.
  const auto w = Run(Exe() + " bench --writer --effects 7 --samples 2000 --json");
  REQUIRE(w.exit_code == 0);
  const json wj = json::parse(w.std_out);
  CHECK(wj["samples"] == 2000);
  CHECK(wj["effects"] == 7);
  CHECK(wj["samples_per_s"].get<double>() > 0);
  CHECK(Run(Exe() + " bench --writer --sims 5").exit_code == 2);
  // The same through the wire format and rank 0's gate: every record decoded and accepted.
  const auto ww = Run(Exe() + " bench --writer --wire --effects 7 --samples 2000 --json");
  REQUIRE(ww.exit_code == 0);
  CHECK(json::parse(ww.std_out)["samples"] == 2000);
  CHECK(json::parse(ww.std_out)["wire"] == true);
  CHECK(Run(Exe() + " bench --wire --sims 5").exit_code == 2);
}

TEST_CASE("a braking vehicle: its run is longer, and one that would stop on the deck is refused",
          "[cli]") {
  testutil::TempDir dir;
  json braking = testutil::PaperJson();
  braking["vehicle"]["acceleration_mps2"] = -2.0;
  testutil::WriteJson(dir.File("braking.json"), braking);
  const auto r = Run(Exe() + " simulate " + dir.File("braking.json") + " --json --ar 0");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.std_out);
  CHECK(j["acceleration_mps2"] == -2.0);
  // 84.45 m from 27.78 m/s at -2 m/s^2: t = (27.78 - sqrt(27.78^2 - 2 * 2 * 84.45)) / 2 = 3.33 s.
  const double v0 = 100 / 3.6, d = 78 + 6.45;
  const double t = (v0 - std::sqrt(v0 * v0 - 4 * d)) / 2;
  CHECK(j["steps"].get<long>() == static_cast<long>(std::ceil(t / 0.001 - 1e-9)));
  // At 30 km/h it stops after 17.4 m.
  const auto stop = Run(Exe() + " simulate " + dir.File("braking.json") + " --speed 30");
  CHECK(stop.exit_code == 2);
  CHECK_THAT(stop.out, Catch::Contains("at 30 km/h with vehicle.acceleration_mps2 = -2") &&
                           Catch::Contains("the vehicle stops after 17.3611 m"));
  braking["vehicle"]["acceleration_mps2"] = -20.0;
  testutil::WriteJson(dir.File("hard.json"), braking);
  const auto hard = Run(Exe() + " simulate " + dir.File("hard.json"));
  CHECK(hard.exit_code == 2);
  CHECK_THAT(hard.out, Catch::Contains("vehicle.acceleration_mps2: must be <= 10"));
}

TEST_CASE("solver.approach takes metres or \"auto\", nothing else", "[cli]") {
  testutil::TempDir dir;
  json c = testutil::PaperJson();
  c["solver"]["approach"] = "soon";
  testutil::WriteJson(dir.File("bad.json"), c);
  const auto bad = Run(Exe() + " simulate " + dir.File("bad.json"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Catch::Contains("solver.approach: must be a length in m or \"auto\""));
  c["solver"]["approach"] = "auto";
  testutil::WriteJson(dir.File("auto.json"), c);
  const auto run_up = Run(Exe() + " simulate " + dir.File("auto.json") + " --json --ar 0");
  REQUIRE(run_up.exit_code == 0);
  // 6.17 s of run-up at 100 km/h before the 84.45 m the paper's start drives.
  CHECK(json::parse(run_up.std_out)["steps"].get<long>() > 9000);
}

TEST_CASE("bad vehicles and traffic stop simulate with exit code 2 and their field", "[cli]") {
  testutil::TempDir dir;
  auto run = [&](const json& j) {
    testutil::WriteJson(dir.File("case.json"), j);
    return Run(Exe() + " simulate " + dir.File("case.json"));
  };
  json base = testutil::PaperJson();
  // An articulated vehicle whose fifth wheel is outside both bodies.
  json art = base;
  art["vehicle"] = json::parse(bridgemc::LibraryVehicleJson("hs20_44"));
  art["vehicle"]["trailers"][0]["hitch_x"] = 4.0;
  auto r = run(art);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out,
             Catch::Contains("vehicle.trailers[0].hitch_x: the hitch at x = 4 m lies outside"));
  // A gap that puts vehicles on top of each other, and an offset that does.
  json on_top = base;
  on_top["traffic"] = json::parse(R"([{"lane": 1}, {"lane": 1, "offset_m": 2}])");
  r = run(on_top);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("traffic[1].offset_m: puts vehicle 1 on vehicle 0"));
  on_top["traffic"] = json::parse(R"([{"lane": 1}, {"lane": 1, "gap_m": 0}])");
  r = run(on_top);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("traffic[1].gap_m: must be > 0"));
  // A lane that is not on the deck: no such load path; a path off the deck.
  json lane = base;
  lane["traffic"] = json::parse(R"([{"lane": 1}, {"lane": 7}])");
  r = run(lane);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("traffic[1].lane: there are only 3 load paths"));
  // An unknown library name.
  json unknown = base;
  unknown["vehicle"] = "hs25";
  r = run(unknown);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("vehicle: \"hs25\" is not a library vehicle (h20_44, "
                                    "hl93_tandem, hs20_44, hs20_44_14ft"));
  // And the library by name runs.
  json named = base;
  named["vehicle"] = "type_3s2";
  CHECK(run(named).exit_code == 0);
}

TEST_CASE(
    "bridgemc converge: the paper's stated 25 modes fall short on a rough road, the chosen "
    "settings do not, and it says which refinement moves what",
    "[cli]") {
  // Paired runs on common roads (docs/accuracy.md): 25 modes and 1 ms against modes to 1.5 x
  // their reach, dt / 2 and ten more static terms. The pier's reaction moves by more than the
  // tolerance when the modes are refined (measured 4-9 %: its dynamic part above 29 Hz); with
  // the settings chosen (and the default static basis, whose elements across converge a moment
  // beside a wheel: Mx:S2G3 is checked with them) it moves by less than half of it.
  testutil::TempDir dir;
  json j = testutil::PaperJson();
  const auto stated = Run(Exe() + " converge " + testutil::Source("examples/paper.json") +
                          " --roads 3 --effects S2G3,R:P2 --json");
  CHECK(stated.exit_code == 1);  // not within the tolerance
  const json s = json::parse(stated.std_out);
  CHECK(s["within_tolerance"] == false);
  CHECK(s["roads"] == 3);
  REQUIRE(s["effects"].size() == 2);
  CHECK(s["effects"][1]["effect"] == "R:P2");
  CHECK(std::abs(s["effects"][1]["modes"]["mean_change"].get<double>()) > 0.01);
  CHECK(s["settings"]["modes"] == 25);
  CHECK(s["settings"]["modes_chosen"] == false);
  j["deck"].erase("modes");
  j["solver"].erase("dt");
  j["deck"]["basis"].erase("static_transverse_terms");  // the static basis's elements
  testutil::WriteJson(dir.File("auto.json"), j);
  const auto chosen = Run(Exe() + " converge " + dir.File("auto.json") +
                          " --roads 3 --effects R:P2,V:P2,M:P2,Mx:S2G3 --json");
  const json c = json::parse(chosen.std_out);
  CHECK(c["settings"]["modes_chosen"] == true);
  CHECK(c["settings"]["dt_chosen"] == true);
  for (const json& e : c["effects"]) {
    for (const char* r : {"modes", "dt", "static_elements"}) {
      INFO(e["effect"] << " " << r << ": " << e[r].dump());
      CHECK(std::abs(e[r]["mean_change"].get<double>()) < 0.005);
    }
  }
  CHECK(chosen.exit_code == 0);
  CHECK(Run(Exe() + " converge " + dir.File("auto.json") + " --roads 1").exit_code == 2);
  CHECK(Run(Exe() + " converge " + dir.File("auto.json") + " --effects \"\"").exit_code == 2);
  CHECK_THAT(Run(Exe() + " converge " + dir.File("auto.json") + " --effects X:Y").out,
             Catch::Contains("--effects: the case has no effect \"X:Y\""));
}
