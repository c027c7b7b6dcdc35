#include "bridgemc/deck_config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "bridgemc/config_error.hpp"
#include "bridgemc/enum_names.hpp"
#include "bridgemc/json_reader.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"

namespace bridgemc {

namespace lim = limits;

namespace {
constexpr EnumName<DeckModel> kDeckModels[] = {{DeckModel::kRitzPlate, "ritz_plate"},
                                               {DeckModel::kFiniteElement, "finite_element"}};
}  // namespace

std::string DeckModelName(DeckModel m) { return NameIn(kDeckModels, m); }
DeckModel DeckModelFromName(const std::string& name, const std::string& field) {
  return ParseIn(kDeckModels, name, field);
}

double RayleighDamping::Alpha() const {
  const double w1 = 2 * std::numbers::pi * f1_hz, w2 = 2 * std::numbers::pi * f2_hz;
  return 2 * w1 * w2 * (zeta1 * w2 - zeta2 * w1) / (w2 * w2 - w1 * w1);
}

double RayleighDamping::Beta() const {
  const double w1 = 2 * std::numbers::pi * f1_hz, w2 = 2 * std::numbers::pi * f2_hz;
  return 2 * (zeta2 * w2 - zeta1 * w1) / (w2 * w2 - w1 * w1);
}

bool RayleighDamping::IsValid(std::string* error) const {
  if (!given) return true;
  const std::string f = "deck.rayleigh_damping";
  if (!Positive(f1_hz)) return Fail(error, f + ".f1_hz: must be > 0");
  if (!AtMost(error, f + ".f1_hz", f1_hz, lim::kMaxFmaxHz, "Hz")) return false;
  if (!Positive(f2_hz) || !(f2_hz > f1_hz))
    return Fail(error, f + ".f2_hz: must be > f1_hz (" + Num(f1_hz) + " Hz), got " + Num(f2_hz));
  if (!AtMost(error, f + ".f2_hz", f2_hz, lim::kMaxFmaxHz, "Hz")) return false;
  for (const auto& [name, z] : {std::pair{".zeta1", zeta1}, std::pair{".zeta2", zeta2}})
    if (!std::isfinite(z) || z < 0 || z >= 1) return Fail(error, f + name + ": must be in [0, 1)");
  // alpha, beta >= 0: no mode gets a negative ratio (zeta2 / zeta1 within [f1 / f2, f2 / f1]).
  if (zeta1 * f2_hz < zeta2 * f1_hz)
    return Fail(error, f + ".zeta2: at most zeta1 f2 / f1 = " + Num(zeta1 * f2_hz / f1_hz) +
                           " (beyond, alpha < 0 and the lowest modes get a negative ratio), got " +
                           Num(zeta2));
  if (zeta2 * f2_hz < zeta1 * f1_hz)
    return Fail(error, f + ".zeta2: at least zeta1 f1 / f2 = " + Num(zeta1 * f1_hz / f2_hz) +
                           " (below, beta < 0 and the highest modes get a negative ratio), got " +
                           Num(zeta2));
  return true;
}

bool SlabSection::IsValid(const std::string& f, std::string* error) const {
  if (!Positive(thickness)) return Fail(error, f + ".thickness: must be > 0");
  if (!AtLeast(error, f + ".thickness", thickness, lim::kMinThickness, "m") ||
      !AtMost(error, f + ".thickness", thickness, lim::kMaxThickness, "m"))
    return false;
  if (!Positive(E)) return Fail(error, f + ".E: must be > 0");
  if (!AtLeast(error, f + ".E", E, lim::kMinModulus, "Pa") ||
      !AtMost(error, f + ".E", E, lim::kMaxModulus, "Pa"))
    return false;
  if (!std::isfinite(nu) || nu < 0 || nu >= 0.5) return Fail(error, f + ".nu: must be in [0, 0.5)");
  if (!Positive(density)) return Fail(error, f + ".density: must be > 0");
  if (!AtLeast(error, f + ".density", density, lim::kMinDensity, "kg/m^3") ||
      !AtMost(error, f + ".density", density, lim::kMaxDensity, "kg/m^3"))
    return false;
  if (!std::isfinite(shear_factor) || !(shear_factor > 0) || shear_factor > 1)
    return Fail(error, f + ".shear_factor: must be in (0, 1]");
  return true;
}

double RectangleTorsionConstant(double a, double b) {
  // The exact series for a solid rectangle, a >= b (Timoshenko and Goodier, section 109):
  // J = a b^3 / 3 (1 - 192 b / (pi^5 a) sum over odd n of tanh(n pi a / 2b) / n^5); its terms
  // fall as n^-5, so 50 of them are exact to rounding.
  if (a < b) std::swap(a, b);
  double sum = 0;
  for (int n = 1; n < 100; n += 2)
    sum += std::tanh(n * std::numbers::pi * a / (2 * b)) / std::pow(n, 5);
  return a * b * b * b / 3 * (1 - 192 * b / (std::pow(std::numbers::pi, 5) * a) * sum);
}

GirderSection SectionOf(const Girder& g, const SlabSection& slab) {
  GirderSection s;
  s.E = g.E > 0 ? g.E : slab.E;
  const double nu = g.nu >= 0 ? g.nu : slab.nu;
  s.G = s.E / (2 * (1 + nu));
  s.density = g.density > 0 ? g.density : slab.density;
  if (g.by_dimensions) {
    s.area = g.web_width * g.web_depth;
    s.inertia = g.web_width * g.web_depth * g.web_depth * g.web_depth / 12;
    // St Venant torsion is not additive: the web twists as one rectangle with the slab over it
    // (web_width x (web_depth + thickness)); the slab's own share of that, a strip's b t^3 / 3,
    // its plate elements carry.
    s.torsion = RectangleTorsionConstant(g.web_width, g.web_depth + slab.thickness) -
                g.web_width * slab.thickness * slab.thickness * slab.thickness / 3;
    s.offset = slab.thickness / 2 + g.web_depth / 2;
    s.shear_area = 5.0 / 6.0 * s.area;
    s.polar =
        g.web_width * g.web_depth * (g.web_width * g.web_width + g.web_depth * g.web_depth) / 12;
  } else {
    s.area = g.area, s.inertia = g.inertia, s.torsion = g.torsion, s.offset = g.offset;
    s.shear_area = g.shear_area > 0 ? g.shear_area : 5.0 / 6.0 * g.area;
    s.polar = g.inertia;
  }
  return s;
}

bool Girder::IsValid(const std::string& f, double width, std::string* error) const {
  if (!std::isfinite(y) || y < 0 || y > width)
    return Fail(error, f + ".y: must be on the deck, 0 <= y <= " + Num(width) + ", got " + Num(y));
  if (by_dimensions) {
    if (!Positive(web_width)) return Fail(error, f + ".web_width: must be > 0");
    if (!Positive(web_depth)) return Fail(error, f + ".web_depth: must be > 0");
    if (!AtMost(error, f + ".web_width", web_width, lim::kMaxGirderDimension, "m") ||
        !AtMost(error, f + ".web_depth", web_depth, lim::kMaxGirderDimension, "m") ||
        !AtLeast(error, f + ".web_width", web_width, lim::kMinGirderDimension, "m") ||
        !AtLeast(error, f + ".web_depth", web_depth, lim::kMinGirderDimension, "m"))
      return false;
  } else {
    const struct {
      const char* name;
      double value, max;
    } props[] = {{".area", area, lim::kMaxGirderArea},
                 {".inertia", inertia, lim::kMaxGirderInertia},
                 {".torsion", torsion, lim::kMaxGirderInertia}};
    for (const auto& p : props) {
      if (!Positive(p.value)) return Fail(error, f + p.name + ": must be > 0");
      if (!AtMost(error, f + p.name, p.value, p.max)) return false;
    }
    if (!std::isfinite(offset) || std::abs(offset) > lim::kMaxGirderDimension)
      return Fail(error, f + ".offset: must be within +-" + Num(lim::kMaxGirderDimension) +
                             " m of the slab's mid-plane, got " + Num(offset));
    if (!std::isfinite(shear_area) || shear_area < 0 || shear_area > area)
      return Fail(error, f + ".shear_area: must be in (0, area] (or absent: 5/6 of the area)");
  }
  if (E != 0) {
    if (!Positive(E)) return Fail(error, f + ".E: must be > 0 (or absent: the slab's)");
    if (!AtLeast(error, f + ".E", E, lim::kMinModulus, "Pa") ||
        !AtMost(error, f + ".E", E, lim::kMaxModulus, "Pa"))
      return false;
  }
  if (nu != -1.0 && (!std::isfinite(nu) || nu < 0 || nu >= 0.5))
    return Fail(error, f + ".nu: must be in [0, 0.5)");
  if (density != 0) {
    if (!Positive(density)) return Fail(error, f + ".density: must be > 0 (or absent: the slab's)");
    if (!AtLeast(error, f + ".density", density, lim::kMinDensity, "kg/m^3") ||
        !AtMost(error, f + ".density", density, lim::kMaxDensity, "kg/m^3"))
      return false;
  }
  return true;
}

std::vector<Bearing> FiniteElementSlab::BearingsOf(int support) const {
  std::vector<Bearing> out;
  for (const Bearing& b : bearings)
    if (b.support == support) out.push_back(b);
  std::sort(out.begin(), out.end(), [](const Bearing& a, const Bearing& b) { return a.y < b.y; });
  return out;
}

std::vector<double> FiniteElementSlab::RequiredRows(double width) const {
  if (girders.empty() && bearings.empty()) return {};
  std::vector<double> rows = {0.0, width / 2, width};
  for (std::size_t k = 0; k < girders.size(); ++k) {
    rows.push_back(girders[k].y);
    std::vector<Girder> sections = girders[k].per_span;
    if (sections.empty()) sections.push_back(girders[k]);
    for (const Girder& g : sections)
      if (g.by_dimensions) {
        // The web's faces: the slab over the web is the joint (fe_deck.cpp's JointSection).
        rows.push_back(std::max(0.0, girders[k].y - g.web_width / 2));
        rows.push_back(std::min(width, girders[k].y + g.web_width / 2));
      }
    if (k + 1 < girders.size()) rows.push_back(0.5 * (girders[k].y + girders[k + 1].y));
  }
  for (const Bearing& b : bearings) rows.push_back(b.y);
  std::sort(rows.begin(), rows.end());
  // Rows closer than 1e-9 of the width are one (the first of them).
  std::vector<double> out;
  for (double y : rows)
    if (out.empty() || y - out.back() > 1e-9 * width) out.push_back(y);
  out.back() = width;
  return out;
}

bool FiniteElementSlab::IsValid(std::size_t spans, double width, std::string* error) const {
  if (!std::isfinite(skew_deg) || std::abs(skew_deg) >= lim::kMaxSkewDeg)
    return Fail(error, "deck.skew_deg: must be in (-" + Num(lim::kMaxSkewDeg) + ", " +
                           Num(lim::kMaxSkewDeg) + ") degrees, got " + Num(skew_deg));
  if (!std::isfinite(element_size) || element_size < 0)
    return Fail(error, "deck.mesh.element_size: must be > 0 (or absent: the default)");
  if (!from_material) {
    if (!std::isfinite(shear_rigidity) || shear_rigidity < 0)
      return Fail(error, "deck.shear_rigidity: must be > 0 (or absent: no shear deformation)");
    if (!AtMost(error, "deck.shear_rigidity", shear_rigidity, lim::kMaxShearRigidity, "N/m"))
      return false;
    // A girder acts with the slab's membrane, which the plate's rigidities do not give.
    if (!girders.empty())
      return Fail(error,
                  "deck.girders: a girder deck's slab is given by its material (deck.slab: "
                  "thickness, E, nu, density), not by the plate's rigidities");
    return MembersValid(spans, width, error);
  }
  if (per_span && slabs.size() != spans)
    return Fail(error, "deck.slab: an array of " + std::to_string(slabs.size()) +
                           " slabs, the deck has " + std::to_string(spans) +
                           " spans (give one slab per span, or one object for all)");
  if (slabs.empty()) return Fail(error, "deck.slab: missing");
  for (std::size_t k = 0; k < slabs.size(); ++k)
    if (!slabs[k].IsValid(per_span ? "deck.slab[" + std::to_string(k) + "]" : "deck.slab", error))
      return false;
  return MembersValid(spans, width, error);
}

// Girders and bearings (FiniteElementSlab::IsValid's part for them).
bool FiniteElementSlab::MembersValid(std::size_t spans, double width, std::string* error) const {
  if (girders.size() > static_cast<std::size_t>(lim::kMaxGirders))
    return Fail(error, "deck.girders: " + std::to_string(girders.size()) + " girders, at most " +
                           std::to_string(lim::kMaxGirders));
  for (std::size_t k = 0; k < girders.size(); ++k) {
    const std::string f = "deck.girders[" + std::to_string(k) + "]";
    const std::vector<Girder>& own = girders[k].per_span;
    // Its one section, or every span's (where its own fields are not read: Girder::In).
    if (own.empty() && !girders[k].IsValid(f, width, error)) return false;
    if (!own.empty() && own.size() != spans)
      return Fail(error, f + ".sections: " + std::to_string(own.size()) +
                             " sections, the deck has " + std::to_string(spans) +
                             " spans (give one per span)");
    for (std::size_t q = 0; q < own.size(); ++q) {
      Girder one = own[q];
      one.y = girders[k].y;
      if (!one.per_span.empty())
        return Fail(error,
                    f + ".sections[" + std::to_string(q) + "]: a span's section has no sections");
      if (!one.IsValid(f + ".sections[" + std::to_string(q) + "]", width, error)) return false;
    }
    if (k > 0 && !(girders[k].y > girders[k - 1].y + 1e-6 * width))
      return Fail(error, f +
                             ".y: girders must be given in ascending y, each apart from the "
                             "last, got " +
                             Num(girders[k].y) + " after " + Num(girders[k - 1].y));
  }
  if (diaphragms.given()) {
    if (girders.empty())
      return Fail(error,
                  "deck.diaphragms: a deck without girders (deck.girders) has no "
                  "diaphragms (they act with the girders and the slab's membrane)");
    if (!diaphragms.section.IsValid("deck.diaphragms", width, error)) return false;
  }
  const int supports = static_cast<int>(spans) + 1;
  if (bearings.size() > static_cast<std::size_t>(lim::kMaxBearings))
    return Fail(error, "deck.bearings: " + std::to_string(bearings.size()) + " bearings, at most " +
                           std::to_string(lim::kMaxBearings));
  for (std::size_t k = 0; k < bearings.size(); ++k) {
    const Bearing& b = bearings[k];
    const std::string f = "deck.bearings[" + std::to_string(k) + "]";
    if (b.support < 1 || b.support > supports)
      return Fail(error, f + ".support: must be a support line, 1.." + std::to_string(supports) +
                             " from x = 0, got " + std::to_string(b.support));
    if (!std::isfinite(b.y) || b.y < 0 || b.y > width)
      return Fail(error,
                  f + ".y: must be on the deck, 0 <= y <= " + Num(width) + ", got " + Num(b.y));
    if (!std::isfinite(b.stiffness) || b.stiffness < 0)
      return Fail(error, f + ".stiffness: must be > 0 (N/m; or absent: a rigid bearing), got " +
                             Num(b.stiffness));
    if (!AtMost(error, f + ".stiffness", b.stiffness, lim::kMaxBearingStiffness, "N/m"))
      return false;
    if (b.stiffness > 0 && b.stiffness < lim::kMinBearingStiffness)
      return Fail(error, f + ".stiffness: must be >= " + Num(lim::kMinBearingStiffness) +
                             " N/m (a softer bearing does not carry a deck), got " +
                             Num(b.stiffness));
    if (!std::isfinite(b.rotational_stiffness) || b.rotational_stiffness < 0)
      return Fail(error, f + ".rotational_stiffness: must be >= 0 (N m/rad), got " +
                             Num(b.rotational_stiffness));
    if (!AtMost(error, f + ".rotational_stiffness", b.rotational_stiffness,
                lim::kMaxBearingStiffness, "N m/rad"))
      return false;
    if (!std::isfinite(b.depth) || b.depth > lim::kMaxGirderDimension + lim::kMaxThickness)
      return Fail(error, f + ".depth: must be >= 0 and <= " +
                             Num(lim::kMaxGirderDimension + lim::kMaxThickness) +
                             " m below the slab's mid-plane (or absent: 0), got " + Num(b.depth));
    if (b.depth > 0) {
      bool on_axis = false;
      for (const Girder& g : girders) on_axis = on_axis || std::abs(g.y - b.y) <= 1e-9 * width;
      if (!on_axis)
        return Fail(error, f +
                               ".depth: a bearing holds the deck below the slab only under a "
                               "girder (its section the arm), and y = " +
                               Num(b.y) + " is no girder's axis: leave depth out");
    }
    for (std::size_t q = 0; q < k; ++q)
      if (bearings[q].support == b.support && std::abs(bearings[q].y - b.y) <= 1e-6 * width)
        return Fail(error, f + ": a second bearing at support " + std::to_string(b.support) +
                               ", y = " + Num(b.y) + " (deck.bearings[" + std::to_string(q) +
                               "] is there)");
  }
  return true;
}

bool ModeSelection::IsValid(std::string* error) const {
  if (!(fmax_hz >= 0) || !std::isfinite(fmax_hz)) return Fail(error, "modes.fmax_hz: must be >= 0");
  if (!AtMost(error, "modes.fmax_hz", fmax_hz, lim::kMaxFmaxHz, "Hz")) return false;
  if (count < 0) return Fail(error, "modes.count: must be >= 1");
  if (!AtMost(error, "modes.count", count, lim::kMaxModes)) return false;
  return true;
}

bool RitzBasis::IsValid(std::string* error) const {
  if (beam_modes < 1) return Fail(error, "basis.beam_modes: must be >= 1");
  if (transverse_terms < 1) return Fail(error, "basis.transverse_terms: must be >= 1");
  if (elements_per_span < 2) return Fail(error, "basis.elements_per_span: must be >= 2");
  if (!AtMost(error, "basis.beam_modes", beam_modes, lim::kMaxBeamModes)) return false;
  if (!AtMost(error, "basis.transverse_terms", transverse_terms, lim::kMaxTransverseTerms, "",
              "Legendre polynomials of higher degree lose their precision"))
    return false;
  if (!AtMost(error, "basis.elements_per_span", elements_per_span, lim::kMaxElementsPerSpan))
    return false;
  if (static_transverse_terms < 0)
    return Fail(error, "basis.static_transverse_terms: must be >= 0 (0: the default)");
  if (!AtMost(error, "basis.static_transverse_terms", static_transverse_terms,
              lim::kMaxTransverseTerms, "",
              "Legendre polynomials of higher degree lose their precision"))
    return false;

  if (static_elements_across < 0)
    return Fail(error, "basis.static_elements_across: must be >= 0 (0: the default)");
  if (!AtMost(error, "basis.static_elements_across", static_elements_across,
              lim::kMaxStaticElementsAcross))
    return false;
  if (static_elements_across > 0 && static_transverse_terms > 0)
    return Fail(error, "basis.static_elements_across: " + std::to_string(static_elements_across) +
                           " and basis.static_transverse_terms: " +
                           std::to_string(static_transverse_terms) +
                           " both choose the static basis across the width (elements or Legendre "
                           "polynomials): state one");
  if (beam_modes * transverse_terms > lim::kMaxRitzSize)
    return Fail(error, "basis: beam_modes x transverse_terms = " +
                           std::to_string(beam_modes * transverse_terms) +
                           " must be <= " + std::to_string(lim::kMaxRitzSize) +
                           " (the dense eigenproblem grows as its cube)");
  return true;
}

int RitzBasis::StaticTerms() const {
  return static_transverse_terms > 0 ? static_transverse_terms : std::max(20, transverse_terms);
}

int RitzBasis::StaticElements(double width) const {
  // Edges of at most 0.4 m: 36 across the paper's deck, whose moments per width 0.9 m beside a
  // wheel are then within 0.1 % of 72 across and 0.3 % of an independent plate FE
  // (tests/test_effects.cpp); their DAFs within 0.05 %.
  constexpr double kStaticElementEdge = 0.4;  // m
  if (static_elements_across > 0) return static_elements_across;
  int n = static_cast<int>(std::ceil(width / kStaticElementEdge - 1e-9));
  n = std::max(8, n + (n % 2));
  return std::min(n, lim::kMaxStaticElementsAcross);
}

double DeckConfig::length() const { return std::accumulate(spans.begin(), spans.end(), 0.0); }

double DeckConfig::LineStart(double y) const {
  const double skew = model == DeckModel::kFiniteElement ? fe.skew_deg : 0.0;
  return y * std::tan(skew * std::numbers::pi / 180.0);
}

double DeckConfig::extent() const { return length() + std::max(0.0, LineStart(width)); }

bool DeckConfig::IsValid(std::string* error) const {
  if (spans.empty()) return Fail(error, "deck.spans: must hold at least one span");
  if (!AtMost(error, "deck.spans", static_cast<double>(spans.size()), lim::kMaxSpans, "spans"))
    return false;
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const std::string f = "deck.spans[" + std::to_string(i) + "]";
    if (!Positive(spans[i])) return Fail(error, f + ": must be > 0");
    if (!AtLeast(error, f, spans[i], lim::kMinSpan, "m") ||
        !AtMost(error, f, spans[i], lim::kMaxSpan, "m", "a deck span"))
      return false;
  }
  if (!Positive(width)) return Fail(error, "deck.width: must be > 0");
  if (!AtLeast(error, "deck.width", width, lim::kMinWidth, "m") ||
      !AtMost(error, "deck.width", width, lim::kMaxWidth, "m"))
    return false;
  if (!std::isfinite(damping_ratio) || damping_ratio < 0 || damping_ratio >= 1)
    return Fail(error, "deck.damping_ratio: must be in [0, 1)");
  if (!rayleigh.IsValid(error)) return false;
  std::string sub;
  if (!modes.IsValid(&sub)) return Fail(error, "deck." + sub);
  // A finite-element slab given by its material: the plate's rigidities are not used.
  if (model == DeckModel::kFiniteElement) {
    if (!fe.IsValid(spans.size(), width, error)) return false;
    if (fe.from_material) return true;
  }
  if (!Positive(thickness)) return Fail(error, "deck.thickness: must be > 0");
  if (!AtLeast(error, "deck.thickness", thickness, lim::kMinThickness, "m") ||
      !AtMost(error, "deck.thickness", thickness, lim::kMaxThickness, "m"))
    return false;
  if (!Positive(density)) return Fail(error, "deck.density: must be > 0");
  if (!AtLeast(error, "deck.density", density, lim::kMinDensity, "kg/m^3") ||
      !AtMost(error, "deck.density", density, lim::kMaxDensity, "kg/m^3"))
    return false;
  const struct {
    const char* name;
    double value;
  } rigidities[] = {{"deck.D_x", D_x}, {"deck.D_y", D_y}, {"deck.D_xy", D_xy}};
  for (const auto& r : rigidities) {
    if (!Positive(r.value)) return Fail(error, std::string(r.name) + ": must be > 0");
    if (!AtLeast(error, r.name, r.value, lim::kMinRigidity, "N m") ||
        !AtMost(error, r.name, r.value, lim::kMaxRigidity, "N m"))
      return false;
  }
  if (!std::isfinite(nu_xy) || nu_xy < 0 || nu_xy >= 0.5)
    return Fail(error, "deck.nu_xy: must be in [0, 0.5)");
  // Positive definiteness of the strain energy needs nu_xy^2 D_y < D_x.
  if (nu_xy * nu_xy * D_y >= D_x) return Fail(error, "deck.nu_xy: nu_xy^2 D_y must be < D_x");
  if (model == DeckModel::kFiniteElement) return true;
  if (!basis.IsValid(&sub)) return Fail(error, "deck." + sub);
  const long elements = static_cast<long>(spans.size()) * basis.elements_per_span;
  if (elements > lim::kMaxElements)
    return Fail(error, "deck.basis.elements_per_span: " + std::to_string(spans.size()) +
                           " spans x " + std::to_string(basis.elements_per_span) + " = " +
                           std::to_string(elements) +
                           " elements, must be <= " + std::to_string(lim::kMaxElements) +
                           " (the beam eigenproblem grows as its cube)");
  if (modes.fmax_hz == 0 && modes.count > basis.beam_modes * basis.transverse_terms)
    return Fail(error, "deck.modes.count: " + std::to_string(modes.count) +
                           " modes asked, the Ritz basis has only " +
                           std::to_string(basis.beam_modes * basis.transverse_terms) +
                           " (raise deck.basis.beam_modes or transverse_terms)");
  return true;
}

// Reading (every error a ConfigError naming the field).

namespace {

void ReadModes(ObjectReader r, ModeSelection* m) {
  if (r.Has("count") && r.Has("fmax_hz"))
    throw ConfigError(r.path(), "give either count or fmax_hz, not both");
  r.Optional("count", &m->count);
  if (r.Has("count") && m->count < 1) throw ConfigError(r.Path("count"), "must be >= 1");
  r.Optional("fmax_hz", &m->fmax_hz);
  if (r.Has("fmax_hz") && !(m->fmax_hz > 0)) throw ConfigError(r.Path("fmax_hz"), "must be > 0");
  r.Finish();
}

// The deck's damping: a modal ratio for every mode, or Rayleigh damping by two frequencies.
void ReadDamping(ObjectReader& r, DeckConfig* d) {
  if (r.Has("damping_ratio") && r.Has("rayleigh_damping"))
    throw ConfigError(r.Path("rayleigh_damping"),
                      "give either damping_ratio (every mode's) or rayleigh_damping, not both");
  r.Optional("damping_ratio", &d->damping_ratio);
  if (!r.Has("rayleigh_damping")) return;
  ObjectReader k = r.Object("rayleigh_damping");
  d->rayleigh.given = true;
  d->rayleigh.f1_hz = k.Number("f1_hz");
  d->rayleigh.zeta1 = k.Number("zeta1");
  d->rayleigh.f2_hz = k.Number("f2_hz");
  d->rayleigh.zeta2 = k.Number("zeta2");
  k.Finish();
}

void ReadBasis(ObjectReader r, RitzBasis* b) {
  r.Optional("beam_modes", &b->beam_modes);
  r.Optional("transverse_terms", &b->transverse_terms);
  r.Optional("elements_per_span", &b->elements_per_span);
  r.Optional("static_transverse_terms", &b->static_transverse_terms);
  r.Optional("static_elements_across", &b->static_elements_across);
  r.Finish();
}

}  // namespace

namespace {

void ReadGirderSection(ObjectReader& g, Girder* girder);

// A section's keys: the web's dimensions, then its properties, then its material.
constexpr const char* kDimensionKeys[] = {"web_width", "web_depth"};
constexpr const char* kPropertyKeys[] = {"area", "inertia", "torsion", "offset", "shear_area"};
constexpr const char* kMaterialKeys[] = {"E", "nu", "density"};

// The first of `keys` that `g` has, or null.
template <std::size_t N>
const char* FirstGiven(const ObjectReader& g, const char* const (&keys)[N]) {
  for (const char* k : keys)
    if (g.Has(k)) return k;
  return nullptr;
}

// A girder's sections per span ("sections": an array of sections, one per span), or its one
// section from `g` itself.
void ReadGirderSections(ObjectReader& g, Girder* girder) {
  if (!g.Has("sections")) {
    ReadGirderSection(g, girder);
    return;
  }
  for (const char* key :
       {FirstGiven(g, kDimensionKeys), FirstGiven(g, kPropertyKeys), FirstGiven(g, kMaterialKeys)})
    if (key)
      throw ConfigError(g.Path(key),
                        "give the section in every span's entry of sections, or "
                        "one section for all spans, not both");
  const Json& list = g.Array("sections");
  if (list.empty()) throw ConfigError(g.Path("sections"), "an empty array: give one per span");
  for (std::size_t k = 0; k < list.size(); ++k) {
    ObjectReader one(list[k], IndexPath(g.Path("sections"), k));
    Girder section;
    ReadGirderSection(one, &section);
    one.Finish();
    girder->per_span.push_back(section);
  }
}

// One girder's section and material from `g` (its y read by the caller).
void ReadGirderSection(ObjectReader& g, Girder* girder) {
  const bool dims = FirstGiven(g, kDimensionKeys) != nullptr;
  const bool props = FirstGiven(g, kPropertyKeys) != nullptr;
  if (dims && props)
    throw ConfigError(g.path(),
                      "give the web's dimensions (web_width, web_depth) or the section's "
                      "properties (area, inertia, torsion, offset), not both");
  girder->by_dimensions = !props;
  if (girder->by_dimensions) {
    girder->web_width = g.Number("web_width");
    girder->web_depth = g.Number("web_depth");
  } else {
    girder->area = g.Number("area");
    girder->inertia = g.Number("inertia");
    girder->torsion = g.Number("torsion");
    girder->offset = g.Number("offset");
    g.Optional("shear_area", &girder->shear_area);
    if (g.Has("shear_area") && !(girder->shear_area > 0))
      throw ConfigError(g.Path("shear_area"), "must be > 0 (or absent: 5/6 of the area)");
  }
  for (const auto& [key, value] :
       {std::pair{"E", &girder->E}, std::pair{"density", &girder->density}}) {
    g.Optional(key, value);
    if (g.Has(key) && !(*value > 0))
      throw ConfigError(g.Path(key), "must be > 0 (or absent: the slab's)");
  }
  g.Optional("nu", &girder->nu);
  if (g.Has("nu") && !(girder->nu >= 0)) throw ConfigError(g.Path("nu"), "must be in [0, 0.5)");
}

// deck.girders: an array of girders, or one object whose y is an array (one girder per y, each
// with the object's section).
void ReadGirders(ObjectReader& r, DeckConfig* d) {
  const Json& given = r.Raw("girders");
  if (given.is_array()) {
    if (given.empty())
      throw ConfigError(r.Path("girders"), "an empty array: leave it out for a slab");
    for (std::size_t k = 0; k < given.size(); ++k) {
      ObjectReader g(given[k], IndexPath(r.Path("girders"), k));
      Girder girder;
      girder.y = g.Number("y");
      ReadGirderSections(g, &girder);
      g.Finish();
      d->fe.girders.push_back(girder);
    }
    return;
  }
  ObjectReader g = r.Object("girders");
  const std::vector<double> ys = g.Numbers("y");
  if (ys.empty()) throw ConfigError(g.Path("y"), "an empty array: give every girder's axis");
  Girder girder;
  ReadGirderSections(g, &girder);
  g.Finish();
  for (double y : ys) {
    girder.y = y;
    d->fe.girders.push_back(girder);
  }
}

// deck.diaphragms: {"at": ["supports", "midspans"], and a girder's section}.
void ReadDiaphragms(ObjectReader& r, DeckConfig* d) {
  ObjectReader g = r.Object("diaphragms");
  const Json& at = g.Raw("at");
  if (!at.is_array() || at.empty())
    throw ConfigError(g.Path("at"), "must be an array of \"supports\" and (or) \"midspans\"");
  Diaphragms& dia = d->fe.diaphragms;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const std::string where = at[k].is_string() ? at[k].get<std::string>() : "";
    if (where == "supports")
      dia.at_supports = true;
    else if (where == "midspans")
      dia.at_midspans = true;
    else
      throw ConfigError(IndexPath(g.Path("at"), k), "must be \"supports\" or \"midspans\"");
  }
  ReadGirderSection(g, &dia.section);
  g.Finish();
}

// deck.bearings: an array of bearings ({support, y, stiffness, rotational_stiffness}), or one
// object {"under_girders": true, stiffness, rotational_stiffness} that puts a bearing on every
// girder's axis at every support line.
void ReadBearings(ObjectReader& r, DeckConfig* d) {
  auto spring = [](ObjectReader& b, Bearing* bearing) {
    b.Optional("stiffness", &bearing->stiffness);
    if (b.Has("stiffness") && !(bearing->stiffness > 0))
      throw ConfigError(b.Path("stiffness"), "must be > 0 (N/m; or absent: a rigid bearing)");
    b.Optional("rotational_stiffness", &bearing->rotational_stiffness);
    b.Optional("depth", &bearing->depth);
    if (b.Has("depth") && !(bearing->depth >= 0))
      throw ConfigError(b.Path("depth"),
                        "must be >= 0 (m below the slab's mid-plane; or absent: 0)");
  };
  const Json& given = r.Raw("bearings");
  if (given.is_array()) {
    if (given.empty())
      throw ConfigError(r.Path("bearings"), "an empty array: leave it out for line supports");
    for (std::size_t k = 0; k < given.size(); ++k) {
      ObjectReader b(given[k], IndexPath(r.Path("bearings"), k));
      Bearing bearing;
      bearing.support = b.Integer("support");
      bearing.y = b.Number("y");
      spring(b, &bearing);
      b.Finish();
      d->fe.bearings.push_back(bearing);
    }
    return;
  }
  ObjectReader b = r.Object("bearings");
  bool under = false;
  b.Optional("under_girders", &under);
  if (!under)
    throw ConfigError(b.Path("under_girders"),
                      "must be true (a bearing under every girder at every support line), or give "
                      "deck.bearings as an array of bearings");
  if (d->fe.girders.empty())
    throw ConfigError(b.Path("under_girders"), "the deck has no girders (deck.girders)");
  Bearing bearing;
  spring(b, &bearing);
  b.Finish();
  for (int s = 1; s <= static_cast<int>(d->spans.size()) + 1; ++s)
    for (const Girder& g : d->fe.girders) {
      bearing.support = s, bearing.y = g.y;
      d->fe.bearings.push_back(bearing);
    }
}

// A finite-element deck: spans, width, skew, the slab (its material, per span or for all) or the
// plate's rigidities, damping, modes and mesh.
void ReadFiniteElementDeck(ObjectReader& r, DeckConfig* d) {
  d->spans = r.Numbers("spans");
  d->width = r.Number("width");
  r.Optional("skew_deg", &d->fe.skew_deg);
  if (r.Has("slab")) {
    // Isotropic slabs by their material: the plate's rigidities may not be given beside them.
    for (const char* key :
         {"thickness", "density", "D_x", "D_y", "D_xy", "nu_xy", "shear_rigidity"})
      if (r.Has(key))
        throw ConfigError(r.Path(key),
                          "give either a slab (its material) or the plate's "
                          "rigidities, not both");
    auto read = [](ObjectReader s) {
      SlabSection slab;
      slab.thickness = s.Number("thickness");
      slab.E = s.Number("E");
      s.Optional("nu", &slab.nu);
      slab.density = s.Number("density");
      s.Optional("shear_factor", &slab.shear_factor);
      s.Finish();
      return slab;
    };
    const Json& given = r.Raw("slab");
    if (given.is_array()) {
      if (given.empty())
        throw ConfigError(r.Path("slab"), "an empty array: give one slab per span (or one object)");
      d->fe.per_span = true;
      for (std::size_t k = 0; k < given.size(); ++k)
        d->fe.slabs.push_back(read(ObjectReader(given[k], IndexPath(r.Path("slab"), k))));
    } else {
      d->fe.slabs.push_back(read(r.Object("slab")));
    }
    if (!d->fe.per_span)
      d->fe.slabs.resize(std::max<std::size_t>(1, d->spans.size()), d->fe.slabs[0]);
  } else {
    // An orthotropic plate by its rigidities, as the Ritz plate takes it.
    d->fe.from_material = false;
    d->thickness = r.Number("thickness");
    d->density = r.Number("density");
    d->D_x = r.Number("D_x");
    d->D_y = r.Number("D_y");
    d->D_xy = r.Number("D_xy");
    d->nu_xy = r.Number("nu_xy");
    r.Optional("shear_rigidity", &d->fe.shear_rigidity);
    if (r.Has("shear_rigidity") && !(d->fe.shear_rigidity > 0))
      throw ConfigError(r.Path("shear_rigidity"), "must be > 0 (or absent: no shear deformation)");
  }
  ReadDamping(r, d);
  if (r.Has("modes")) ReadModes(r.Object("modes"), &d->modes);
  if (r.Has("mesh")) {
    ObjectReader m = r.Object("mesh");
    m.Optional("element_size", &d->fe.element_size);
    if (m.Has("element_size") && !(d->fe.element_size > 0))
      throw ConfigError(m.Path("element_size"), "must be > 0");
    m.Finish();
  }
  if (r.Has("girders")) ReadGirders(r, d);
  if (r.Has("bearings")) ReadBearings(r, d);
  if (r.Has("diaphragms")) ReadDiaphragms(r, d);
  r.Finish();
}

}  // namespace

DeckConfig ReadDeckConfig(const Json& json, const std::string& path) {
  ObjectReader r(json, path);
  DeckConfig d;
  if (r.Has("model")) d.model = DeckModelFromName(r.String("model"), r.Path("model"));
  if (d.model == DeckModel::kFiniteElement) {
    ReadFiniteElementDeck(r, &d);
    RequireValidAt(d, "deck", path);
    return d;
  }
  d.spans = r.Numbers("spans");
  d.width = r.Number("width");
  d.thickness = r.Number("thickness");
  d.density = r.Number("density");
  d.D_x = r.Number("D_x");
  d.D_y = r.Number("D_y");
  d.D_xy = r.Number("D_xy");
  d.nu_xy = r.Number("nu_xy");
  ReadDamping(r, &d);
  if (r.Has("modes")) ReadModes(r.Object("modes"), &d.modes);
  if (r.Has("basis")) ReadBasis(r.Object("basis"), &d.basis);
  r.Finish();
  RequireValidAt(d, "deck", path);
  return d;
}

}  // namespace bridgemc
