// The program as a user runs it: output formats, exit codes, and errors that name the field.
#include <catch2/catch.hpp>

#include "test_util.hpp"

using nlohmann::json;
using testutil::Exe;
using testutil::Run;

TEST_CASE("bridgemc modes prints a table and ascending JSON frequencies", "[cli]") {
  const std::string cfg = testutil::Source("examples/paper.json");
  const auto table = Run(Exe() + " modes " + cfg);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Catch::Contains("bending") && Catch::Contains("torsion"));
  const auto js = Run(Exe() + " modes " + cfg + " --json --modes 12");
  REQUIRE(js.exit_code == 0);
  const json j = json::parse(js.out);
  const auto f = j["frequencies_hz"].get<std::vector<double>>();
  REQUIRE(f.size() == 12);
  CHECK(std::is_sorted(f.begin(), f.end()));
  CHECK(f[0] == Approx(4.1212).epsilon(1e-4));
  CHECK(j["modes"][1]["kind"] == "torsion");
  CHECK(j["modes"][0]["longitudinal_half_waves"] == 3);
  const auto fmax = json::parse(Run(Exe() + " modes " + cfg + " --json --fmax 30").out);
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
