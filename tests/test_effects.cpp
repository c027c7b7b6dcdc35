// Load effects against independent references: the three-moment equation of the continuous beam
// (the plate's width integral with nu_xy = 0), equilibrium of the reactions (static and
// dynamic), Fryba's series for the midspan moment of a simply supported beam, and the DAF rule.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "deck/beam_basis.hpp"
#include "engine_cases.hpp"

using namespace bridgemc;

namespace {

// A continuous beam of constant EI over spans L[0..n-1], simply supported at every support,
// under downward point loads: support moments by the three-moment (Clapeyron) equation, then the
// moment at any section, the support reactions and the shear beside a support. Sagging moments
// positive, reactions upward positive, shear = dM/dx. Written from the textbook equation, not
// from the engine: for support i between span i-1 (left) and span i (right),
//   M_{i-1} L_{i-1} + 2 M_i (L_{i-1} + L_i) + M_{i+1} L_i
//     = - sum_left P a (L_{i-1}^2 - a^2) / L_{i-1} - sum_right P b (L_i^2 - b^2) / L_i,
// a measured from the left span's left end, b from the right span's right end.
struct ContinuousBeam {
  std::vector<double> L, X;  // spans; support positions X[0..n]
  struct Load {
    double x, P;
  };
  explicit ContinuousBeam(std::vector<double> spans) : L(std::move(spans)) {
    X.push_back(0);
    for (double l : L) X.push_back(X.back() + l);
  }
  int spans() const { return static_cast<int>(L.size()); }
  int SpanOf(double x) const {
    for (int s = 0; s < spans(); ++s)
      if (x < X[s + 1]) return s;
    return spans() - 1;
  }
  std::vector<double> SupportMoments(const std::vector<Load>& loads) const {
    const int n = spans();
    std::vector<double> M(n + 1, 0.0);
    if (n < 2) return M;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n - 1, n - 1);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n - 1);
    for (int i = 1; i < n; ++i) {
      const double Ll = L[i - 1], Lr = L[i];
      if (i > 1) A(i - 1, i - 2) = Ll;
      A(i - 1, i - 1) = 2 * (Ll + Lr);
      if (i < n - 1) A(i - 1, i) = Lr;
      for (const Load& q : loads) {
        const int s = SpanOf(q.x);
        if (s == i - 1) {
          const double a = q.x - X[i - 1];
          rhs(i - 1) -= q.P * a * (Ll * Ll - a * a) / Ll;
        } else if (s == i) {
          const double b = X[i + 1] - q.x;
          rhs(i - 1) -= q.P * b * (Lr * Lr - b * b) / Lr;
        }
      }
    }
    const Eigen::VectorXd m = A.partialPivLu().solve(rhs);
    for (int i = 1; i < n; ++i) M[i] = m(i - 1);
    return M;
  }
  // The reaction at the left end of span s from its loads and its end moments.
  double LeftEnd(int s, const std::vector<Load>& loads, const std::vector<double>& M) const {
    double r = (M[s + 1] - M[s]) / L[s];
    for (const Load& q : loads)
      if (SpanOf(q.x) == s) r += q.P * (X[s + 1] - q.x) / L[s];
    return r;
  }
  double SpanLoad(int s, const std::vector<Load>& loads) const {
    double p = 0;
    for (const Load& q : loads)
      if (SpanOf(q.x) == s) p += q.P;
    return p;
  }
  double Moment(double x, const std::vector<Load>& loads) const {
    const auto M = SupportMoments(loads);
    const int s = SpanOf(x);
    const double xi = x - X[s];
    double m = M[s] + LeftEnd(s, loads, M) * xi;
    for (const Load& q : loads)
      if (SpanOf(q.x) == s && q.x < x) m -= q.P * (x - q.x);
    return m;
  }
  double Reaction(int support, const std::vector<Load>& loads) const {  // support 1..n+1
    const auto M = SupportMoments(loads);
    const int j = support - 1;
    double r = 0;
    if (j < spans()) r += LeftEnd(j, loads, M);
    if (j > 0) r += SpanLoad(j - 1, loads) - LeftEnd(j - 1, loads, M);
    return r;
  }
  double Shear(int support, bool right, const std::vector<Load>& loads) const {
    const auto M = SupportMoments(loads);
    const int j = support - 1;
    return right ? LeftEnd(j, loads, M) : -(SpanLoad(j - 1, loads) - LeftEnd(j - 1, loads, M));
  }
};

// "name" + number, built without operator+(const char*, std::string&&) (GCC 12's -Wrestrict
// false positive).
std::string Label(const char* name, double number) {
  std::string s(name);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", number);
  s.append(buf);
  return s;
}

EffectConfig Section(const std::string& label, double x) {
  EffectConfig e;
  e.kind = EffectKind::kSectionMoment;
  e.label = label;
  e.x = x;
  return e;
}

EffectConfig AtSupport(EffectKind kind, const std::string& label, int support,
                       ShearSide side = ShearSide::kAuto) {
  EffectConfig e;
  e.kind = kind;
  e.label = label;
  e.support = support;
  e.side = side;
  return e;
}

// The paper deck with nu_xy = 0, and as effects: section moments at quarter points and over the
// piers, every reaction, and the shear on both sides of the inner supports.
CaseConfig PlateAsBeam() {
  CaseConfig c = testcase::Paper();
  c.deck.nu_xy = 0.0;
  c.effects.clear();
  const double xs[] = {6, 12, 18, 24, 31.5, 39, 46.5, 54, 60, 66, 72};
  for (double x : xs) c.effects.push_back(Section(Label("M@", x), x));
  for (int j = 1; j <= 4; ++j)
    c.effects.push_back(AtSupport(EffectKind::kReaction, Label("R", j), j));
  for (int j = 2; j <= 3; ++j) {
    c.effects.push_back(AtSupport(EffectKind::kSectionShear, Label("VL", j), j, ShearSide::kLeft));
    c.effects.push_back(AtSupport(EffectKind::kSectionShear, Label("VR", j), j, ShearSide::kRight));
  }
  c.effects_given = true;
  c.ApplyDefaults();
  return c;
}

// The beam's value of effect e under `loads`.
double BeamValue(const ContinuousBeam& beam, const EffectConfig& e,
                 const std::vector<ContinuousBeam::Load>& loads) {
  switch (e.kind) {
    case EffectKind::kSectionMoment:
      return beam.Moment(e.x, loads);
    case EffectKind::kReaction:
      return beam.Reaction(e.support, loads);
    case EffectKind::kSectionShear:
      return beam.Shear(e.support, e.side == ShearSide::kRight, loads);
    default:
      return std::nan("");
  }
}

// Plate against beam at every static position of `crossing`; returns the largest difference of
// each effect relative to its largest |beam value| over the crossing.
std::vector<double> CompareWithBeam(const Crossing& crossing, const ContinuousBeam& beam) {
  const auto& effects = crossing.effects();
  const int ne = static_cast<int>(effects.size());
  const VehicleModel& v = crossing.vehicle();
  const int nc = v.contact_count();
  std::vector<double> worst(ne, 0.0), scale(ne, 0.0), values(ne), forces(nc);
  const double length = beam.X.back();
  for (double front = 0.05; front < length + v.length(); front += 0.1) {
    crossing.StaticEffects(front, values.data(), nullptr, forces.data());
    std::vector<ContinuousBeam::Load> loads;
    for (int k = 0; k < nc; ++k) {
      const double x = front - v.contacts[k].behind_front;
      if (x > 0 && x < length) loads.push_back({x, forces[k]});
    }
    for (int e = 0; e < ne; ++e) {
      const double b = BeamValue(beam, effects[e], loads);
      worst[e] = std::max(worst[e], std::abs(values[e] - b));
      scale[e] = std::max(scale[e], std::abs(b));
    }
  }
  for (int e = 0; e < ne; ++e) worst[e] /= scale[e];
  return worst;
}

}  // namespace

TEST_CASE("the reference beam obeys its own textbook cases", "[unit]") {
  // Two equal spans, P at the middle of one: M_B = -3 P L / 32 (e.g. Roark, continuous beams).
  ContinuousBeam two({10.0, 10.0});
  const std::vector<ContinuousBeam::Load> mid = {{5.0, 1.0}};
  CHECK(two.Moment(10.0, mid) == Approx(-3.0 * 10 / 32));
  CHECK(two.Reaction(1, mid) + two.Reaction(2, mid) + two.Reaction(3, mid) == Approx(1.0));
  CHECK(two.Reaction(3, mid) == Approx(-3.0 / 32));  // lifts: downward reaction
  CHECK(two.Moment(5.0, mid) == Approx(13.0 * 10 / 64));
  // One span: a simply supported beam.
  ContinuousBeam one({8.0});
  CHECK(one.Moment(4.0, {{4.0, 2.0}}) == Approx(2.0 * 8 / 4));
  CHECK(one.Shear(1, true, {{2.0, 1.0}}) == Approx(0.75));
}

TEST_CASE(
    "with nu_xy = 0 the deck's section moments, reactions and shears are the continuous "
    "beam's (three-moment equation) at every position",
    "[physics]") {
  // Integrated over the width, the plate equation with nu_xy = 0 is D_x W'''' = q for W the
  // width integral of w: the D_y and D_xy terms integrate to the free edges' vanishing moment and
  // Kirchhoff shear. So section moments, reactions and shears must be the beam's, whatever D_y,
  // D_xy and the lateral position of the load. Tolerance 0.5 % of the effect's largest value over
  // the crossing: the issue asks 0.5 %; we hold 1e-6, since the Hermite element is nodally exact
  // for a beam and its end forces are then exact whatever the load inside an element, so only
  // rounding remains (measured: 2e-11). This test found the static reference of every end-force
  // effect 0.15 % off (its inertia term counted at rest), which 0.5 % would have let pass.
  const CaseConfig c = PlateAsBeam();
  CaseRunner runner(c);
  const ContinuousBeam beam(c.deck.spans);
  SECTION("a point load off the centre line") {
    CaseConfig f = c;
    f.vehicle.type = VehicleType::kMovingForce;
    f.vehicle.loads = {{0.0, 0.0, 1e5}};
    CaseRunner force(f);
    const auto crossing = force.MakeCrossingFor(0, 0.2 * c.deck.width);
    const auto worst = CompareWithBeam(*crossing, beam);
    for (std::size_t e = 0; e < worst.size(); ++e) {
      INFO(crossing->effects()[e].label << ": " << worst[e]);
      CHECK(worst[e] < 1e-6);
    }
  }
  SECTION("the paper truck on load path 1") {
    const auto crossing = runner.MakeCrossingFor(0, c.load_paths[0].y);
    const auto worst = CompareWithBeam(*crossing, beam);
    for (std::size_t e = 0; e < worst.size(); ++e) {
      INFO(crossing->effects()[e].label << ": " << worst[e]);
      CHECK(worst[e] < 1e-6);
    }
  }
}

namespace {

// Sums of the reactions and contact forces at every step, with the deck's modal state.
class EquilibriumObserver : public StepObserver {
 public:
  EquilibriumObserver(std::vector<int> reactions, std::vector<double> modal_mass,
                      const Crossing& crossing)
      : reactions_(std::move(reactions)), m_(std::move(modal_mass)), crossing_(crossing) {}
  void Begin(long, int, int contacts) override { nc_ = contacts; }
  void Modes(const double*, const double* qd, const double* qdd) override {
    inertia_ = damping_ = 0;
    for (std::size_t n = 0; n < m_.size(); ++n) {
      const double w = crossing_.deck().omega()(static_cast<int>(n));
      inertia_ += m_[n] * qdd[n];
      damping_ += m_[n] * 2 * crossing_.deck().config().DampingRatio(w) * w * qd[n];
    }
  }
  void Step(double, double front, const double* out, const double* P) override {
    double r = 0, p = 0;
    for (int j : reactions_) r += out[j];
    const VehicleModel& v = crossing_.vehicle();
    for (int k = 0; k < nc_; ++k) {
      const double x = front - v.contacts[k].behind_front;
      if (x > 0 && x < crossing_.deck().length()) p += P[k];
    }
    // Upward reactions carry the downward contact forces on the deck, its d'Alembert force and
    // its modal damping force: sum R = sum P + sum_n m_n (q''_n + 2 xi omega_n q'_n) (w upward).
    worst_ = std::max(worst_, std::abs(r - p - inertia_ - damping_));
    largest_inertia_ = std::max(largest_inertia_, std::abs(inertia_));
  }
  double worst_ = 0, largest_inertia_ = 0;

 private:
  std::vector<int> reactions_;
  std::vector<double> m_;
  const Crossing& crossing_;
  int nc_ = 0;
  double inertia_ = 0, damping_ = 0;
};

// integral of rho h phi_n over the deck by Gauss-Legendre quadrature, from the mode shapes alone.
std::vector<double> ModalMasses(const Deck& deck) {
  const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                        0.8611363115940526};
  const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                        0.3478548451374538};
  const DeckConfig& c = deck.config();
  const double rho_h = c.density * c.thickness;
  const auto& nodes = deck.line_mesh().node_x();
  const int ny = 24;  // transverse: Legendre terms of degree < 2 ny are integrated exactly
  Eigen::VectorXd yq, wq;
  {
    // Gauss-Legendre by Golub-Welsch on [0, b].
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(ny, ny);
    for (int i = 1; i < ny; ++i) J(i, i - 1) = J(i - 1, i) = i / std::sqrt(4.0 * i * i - 1);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
    yq = (es.eigenvalues().array() + 1) * 0.5 * deck.width();
    wq = 2 * es.eigenvectors().row(0).array().square() * 0.5 * deck.width();
  }
  std::vector<double> m(deck.count(), 0.0);
  for (std::size_t e = 0; e + 1 < nodes.size(); ++e) {
    const double a = nodes[e], h = nodes[e + 1] - nodes[e];
    for (int i = 0; i < 4; ++i) {
      const double x = a + 0.5 * h * (gx[i] + 1);
      for (int j = 0; j < ny; ++j) {
        for (int n = 0; n < deck.count(); ++n)
          m[n] += rho_h * 0.5 * h * gw[i] * wq(j) * deck.Value(n, x, yq(j));
      }
    }
  }
  return m;
}

}  // namespace

TEST_CASE(
    "equilibrium: the reactions carry the vehicle statically, and the contact forces less "
    "the deck's inertia force in a run",
    "[physics]") {
  CaseConfig c = testcase::Paper();
  CaseRunner runner(c);
  const auto crossing = runner.MakeCrossingFor(0, c.load_paths[2].y);
  const auto& effects = crossing->effects();
  std::vector<int> reactions;
  for (int e = 0; e < static_cast<int>(effects.size()); ++e)
    if (effects[e].kind == EffectKind::kReaction) reactions.push_back(e);
  REQUIRE(reactions.size() == 4);
  const VehicleModel& v = crossing->vehicle();
  double weight = 0;
  for (const auto& k : v.contacts) weight += k.static_load;

  // Static: at every position, sum R = sum of the static contact forces on the deck; with the
  // whole truck on the deck that is its weight. 1e-6 of the weight (the solve's rounding).
  std::vector<double> values(effects.size()), forces(v.contact_count());
  double worst = 0, worst_weight = 0;
  for (double front = 0.05; front < crossing->deck().length() + v.length(); front += 0.25) {
    crossing->StaticEffects(front, values.data(), nullptr, forces.data());
    double r = 0, p = 0;
    bool all_on = true;
    for (int j : reactions) r += values[j];
    for (int k = 0; k < v.contact_count(); ++k) {
      const double x = front - v.contacts[k].behind_front;
      if (x > 0 && x < crossing->deck().length()) {
        p += forces[k];
      } else {
        all_on = false;
      }
    }
    worst = std::max(worst, std::abs(r - p));
    if (all_on) worst_weight = std::max(worst_weight, std::abs(r - weight));
  }
  INFO("static: |sum R - sum P| <= " << worst << " N, |sum R - W| <= " << worst_weight << " N");
  CHECK(worst < 1e-6 * weight);
  CHECK(worst_weight < 1e-6 * weight);

  // Dynamic, on a class C road: sum R(t) = sum P(t) + sum_n m_n (q''_n + 2 xi omega_n q'_n),
  // m_n = integral of rho h phi_n (computed here by quadrature of the mode shapes). The inertia
  // force reaches 350 kN (the truck is set down at rest on the deck at t = 0), the damping force
  // 5 kN. Measured: 2e-5 N. Tolerance 1e-6 of the weight, as for the static check. (With the
  // modal coefficients g^T phi_n instead of the consistent omega_n^2 g^T K^-1 M phi_n the Ritz
  // modes, not eigenvectors of the static basis's K and M, left 553 N: this test caught it.)
  EquilibriumObserver observer(reactions, ModalMasses(crossing->deck()), *crossing);
  const RoadConfig& rc = runner.config().road;
  RunWorkspace ws;
  const RunSummary s =
      runner.Run(*crossing, 100, DrawRoadSample(rc, runner.terms(), 5.05e-5, SampleRandom(3, 0, 0)),
                 &ws, &observer);
  REQUIRE(s.ok);
  INFO("dynamic: |sum R - sum P - inertia - damping| <= "
       << observer.worst_ << " N, largest inertia force " << observer.largest_inertia_ << " N");
  CHECK(observer.largest_inertia_ > 0.5 * weight);
  CHECK(observer.worst_ < 1e-6 * weight);
}

TEST_CASE("the static reference of every default effect converges with the static basis's elements",
          "[physics]") {
  // The quasi-static extremes of load case 1 (the path nearest an edge) with the default static
  // basis (36 cubic elements across, static_basis.hpp) against 72, relative to each effect's
  // largest magnitude. Measured: deflections, section moments, reactions and shears 2.8e-6,
  // strip moments 1.9e-4, moments per width 3.0e-4. Tolerances: a tenth of the 1 % DAF tolerance
  // for the moments per width and the strips (1e-3), a hundredth for the rest (1e-4).
  // Legendre's 20 terms (0.9's default, kept where stated) against the same 72 elements: moments
  // per width up to 3.2 % off; the check that they are > 2 % off shows the test can tell.
  CaseConfig c = testcase::Paper();
  c.deck.basis.static_transverse_terms = 0;  // paper.json pins 0.9's Legendre basis
  CaseConfig fine = c, legendre = c;
  fine.deck.basis.static_elements_across = 72;
  legendre.deck.basis.static_transverse_terms = 20;
  const CaseRunner a(c), b(fine), l(legendre);
  const auto ca = a.MakeCrossingFor(0, c.load_paths[0].y);
  const auto cb = b.MakeCrossingFor(0, c.load_paths[0].y);
  const auto cl = l.MakeCrossingFor(0, c.load_paths[0].y);
  const StaticReference &ra = ca->static_reference(), &rb = cb->static_reference(),
                        &rl = cl->static_reference();
  const auto& effects = ca->effects();
  REQUIRE(effects.size() == 58);
  double worst_kind[3] = {0, 0, 0}, worst_legendre = 0;
  for (std::size_t e = 0; e < effects.size(); ++e) {
    const double scale = std::max(std::abs(rb.max[e]), std::abs(rb.min[e]));
    auto off = [&](const StaticReference& r) {
      return std::max(std::abs(r.max[e] - rb.max[e]), std::abs(r.min[e] - rb.min[e])) / scale;
    };
    const double diff = off(ra);
    const EffectKind k = effects[e].kind;
    const bool per_width = k == EffectKind::kMomentX || k == EffectKind::kMomentY;
    const bool strip = k == EffectKind::kStripMoment || k == EffectKind::kStripReaction;
    const int kind = per_width ? 2 : strip ? 1 : 0;
    worst_kind[kind] = std::max(worst_kind[kind], diff);
    if (per_width) worst_legendre = std::max(worst_legendre, off(rl));
    INFO(effects[e].label << ": 36 against 72 elements differ by " << diff);
    CHECK(diff < (per_width || strip ? 1e-3 : 1e-4));
  }
  WARN("36 against 72 elements across: deflections, sections, reactions, shears "
       << worst_kind[0] << ", strips " << worst_kind[1] << ", moments per width " << worst_kind[2]
       << "; 20 Legendre terms: moments per width " << worst_legendre);
  CHECK(worst_legendre > 0.02);
  // Against an independent, converged plate FE (the issue's figures): S1G4 0.4395 mm and S1G3
  // 1.0905 mm, to 0.1 %.
  for (const auto& [label, reference] : {std::pair{"S1G4", 0.4395e-3}, {"S1G3", 1.0905e-3}}) {
    for (std::size_t e = 0; e < effects.size(); ++e) {
      if (effects[e].label != label) continue;
      INFO(label);
      CHECK(ra.w_max_abs[e] == Approx(reference).epsilon(0.001));
    }
  }
  // Load case 3, the moment per width at midspan between the wheels (0.9 m beside each): the
  // finite-element deck of the same plate (tests/test_accuracy_defaults.cpp's reference) gives
  // 153.28 / 153.35 / 153.46 / 153.26 kN m/m at 0.3 / 0.25 / 0.209 / 0.17 m elements. Held to
  // 0.5 % of 153.3 (measured: 153.68, +0.25 %; 20 Legendre terms: 159.56, +4.1 %).
  const auto c3 = a.MakeCrossingFor(0, c.load_paths[2].y);
  const auto l3 = l.MakeCrossingFor(0, c.load_paths[2].y);
  for (std::size_t e = 0; e < effects.size(); ++e) {
    if (effects[e].label != "Mx:S2G3") continue;
    const double mx = c3->static_reference().max[e], mx_l = l3->static_reference().max[e];
    WARN("Mx:S2G3 static under load case 3: " << mx << " N m/m (20 Legendre terms " << mx_l << ")");
    CHECK(mx == Approx(153.3e3).epsilon(0.005));
    CHECK(std::abs(mx_l / 153.3e3 - 1) > 0.02);
  }
}

TEST_CASE("with the static correction, 25 modes give every default effect of 120 on a smooth road",
          "[physics]") {
  // Paper case, 100 km/h, load case 3, smooth road: the DAF of every one of the 58 default effects
  // with 25 corrected modes (dt 1 ms) against 120 modes (dt 0.2 ms). Measured: deflections
  // 0.008 %, moments per width 0.02 %, strip moments 0.15 %, sections 0.06 %, reactions and
  // shears 0.14 %. Tolerance 1 % (the issue's aim). On a rough road the figure is not reached
  // with 25 modes (README, "Load effects": the road drives the modes above 30 Hz).
  CaseConfig c = testcase::Paper();
  c.road.A_r = 0;
  c.road.iso_class.clear();
  CaseConfig fine = c;
  fine.deck.modes.count = 120;
  fine.solver.dt = 2e-4;
  testcase::Runner a(c), b(fine);
  const RunSummary sa = a.Run(100), sb = b.Run(100);
  REQUIRE(sa.ok);
  REQUIRE(sb.ok);
  REQUIRE(sa.effects.size() == 58);
  for (std::size_t e = 0; e < sa.effects.size(); ++e) {
    INFO(sa.effects[e].label << ": " << sa.effects[e].daf << " against " << sb.effects[e].daf);
    CHECK(sa.effects[e].daf == Approx(sb.effects[e].daf).epsilon(0.01));
  }
}
