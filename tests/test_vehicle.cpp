// Vehicles: matrices from virtual work, checked against an independent energy, and the statics.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>

#include "bridgemc/case_config.hpp"
#include "bridgemc/config_error.hpp"
#include "bridgemc/vehicle_model.hpp"
#include "engine_cases.hpp"

using namespace bridgemc;

namespace {

// Potential energy of the paper truck's suspensions written from the geometry alone: the body
// point above each attachment moves by z_v + x theta + y alpha; a tandem suspension stretches by
// that minus the mean of its two wheels.
double SuspensionEnergy(const Eigen::VectorXd& z) {
  const double t = 0.9;  // half track
  const double front = 3.9405, tandem = -1.6095;
  auto body = [&](double x, double y) { return z(0) + x * z(1) + y * z(2); };
  double e = 0;
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? t : -t;
    const int w0 = side == 0 ? 3 : 6;  // wheels front, tandem 1, tandem 2 of this side
    const double df = body(front, y) - z(w0);
    const double dt = body(tandem, y) - 0.5 * (z(w0 + 1) + z(w0 + 2));
    e += 0.5 * 520000.0 * df * df + 0.5 * 2348000.0 * dt * dt;
  }
  return e;
}

}  // namespace

TEST_CASE("paper truck: stiffness is the Hessian of an independently written energy",
          "[unit][physics]") {
  const VehicleModel v = BuildVehicle(VehicleConfig::PaperTruck());
  REQUIRE(v.dof_count() == 9);
  // The energy is quadratic, so a central second difference is exact up to rounding.
  const double h = 1e-3;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(9);
      auto E = [&](double di, double dj) {
        Eigen::VectorXd y = z;
        y(i) += di;
        y(j) += dj;
        return SuspensionEnergy(y);
      };
      const double hess = (E(h, h) - E(h, -h) - E(-h, h) + E(-h, -h)) / (4 * h * h);
      CHECK(v.K(i, j) == Approx(hess).margin(1e-6 * 2348000.0));
    }
  }
  CHECK((v.K - v.K.transpose()).norm() == 0.0);
  CHECK((v.C - v.C.transpose()).norm() == 0.0);
  // Damping has the same pattern with the dashpot constants: C(z_v, z_v) = 2 (c1 + c2).
  CHECK(v.C(0, 0) == Approx(2 * (12194.0 + 40715.0)));
  CHECK(v.M.diagonal()(0) == 24800.0);
  CHECK(v.M.diagonal()(1) == 241359.0);
  CHECK(v.M.diagonal()(2) == 34878.46);
}

TEST_CASE("paper truck: static wheel loads from the lever rule", "[unit][physics]") {
  // Front suspension carries m_v g 1.6095 / 5.55, the tandem the rest; the walking beam splits
  // its load equally; each wheel adds its own weight. The four-legged body is statically
  // indeterminate in roll only, and the truck is symmetric, so the lever rule is exact.
  const VehicleModel v = BuildVehicle(VehicleConfig::PaperTruck());
  const double g = 9.81, mv = 24800.0;
  const double front = mv * g * 1.6095 / 5.55 / 2 + 800 * g;
  const double tandem = mv * g * 3.9405 / 5.55 / 4 + 1200 * g;
  const double expected[6] = {front, tandem, tandem, front, tandem, tandem};
  double total = 0;
  for (int k = 0; k < 6; ++k) {
    CHECK(v.contacts[k].static_load == Approx(expected[k]).epsilon(1e-10));
    total += v.contacts[k].static_load;
  }
  CHECK(total == Approx(v.weight).epsilon(1e-12));
  CHECK(v.weight == Approx((mv + 2 * (800 + 1200 + 1200)) * g));
  // Wheels 1-3 on the left (y > 0), 4-6 on the right; rear tandem axle 6.45 m behind the front.
  CHECK(v.contacts[0].y_offset == 0.9);
  CHECK(v.contacts[3].y_offset == -0.9);
  CHECK(v.contacts[2].behind_front == Approx(6.45));
  CHECK(v.length() == Approx(6.45));
}

TEST_CASE("an asymmetric truck keeps its weight on its wheels", "[unit][physics]") {
  VehicleConfig c = VehicleConfig::PaperTruck();
  c.axles[1].k_tyre = 2.5e6;  // stiffer and softer tyres change the split, never the sum
  c.suspensions[0].k = 300000.0;
  const VehicleModel v = BuildVehicle(c);
  double total = 0, moment = 0;
  for (const auto& w : v.contacts) {
    total += w.static_load;
    moment += w.static_load * (3.9405 - w.behind_front);  // about the centre of gravity
  }
  // Moments of the wheel loads about the CG balance the wheels' own weights' moments.
  double wheel_moment = 0;
  for (const auto& a : c.axles) wheel_moment += 2 * a.mass * 9.81 * a.x;
  CHECK(total == Approx(v.weight).epsilon(1e-12));
  CHECK(moment == Approx(wheel_moment).epsilon(1e-9));
}

TEST_CASE("body mass changes scale both inertias unless told not to", "[unit]") {
  const VehicleConfig paper = VehicleConfig::PaperTruck();
  const VehicleConfig light = paper.WithMass(8200.0);
  CHECK(light.body.mass == 8200.0);
  CHECK(light.body.pitch_inertia == Approx(241359.0 * 8200.0 / 24800.0));
  CHECK(light.body.roll_inertia == Approx(34878.46 * 8200.0 / 24800.0));
  VehicleConfig fixed = paper;
  fixed.scale_inertia_with_mass = false;
  CHECK(fixed.WithMass(31300.0).body.pitch_inertia == 241359.0);
}

TEST_CASE("sprung mass and moving force are vehicles too", "[unit]") {
  VehicleConfig s;
  s.type = VehicleType::kSprungMass;
  const VehicleModel sm = BuildVehicle(s);
  CHECK(sm.dof_count() == 1);
  CHECK(sm.contacts.size() == 1);
  CHECK(sm.contacts[0].static_load == Approx(5750.0 * 9.81));
  VehicleConfig f;
  f.type = VehicleType::kMovingForce;
  f.loads = {{0.0, 0.0, 1e5}, {-4.0, 0.0, 2e5}};
  const VehicleModel mf = BuildVehicle(f);
  CHECK(mf.dof_count() == 0);
  CHECK(mf.contacts[1].behind_front == 4.0);
  CHECK(mf.contacts[1].static_load == 2e5);
  CHECK(mf.contacts[0].dof == -1);
}

TEST_CASE("a body the suspensions cannot hold is refused", "[unit]") {
  VehicleConfig c = VehicleConfig::PaperTruck();
  c.suspensions[0].x = c.suspensions[1].x;  // both at one station: nothing resists pitch
  CHECK_THROWS_WITH(BuildVehicle(c), Catch::StartsWith("vehicle: cannot stand still"));
}

TEST_CASE("the run-up time: the slowest transient the road excites decays to 0.1 %",
          "[unit][physics]") {
  // A sprung mass M on k and c is the oscillator M z'' + c z' + k z = 0: underdamped, its
  // transient decays as exp(-c t / (2 M)), so it falls to 0.1 % at t = ln(1000) 2 M / c.
  VehicleConfig v;
  v.type = VehicleType::kSprungMass;
  v.sprung = {5750.0, 1.595e6, 2e4, 0.0};
  CHECK(VehicleRunUpTime(BuildVehicle(v), true) == Approx(std::log(1000.0) * 2 * 5750.0 / 2e4));
  // Overdamped (c^2 > 4 k M): the slow root, (c - sqrt(c^2 - 4 k M)) / (2 M).
  v.sprung.c = 4e5;
  const double slow = (4e5 - std::sqrt(4e5 * 4e5 - 4 * 1.595e6 * 5750.0)) / (2 * 5750.0);
  CHECK(VehicleRunUpTime(BuildVehicle(v), true) == Approx(std::log(1000.0) / slow));
  // Without damping nothing decays: refused, with what to do instead.
  v.sprung.c = 0;
  CHECK_THROWS_WITH(VehicleRunUpTime(BuildVehicle(v), true),
                    Catch::Contains("give solver.approach in m"));
  // Moving forces have no transient.
  VehicleConfig f;
  f.type = VehicleType::kMovingForce;
  f.loads = {{0.0, 0.0, 1e5}};
  CHECK(VehicleRunUpTime(BuildVehicle(f), true) == 0.0);
  // The HS20-44 (symmetric about its centreline): with one profile under both wheel tracks an
  // axle's wheels rise together, so no mode that rolls it is excited, and its run-up is its
  // slowest excited mode's (the bounce, 2.14 Hz at 2.5 %: 20.4 s); on two profiles the trailer's
  // roll (1.27 Hz, 1 % damped) sets it: 86.4 s. Every roll mode's excitation by axles is at
  // rounding level, every other's far above it.
  const VehicleModel hs = BuildVehicle(ReadVehicleConfig(Json("hs20_44")));
  CHECK(VehicleRunUpTime(hs, true) == Approx(20.40).margin(0.01));
  CHECK(VehicleRunUpTime(hs, false) == Approx(86.40).margin(0.01));
  for (const VehicleMode& m : VehicleModes(hs)) {
    const std::string dof = hs.dof_names[static_cast<std::size_t>(m.dominant_dof)];
    INFO(m.frequency_hz << " Hz, mostly " << dof);
    CHECK(m.excited_by_wheel > 1e-6);
    if (dof.rfind("alpha", 0) == 0) {
      CHECK(m.excited_by_axle < kRunUpExcited);
    } else if (m.dominant_share > 0.9) {
      CHECK(m.excited_by_axle > 1e-6);
    }
  }
}

TEST_CASE(
    "a vehicle's modes: the damped oscillator's f_n and f_d, and the DOF that holds each mode",
    "[unit][physics]") {
  // The sprung mass on k and c is M z'' + c z' + k z = 0: f_n = sqrt(k / M) / 2 pi, f_d = f_n
  // sqrt(1 - zeta^2), zeta = c / (2 sqrt(k M)), and its one DOF holds the whole mode.
  VehicleConfig v;
  v.type = VehicleType::kSprungMass;
  v.sprung = {5750.0, 1.595e6, 2e4, 0.0};
  const std::vector<VehicleMode> m = VehicleModes(BuildVehicle(v));
  REQUIRE(m.size() == 1);
  const double fn = std::sqrt(1.595e6 / 5750.0) / (2 * std::numbers::pi);
  const double zeta = 2e4 / (2 * std::sqrt(1.595e6 * 5750.0));
  CHECK(m[0].frequency_hz == Approx(fn).epsilon(1e-12));
  CHECK(m[0].damping_ratio == Approx(zeta).epsilon(1e-12));
  CHECK(m[0].damped_hz == Approx(fn * std::sqrt(1 - zeta * zeta)).epsilon(1e-12));
  CHECK(m[0].dominant_dof == 0);
  CHECK(m[0].dominant_share == Approx(1.0));
  // The HS20-44's slowest mode is its trailer's roll (issue 26: the README called it the
  // tractor's): alpha_t1 holds > 99 % of its kinetic energy; the paper truck's three lowest are
  // its body's pitch, roll and bounce.
  const VehicleModel hs = BuildVehicle(ReadVehicleConfig(Json("hs20_44")));
  const std::vector<VehicleMode> h = VehicleModes(hs);
  CHECK(hs.dof_names.at(static_cast<std::size_t>(h[0].dominant_dof)) == "alpha_t1");
  CHECK(h[0].dominant_share > 0.99);
  const VehicleModel paper = BuildVehicle(ReadVehicleConfig(Json("paper_truck")));
  const std::vector<VehicleMode> p = VehicleModes(paper);
  const char* expected[] = {"theta_v", "alpha_v", "z_v"};
  for (int i = 0; i < 3; ++i)
    CHECK(paper.dof_names.at(static_cast<std::size_t>(p[i].dominant_dof)) == expected[i]);
}

// ---- The vehicle library and articulated vehicles ----

namespace {

VehicleConfig Library(const std::string& name) { return ReadVehicleConfig(Json(name)); }

// The lever rule by hand for a tractor (CG at x = 0) and one trailer: the trailer's weight on its
// hitch and its rear suspensions, then the tractor's suspensions under its weight and the hitch
// force. Each body rests on two supports, so the statics are determinate: the loads follow from
// the geometry and the weights alone, whatever the stiffnesses. Returns the suspension loads (N)
// of `sus` in their order, for suspensions whose attachment is one point per body and side.
std::vector<double> LeverRule(const VehicleConfig& v) {
  const double g = v.gravity;
  const TrailerConfig& t = v.trailers.at(0);
  std::vector<int> tractor, trailer;
  for (std::size_t s = 0; s < v.suspensions.size(); ++s)
    (v.suspensions[s].body == 0 ? tractor : trailer).push_back(static_cast<int>(s));
  REQUIRE(tractor.size() == 2);
  REQUIRE(trailer.size() == 1);
  const double WT = t.body.mass * g, xr = v.suspensions[trailer[0]].x;
  const double Sr = WT * (t.hitch_x - t.x) / (t.hitch_x - xr);  // moments about the hitch
  const double Fh = WT - Sr;
  const double x1 = v.suspensions[tractor[0]].x, x2 = v.suspensions[tractor[1]].x;
  const double Wv = v.body.mass * g;
  // Moments about support 2: S1 (x1 - x2) = Wv (0 - x2) + Fh (h - x2).
  const double S1 = (Wv * (0 - x2) + Fh * (t.hitch_x - x2)) / (x1 - x2);
  const double S2 = Wv + Fh - S1;
  std::vector<double> out(v.suspensions.size());
  out[tractor[0]] = S1, out[tractor[1]] = S2, out[trailer[0]] = Sr;
  return out;
}

}  // namespace

TEST_CASE("library: the paper truck's file is the built-in truck, matrix for matrix", "[unit]") {
  // Bit for bit: every matrix and static load equal, so every run through the file is the run of
  // the built-in truck (test_paper_case runs both).
  const VehicleModel a = BuildVehicle(VehicleConfig::PaperTruck());
  const VehicleModel b = BuildVehicle(Library("paper_truck"));
  CHECK(a.M == b.M);
  CHECK(a.C == b.C);
  CHECK(a.K == b.K);
  REQUIRE(a.contact_count() == b.contact_count());
  for (int k = 0; k < a.contact_count(); ++k) {
    CHECK(a.contacts[k].static_load == b.contacts[k].static_load);
    CHECK(a.contacts[k].behind_front == b.contacts[k].behind_front);
    CHECK(a.contacts[k].y_offset == b.contacts[k].y_offset);
  }
}

TEST_CASE("library: HS20-44, its 14 ft configuration, 3S2 and HL-93 tandem static axle loads",
          "[unit][physics]") {
  const double kip = 4448.2216152605;  // N
  struct Case {
    const char* name;
    std::vector<double> nominal_kips;  // AASHTO's axle (group) loads
  };
  // The HL-93 design tandem (moving forces): two 25 kip axles 4 ft apart, wheels 6 ft apart.
  const VehicleModel tandem = BuildVehicle(Library("hl93_tandem"));
  for (double p : AxleLoads(tandem)) CHECK(p == Approx(25 * kip).epsilon(1e-6));
  CHECK(tandem.length() == Approx(4 * 0.3048).epsilon(1e-12));
  CHECK(std::abs(tandem.contacts[0].y_offset - tandem.contacts[2].y_offset) ==
        Approx(6 * 0.3048).epsilon(1e-12));
  for (const Case& c : {Case{"hs20_44", {8, 32, 32}}, Case{"hs20_44_14ft", {8, 32, 32}},
                        Case{"type_3s2", {10, 31, 31}}}) {
    INFO(c.name);
    const VehicleConfig cfg = Library(c.name);
    const VehicleModel v = BuildVehicle(cfg);
    const std::vector<double> S = LeverRule(cfg);
    // Group loads: each suspension's load plus its axles' wheel weights, against the model's
    // wheel loads summed over the suspension's axles (both sides).
    for (std::size_t s = 0; s < cfg.suspensions.size(); ++s) {
      double hand = 2 * S[s] / 2;  // both sides: S is the suspension group's total
      double model = 0;
      for (int a : cfg.suspensions[s].axles) {
        hand += 2 * cfg.axles[a].mass * cfg.gravity;
        for (const auto& w : v.contacts)
          if (std::abs(w.behind_front - (cfg.axles[0].x - cfg.axles[a].x)) < 1e-12)
            model += w.static_load;
      }
      // Determinate statics: the stiffness solve must reproduce the hand value to rounding.
      CHECK(model == Approx(hand).epsilon(1e-9));
      // AASHTO's nominal loads: the source's masses weigh 0.06 % less than 72 kips, and the
      // hitch and trailer CG are given to the mm, so 0.2 %.
      CHECK(model == Approx(c.nominal_kips[s] * kip).epsilon(2e-3));
    }
    // Every wheel carries load, the sum is the weight.
    double sum = 0;
    for (const auto& w : v.contacts) sum += w.static_load;
    CHECK(sum == Approx(v.weight).epsilon(1e-12));
  }
}

TEST_CASE("articulated: a rigid hitch is the limit of a stiff hitch spring", "[unit][physics]") {
  // Two formulations: the constraint removes the trailer's bounce (T^T M T); the spring keeps it
  // as a DOF and joins the two bodies' hitch points with k_h. As k_h grows, the spring model's
  // frequencies converge to the constraint's (error ~ f^2 / f_hitch^2), and one mode, the
  // bodies' relative bounce on the spring, goes to infinity.
  VehicleConfig cfg = Library("hs20_44");
  const VehicleModel rigid = BuildVehicle(cfg);
  cfg.trailers[0].hitch_stiffness = 1e10;
  const VehicleModel spring = BuildVehicle(cfg);
  REQUIRE(rigid.dof_count() == 11);
  REQUIRE(spring.dof_count() == 12);
  for (int i = 0; i < rigid.dof_count(); ++i)
    CHECK(spring.frequencies_hz[i] == Approx(rigid.frequencies_hz[i]).epsilon(1e-4));
  // sqrt(k_h / m) / 2 pi for the tractor on the hitch spring: ~500 Hz, far above every other.
  CHECK(spring.frequencies_hz[11] > 20 * rigid.frequencies_hz[10]);
  // The statics agree too: the spring carries the hitch force at a tiny compression.
  for (int k = 0; k < rigid.contact_count(); ++k)
    CHECK(spring.contacts[k].static_load == Approx(rigid.contacts[k].static_load).epsilon(1e-9));
}

TEST_CASE("library: axle hop near the uncoupled wheel's frequency", "[unit][physics]") {
  // A wheel between its suspension spring and its tyre, the body held still, hops at
  // sqrt((k_s + k_t) / m_w) / 2 pi; the body's motion shifts that by about m_w / m_body, under
  // 5 % for every axle of these vehicles. Each axle's estimate must have a mode within 5 %.
  for (const char* name : {"hs20_44", "h20_44", "paper_truck"}) {
    INFO(name);
    const VehicleConfig cfg = Library(name);
    const VehicleModel v = BuildVehicle(cfg);
    for (const auto& s : cfg.suspensions) {
      if (s.axles.size() != 1) continue;  // a tandem's wheels share a walking beam
      const AxleConfig& a = cfg.axles[s.axles[0]];
      const double f = std::sqrt((s.k + a.k_tyre) / a.mass) / (2 * M_PI);
      double nearest = 1e9;
      for (double fm : v.frequencies_hz) nearest = std::min(nearest, std::abs(fm - f) / f);
      CHECK(nearest < 0.05);
    }
  }
}

TEST_CASE("articulated: a body mass change scales every body, and the vehicle stays standing",
          "[unit]") {
  const VehicleConfig cfg = Library("hs20_44");
  const VehicleConfig heavy = cfg.WithMass(2 * cfg.ReferenceMass());
  CHECK(heavy.body.mass == 2 * cfg.body.mass);
  CHECK(heavy.trailers[0].body.mass == 2 * cfg.trailers[0].body.mass);
  CHECK(heavy.trailers[0].body.pitch_inertia == 2 * cfg.trailers[0].body.pitch_inertia);
  const VehicleModel v = BuildVehicle(heavy);
  CHECK(v.weight == Approx(heavy.GrossMass() * heavy.gravity));
}

TEST_CASE("articulated: bad hitches and bodies are refused with their field", "[unit]") {
  auto error = [](auto edit) {
    VehicleConfig v = Library("hs20_44");
    edit(v);
    std::string e;
    if (v.IsValid(&e)) {
      try {
        BuildVehicle(v);
      } catch (const ConfigError& c) {
        return std::string(c.what());
      }
    }
    return e;
  };
  CHECK_THAT(error([](VehicleConfig& v) { v.trailers[0].hitch_x = 5.0; }),
             Catch::StartsWith("vehicle.trailers[0].hitch_x: the hitch at x = 5 m lies outside "
                               "the tractor"));
  CHECK_THAT(error([](VehicleConfig& v) { v.trailers[0].hitch_x = -12.0; }),
             Catch::StartsWith("vehicle.trailers[0].hitch_x: the hitch at x = -12 m lies outside "
                               "the tractor"));
  CHECK_THAT(error([](VehicleConfig& v) { v.suspensions[2].body = 3; }),
             Catch::StartsWith("vehicle.suspensions[2].body: no such body"));
  CHECK_THAT(error([](VehicleConfig& v) { v.suspensions[2].body = 0; }),
             Catch::StartsWith("vehicle.trailers[0].body: no suspension holds this trailer"));
  CHECK_THAT(error([](VehicleConfig& v) { v.trailers[0].hitch_stiffness = -1; }),
             Catch::StartsWith("vehicle.trailers[0].hitch_stiffness: must be >= 0"));
  CHECK_THAT(error([](VehicleConfig& v) { v.trailers.clear(); }),
             Catch::StartsWith("vehicle.trailers: an articulated vehicle needs at least one"));
  // A trailer whose centre of gravity lies behind its rear axle lifts its hitch: refused.
  CHECK_THAT(error([](VehicleConfig& v) { v.trailers[0].x = -13.0; }),
             Catch::Contains("a centre of gravity lies outside the supports of its body"));
}

TEST_CASE("a vehicle from another: the HS20-44's rear spacing, 14 to 30 ft", "[unit][physics]") {
  const double ft = 0.3048;
  auto from = [](const char* base, double spacing) {
    return ReadVehicleConfig(Json{{"from", base}, {"rear_spacing_m", spacing}}, "vehicle");
  };
  const VehicleConfig v30 = Library("hs20_44");
  // Its own spacing again: the same vehicle (the geometry to rounding, the modes and loads too).
  const VehicleConfig same = from("hs20_44", 30 * ft);
  CHECK(same.trailers[0].x == Approx(v30.trailers[0].x).epsilon(1e-12));
  CHECK(same.trailers[0].body.pitch_inertia ==
        Approx(v30.trailers[0].body.pitch_inertia).epsilon(1e-12));
  CHECK(same.axles[2].x == Approx(v30.axles[2].x).epsilon(1e-12));
  // 14 ft: the trailer's axle 14 ft behind the drive axle (the tractor's 4.267 m, the source's
  // 14 ft to the mm, unchanged); the library's design configuration is this one.
  const double tractor = v30.axles[0].x - v30.axles[1].x;
  const VehicleConfig v14 = from("hs20_44", 14 * ft), lib = Library("hs20_44_14ft");
  const VehicleModel m14 = BuildVehicle(v14), m30 = BuildVehicle(v30), ml = BuildVehicle(lib);
  std::vector<double> behind;
  for (const auto& c : m14.contacts) behind.push_back(c.behind_front);
  CHECK(*std::max_element(behind.begin(), behind.end()) ==
        Approx(tractor + 14 * ft).epsilon(1e-12));
  CHECK(m14.length() == Approx(tractor + 14 * ft).epsilon(1e-12));
  for (int k = 0; k < m14.contact_count(); ++k) {
    // The same loads on every wheel (the lever rule keeps the trailer's share on its axle).
    CHECK(m14.contacts[k].static_load == Approx(m30.contacts[k].static_load).epsilon(1e-9));
    CHECK(ml.contacts[k].static_load == m14.contacts[k].static_load);
  }
  // The trailer shrunk uniformly along x pitches about the hitch at the same frequency: its
  // inertia about the hitch and its spring's lever both scale with the length squared. Every
  // mode is the 30 ft model's (to the eigensolver's rounding).
  for (int i = 0; i < m14.dof_count(); ++i)
    CHECK(m14.frequencies_hz[i] == Approx(m30.frequencies_hz[i]).epsilon(1e-9));
  // Refused, with the field: a rigid chassis, a spacing of 0, nothing to change, a cycle.
  CHECK_THROWS_WITH(from("paper_truck", 5.0),
                    Catch::Contains("vehicle.rear_spacing_m: sets a tractor-semitrailer's rear "
                                    "spacing: the vehicle must be articulated with one trailer"));
  CHECK_THROWS_WITH(from("hs20_44", 0.0), Catch::Contains("vehicle.rear_spacing_m: must be > 0"));
  CHECK_THROWS_WITH(ReadVehicleConfig(Json{{"from", "hs20_44"}}, "vehicle"),
                    Catch::Contains("vehicle.rear_spacing_m: missing field"));
  testutil::TempDir dir;
  const std::string loop = dir.File("loop.json");
  {
    std::ofstream f(loop);
    f << R"({"from": "loop.json", "rear_spacing_m": 5})";
  }
  CHECK_THROWS_WITH(ReadVehicleConfig(Json(loop), "vehicle"),
                    Catch::Contains("is reached again through its own references"));
}

TEST_CASE("the HS20-44 design truck's midspan moment on a 30 m span is the closed form",
          "[unit][physics]") {
  // A simply supported 30 m span: the largest static moment at midspan under the HS20-44 comes
  // with its middle axle there, M = P2 L / 4 + (P1 + P3) (L / 2 - s) / 2 for spacings s = s1 =
  // s2 = 14 ft (the others at 15 - 4.267 m from a support), 2022 kN m for AASHTO's nominal loads;
  // at 30 ft the rear axle stands 24.144 m out, P3 (L - 24.144) / 2 added instead: 1674 kN m. The
  // engine's quasi-static reference (the section moment across the deck, its static step
  // 0.001 m) against these with the model's own axle loads, to 1e-5 (measured 1.8e-6: the
  // reference solves the wheel loads with the deck's flexibility, Crossing::StaticEffects).
  const double ft = 0.3048, L = 30.0;
  for (const char* name : {"hs20_44_14ft", "hs20_44"}) {
    INFO(name);
    CaseConfig c = testcase::Beam(L, 1e10, 5000, 4);
    c.deck.width = 3.0;  // the truck's track fits; one transverse term: the beam still
    c.load_paths = {{"centre", 1.5}};
    c.vehicle = Library(name);
    c.solver.static_step = 0.001;
    EffectConfig m;
    m.kind = EffectKind::kSectionMoment;
    m.label = "M:mid";
    m.x = L / 2;
    c.effects = {m};
    c.effects_given = true;
    c.ApplyDefaults();
    const std::vector<double> P = AxleLoads(BuildVehicle(c.vehicle));
    const double s2 = std::string(name) == "hs20_44" ? 30 * ft : 14 * ft, s1 = 14 * ft;
    const double x3 = L / 2 + s2;
    const double hand = P[1] * L / 4 + P[0] * (L / 2 - s1) / 2 + P[2] * (L - x3) * (L / 2) / L;
    testcase::Runner r(c);
    RoadSample flat;
    const RunSummary s = r.Run(5, flat);
    REQUIRE(s.ok);
    CHECK(s.effects[0].sta_max == Approx(hand).epsilon(1e-5));
    CHECK(hand / 1e3 == Approx(std::string(name) == "hs20_44" ? 1674 : 2022).epsilon(2e-3));
  }
}

namespace {

// Records the vehicle's DOFs and the contact forces at every step, and the largest residual of
// its equations of motion M z'' + C z' + K z = E (P - W) there.
class VehicleEquilibrium : public StepObserver {
 public:
  explicit VehicleEquilibrium(const VehicleModel& v)
      : v_(v), E_(v.ContactMap()), W_(v.contact_count()) {
    for (int k = 0; k < v.contact_count(); ++k) W_(k) = v.contacts[k].static_load;
  }
  void Begin(long, int, int) override {}
  void Vehicle(const double* z, const double* zd, const double* zdd) override {
    const int n = v_.dof_count();
    z_ = Eigen::Map<const Eigen::VectorXd>(z, n);
    zd_ = Eigen::Map<const Eigen::VectorXd>(zd, n);
    zdd_ = Eigen::Map<const Eigen::VectorXd>(zdd, n);
    ++calls;
  }
  void Step(double, double, const double*, const double* P) override {
    const Eigen::VectorXd f = E_ * (Eigen::Map<const Eigen::VectorXd>(P, v_.contact_count()) - W_);
    const Eigen::VectorXd r = v_.M * zdd_ + v_.C * zd_ + v_.K * z_ - f;
    worst = std::max(worst, r.cwiseAbs().maxCoeff());
    // The same with the suspensions' own forces (what --history writes): M z'' + sum F_e g_e.
    Eigen::VectorXd s = v_.M * zdd_ - f;
    for (const SuspensionElement& e : v_.suspensions) {
      const double F = e.Force(z_.data(), zd_.data());
      s += F * e.g;
      largest_suspension = std::max(largest_suspension, std::abs(F));
    }
    worst_suspensions = std::max(worst_suspensions, s.cwiseAbs().maxCoeff());
    largest = std::max(largest, f.cwiseAbs().maxCoeff());
    largest_acc = std::max(largest_acc, zdd_.cwiseAbs().maxCoeff());
  }
  double worst = 0, largest = 0, largest_acc = 0, worst_suspensions = 0, largest_suspension = 0;
  long calls = 0;

 private:
  const VehicleModel& v_;
  Eigen::MatrixXd E_;
  Eigen::VectorXd W_, z_, zd_, zdd_;
};

}  // namespace

TEST_CASE("the vehicle's response an observer records satisfies its equations of motion",
          "[unit][physics]") {
  // What --history writes of the vehicle (every DOF's acceleration) is the integrator's own
  // state: with the displacements and velocities of the same step it satisfies
  // M z'' + C z' + K z = E (P - W) under the recorded wheel forces P, at every step, to rounding
  // (1e-8 of the largest dynamic wheel force; measured 6e-11 and 5e-10; a lagged or mis-ordered
  // record breaks it by the force's change over a step, ~1e-2), and so do the suspension forces
  // it writes, M z'' + sum F_e g_e = E (P - W). The paper's truck (a diagonal
  // mass) and the HS20-44 (a hitch couples its masses), class C at 100 km/h: wheel accelerations
  // reach ~90 m/s^2 there.
  for (const char* name : {"paper_truck", "hs20_44"}) {
    INFO(name);
    CaseConfig c = testcase::Paper();
    c.vehicle = Library(name);
    c.deck.modes.count = 20;
    testcase::Runner r(c);
    VehicleEquilibrium eq(r.crossing->vehicle());
    const RoadConfig& rc = r.runner.config().road;
    const RunSummary s = r.runner.Run(
        *r.crossing, 100,
        DrawRoadSample(rc, r.runner.terms(), rc.EffectiveAr(), SampleRandom(2, 0, 0)), &r.ws, &eq);
    REQUIRE(s.ok);
    CHECK(eq.calls == s.steps + 1);
    CHECK(eq.largest > 1e4);      // the road moves the wheels' forces by tens of kN
    CHECK(eq.largest_acc > 0.5);  // and the vehicle by m/s^2
    CHECK(eq.worst <= 1e-8 * eq.largest);
    // The suspension forces balance it too: they are the springs and dashpots K and C hold
    // (K = sum k g g^T, C = sum c g g^T over the suspension sides; no hitch spring here).
    CHECK(eq.largest_suspension > 1e3);
    CHECK(eq.worst_suspensions <= 1e-8 * eq.largest);
    const VehicleModel& v = r.crossing->vehicle();
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(v.dof_count(), v.dof_count()), C = K;
    for (const SuspensionElement& e : v.suspensions) {
      K += e.k * e.g * e.g.transpose();
      C += e.c * e.g * e.g.transpose();
    }
    CHECK((K - v.K).cwiseAbs().maxCoeff() <= 1e-9 * v.K.cwiseAbs().maxCoeff());
    CHECK((C - v.C).cwiseAbs().maxCoeff() <= 1e-9 * v.C.cwiseAbs().maxCoeff());
    CHECK(v.suspensions.size() == (std::string(name) == "hs20_44" ? 6u : 4u));
  }
}
