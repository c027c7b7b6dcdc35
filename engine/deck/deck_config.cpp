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

bool FiniteElementSlab::IsValid(std::size_t spans, std::string* error) const {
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
    return true;
  }
  if (per_span && slabs.size() != spans)
    return Fail(error, "deck.slab: an array of " + std::to_string(slabs.size()) +
                           " slabs, the deck has " + std::to_string(spans) +
                           " spans (give one slab per span, or one object for all)");
  if (slabs.empty()) return Fail(error, "deck.slab: missing");
  for (std::size_t k = 0; k < slabs.size(); ++k)
    if (!slabs[k].IsValid(per_span ? "deck.slab[" + std::to_string(k) + "]" : "deck.slab", error))
      return false;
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
    if (!fe.IsValid(spans.size(), error)) return false;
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
