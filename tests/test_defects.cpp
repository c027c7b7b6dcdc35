// Local road defects (RoadConfig::defects): a bump crossed on the approach against an
// independent integration of the sprung mass that meets it, superposition on the linear model,
// and refusals.
#include <catch2/catch.hpp>
#include <cmath>

#include "bridgemc/config_error.hpp"
#include "engine_cases.hpp"

using namespace bridgemc;

namespace {

// Every step's contact forces (and effects) of an observed run.
class Recorder : public StepObserver {
 public:
  void Begin(long steps, int outputs, int contacts) override {
    outputs_ = outputs, contacts_ = contacts;
    forces.reserve(static_cast<std::size_t>(steps) * contacts);
    values.reserve(static_cast<std::size_t>(steps) * outputs);
  }
  void Step(double t, double, const double* out, const double* p) override {
    times.push_back(t);
    values.insert(values.end(), out, out + outputs_);
    forces.insert(forces.end(), p, p + contacts_);
  }
  std::vector<double> times, values, forces;
  int outputs_ = 0, contacts_ = 0;
};

Recorder Observe(const CaseConfig& c, double A_r) {
  CaseRunner runner(c);
  const auto crossing = runner.MakeCrossingFor(0, c.load_paths[c.run.load_case - 1].y);
  const RoadSample road = DrawRoadSample(c.road, runner.terms(), A_r, SampleRandom(5, 0, 0));
  RunWorkspace ws;
  Recorder rec;
  REQUIRE(runner.Run(*crossing, c.run.speed_kmh, road, &ws, &rec).ok);
  return rec;
}

}  // namespace

TEST_CASE("a bump on the approach: the sprung mass's force as an independent integration gives it",
          "[unit][physics]") {
  // Biggs' sprung mass (m, k, c) at 36 km/h over a 2 cm, 1 m cosine bump 20 m before the deck:
  // the wheel is off the deck, so the contact force is P = m g + k (r - z) + c (r' - z') with
  // m z'' = k (r - z) + c (r' - z'), which RK4 integrates here at a tenth of the engine's step.
  // Newmark at dt = 0.2 ms against RK4: the bump's content reaches ~20 Hz, 250 steps a period,
  // a relative error ~(pi^2/12)(dt/T)^2 ~ 1e-5; tolerance 1e-3 of the force's largest change.
  CaseConfig c = testcase::Paper();
  c.deck.modes.count = 6;
  c.vehicle = VehicleConfig{};
  c.vehicle.type = VehicleType::kSprungMass;
  c.vehicle.sprung = SprungMassConfig{5750.0, 1.595e6, 2.0e4, 0.0};
  c.road.iso_class.clear();
  c.road.A_r = 0;
  c.road.defects = {RoadDefect{-20.0, 0.02, 1.0, DefectShape::kCosine}};
  c.solver.dt = 2e-4;
  c.solver.approach_auto = false;
  c.solver.approach = 30.0;
  c.run.speed_kmh = 36.0;
  const Recorder rec = Observe(c, 0.0);
  const double m = 5750, k = 1.595e6, cc = 2.0e4, g = c.vehicle.gravity, v = 10.0;
  // The bump written out here, not read from the engine: r = h (1 - cos(2 pi u)) / 2 over
  // u = (x - x0) / L in (0, 1), r' its time derivative at speed v.
  auto road = [&](double t, double* r, double* rp) {
    const double u = (-30.0 + v * t - (-20.0)) / 1.0;
    const bool on = u > 0 && u < 1;
    *r = on ? 0.01 * (1 - std::cos(2 * M_PI * u)) : 0.0;
    *rp = on ? 0.01 * 2 * M_PI * std::sin(2 * M_PI * u) * v / 1.0 : 0.0;
  };
  // z, z' relative to the static equilibrium.
  double z = 0, zd = 0, t = 0;
  const double h = c.solver.dt / 10;
  auto accel = [&](double tt, double zz, double zzd) {
    double r, rp;
    road(tt, &r, &rp);
    return (k * (r - zz) + cc * (rp - zzd)) / m;
  };
  double largest = 0, worst = 0;
  for (std::size_t s = 0; s < rec.times.size(); ++s) {
    while (t < rec.times[s] - 1e-12) {
      const double k1 = zd, l1 = accel(t, z, zd);
      const double k2 = zd + h / 2 * l1, l2 = accel(t + h / 2, z + h / 2 * k1, zd + h / 2 * l1);
      const double k3 = zd + h / 2 * l2, l3 = accel(t + h / 2, z + h / 2 * k2, zd + h / 2 * l2);
      const double k4 = zd + h * l3, l4 = accel(t + h, z + h * k3, zd + h * l3);
      z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      zd += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
      t += h;
    }
    if (rec.times[s] > 2.0) break;  // the front is 10 m from the deck: the bump is long passed
    double r, rp;
    road(t, &r, &rp);
    const double P = m * g + k * (r - z) + cc * (rp - zd);
    largest = std::max(largest, std::abs(P - m * g));
    worst = std::max(worst, std::abs(rec.forces[s] - P));
  }
  INFO("largest force change " << largest << " N, worst difference " << worst << " N");
  CHECK(largest > 0.3 * k * 0.02 * 0.1);  // the bump did load the wheel
  CHECK(worst <= 1e-3 * largest);
}

TEST_CASE("defects superpose on the linear model: road + joint = road + the joint alone",
          "[unit][physics]") {
  // The paper's truck, linear contact, direct coupling: the system is linear in the road, so
  // every effect and contact force on a class-B road with a 1 cm ramp (an expansion joint) at
  // 24 m is the road's response plus the ramp's alone on a smooth road minus the smooth run's,
  // at every step, to 1e-9 of the largest value (rounding).
  CaseConfig c = testcase::Paper();
  c.deck.modes.count = 15;
  c.road.period = 400;
  c.run.speed_kmh = 80;
  CaseConfig joint = c;
  joint.road.defects = {RoadDefect{24.0, 0.01, 0.2, DefectShape::kRamp}};
  const double A_r = 1.6e-5;
  const Recorder both = Observe(joint, A_r), road = Observe(c, A_r), alone = Observe(joint, 0.0),
                 smooth = Observe(c, 0.0);
  REQUIRE(both.values.size() == road.values.size());
  double largest = 0, worst = 0, joint_effect = 0;
  for (std::size_t i = 0; i < both.values.size(); ++i) {
    const double sum = road.values[i] + (alone.values[i] - smooth.values[i]);
    largest = std::max(largest, std::abs(both.values[i]));
    worst = std::max(worst, std::abs(both.values[i] - sum));
    joint_effect = std::max(joint_effect, std::abs(alone.values[i] - smooth.values[i]));
  }
  for (std::size_t i = 0; i < both.forces.size(); ++i) {
    const double sum = road.forces[i] + (alone.forces[i] - smooth.forces[i]);
    worst = std::max(worst, std::abs(both.forces[i] - sum) * 1e-6);  // N against m-scale values
  }
  CHECK(joint_effect > 1e-3 * largest);  // the joint changes the response
  CHECK(worst <= 1e-9 * largest);
}

TEST_CASE("bad defects are refused with their field", "[unit]") {
  auto refused = [](const std::string& defects, double dt = 0.001) {
    nlohmann::json j = testutil::PaperJson();
    j["road"]["defects"] = nlohmann::json::parse(defects);
    j["solver"]["dt"] = dt;
    try {
      const CaseConfig c = ReadCaseConfig(j);
      CaseRunner runner(c);
      (void)runner.CheckSpeed(c.run.speed_kmh, true, "run.speed_kmh");
      return std::string("accepted");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  CHECK_THAT(refused(R"([{"x": 30, "height": 0.02, "length": 0}])"),
             Catch::Contains("road.defects[0].length: must be >= 0.01 m"));
  CHECK_THAT(refused(R"([{"x": 30, "height": 0.5, "length": 1}])"),
             Catch::Contains("road.defects[0].height: must be <= 0.2 m"));
  CHECK_THAT(refused(R"([{"x": 30, "height": 0.02, "length": 1, "shape": "step"}])"),
             Catch::Contains("road.defects[0].shape: must be \"ramp\" or \"cosine\""));
  // 100 km/h with dt = 5 ms crosses a 0.2 m joint in 1.4 steps: aliased, refused.
  CHECK_THAT(refused(R"([{"x": 30, "height": 0.01, "length": 0.2, "shape": "ramp"}])", 0.005),
             Catch::Contains("road.defects[0].length: 100 km/h with solver.dt = 0.005 s crosses it "
                             "in 1.44 time steps"));
  CHECK(refused(R"([{"x": 30, "height": 0.01, "length": 0.2, "shape": "ramp"}])") == "accepted");
}
