// Configuration of the deck: geometry, orthotropic rigidities, damping, which modes to keep and
// how fine the Rayleigh-Ritz basis is. Units are SI throughout (m, kg, N, s).
#pragma once

#include <string>
#include <vector>
#include "bridgemc/json_reader.hpp"

namespace bridgemc {

struct ModeSelection {
  // Keep the lowest `count` modes (used when fmax_hz <= 0). Neither count nor fmax_hz (0 and
  // 0): the modes are chosen from the case's DAF tolerance (accuracy.hpp).
  int count = 0;
  // Keep every mode up to this frequency (Hz) instead, when > 0.
  double fmax_hz = 0.0;

  bool IsValid(std::string* error) const;
};

struct RitzBasis {
  // Continuous-beam modes along the deck in the Rayleigh-Ritz basis.
  int beam_modes = 30;
  // Legendre polynomials across the width in the basis.
  int transverse_terms = 14;
  // Cubic Hermite elements per span that discretise the continuous-beam modes.
  int elements_per_span = 40;
  // The static solver's transverse functions (static_basis.hpp), which compute the quasi-static
  // reference and the static correction. By default cubic Hermite elements across
  // (static_elements_across; 0: StaticElements' rule), which resolve the moments beside a wheel;
  // a stated static_transverse_terms > 0 takes that many Legendre polynomials instead (the basis
  // of bridgemc 0.9 and older, with max(20, transverse_terms) there: a stored study of that
  // version that stated neither is read with it, study_config.cpp).
  int static_transverse_terms = 0;
  int static_elements_across = 0;

  bool IsValid(std::string* error) const;
  // Legendre polynomials in the static basis (static_transverse_terms stated).
  bool StaticLegendre() const { return static_transverse_terms > 0; }
  // Their count: static_transverse_terms, or 0.9's default max(20, transverse_terms).
  int StaticTerms() const;
  // The elements across a deck of this width: static_elements_across, or the default: edges of
  // at most 0.4 m (deck_config.cpp says why), an even count (a node on the centreline), at least
  // 8, at most kMaxStaticElementsAcross.
  int StaticElements(double width) const;
};

// How the deck is modelled: the Rayleigh-Ritz orthotropic plate (the fast path for a uniform
// rectangular plate on line supports) or finite elements (deck/fe/: a Reissner-Mindlin slab, and
// skewed supports).
enum class DeckModel { kRitzPlate, kFiniteElement };
std::string DeckModelName(DeckModel m);
DeckModel DeckModelFromName(const std::string& name, const std::string& field);

// One span's slab of a finite-element deck: thickness (m), Young's modulus (Pa), Poisson's ratio,
// density (kg/m^3), and the Reissner-Mindlin plate's transverse shear correction factor.
struct SlabSection {
  double thickness = 0.0, E = 0.0, nu = 0.2, density = 0.0;
  double shear_factor = 5.0 / 6.0;
  // `field`: "deck.slab" or "deck.slab[k]", for the messages.
  bool IsValid(const std::string& field, std::string* error) const;
};

// A girder of a finite-element deck: a beam along x on the axis y, below the slab and acting
// compositely with it (its centroid `offset` below the slab's mid-plane, rigidly tied to the
// slab's nodes on that axis: deck/fe/girder_beam.hpp). Given by the dimensions of a rectangular
// web right below the slab (web_width x web_depth), or by its section's properties; its material
// the slab's unless given.
struct Girder {
  double y = 0.0;
  bool by_dimensions = true;
  double web_width = 0.0, web_depth = 0.0;  // m (by_dimensions)
  // By properties: area (m^2), second moment about its own horizontal centroidal axis (m^4),
  // St Venant torsion constant (m^4), centroid below the slab's mid-plane (m), shear area (m^2;
  // 0: 5/6 of the area).
  double area = 0.0, inertia = 0.0, torsion = 0.0, offset = 0.0, shear_area = 0.0;
  double E = 0.0, nu = -1.0, density = 0.0;  // 0 (nu -1): the slab's
  // A section of its own in every span ("sections": one per span, each a girder's section
  // without y; empty: this one in every span). Given, the girder's own section fields are unused
  // (every reader takes In(span)); a list's entries have no list of their own.
  std::vector<Girder> per_span;
  // Its section in span k (0-based).
  const Girder& In(std::size_t span) const { return per_span.empty() ? *this : per_span[span]; }
  // `field`: "deck.girders[k]", for the messages.
  bool IsValid(const std::string& field, double width, std::string* error) const;
};

// A girder's section as the element takes it (by dimensions: A = b d, I = b d^3 / 12, the
// rectangle's St Venant constant, offset = slab thickness / 2 + d / 2, shear area 5/6 A, polar
// moment b d (b^2 + d^2) / 12; by properties the polar moment is the inertia, a thin web's
// lateral moment being small), over the slab `slab` of its span (whose material it takes unless
// it has its own).
struct GirderSection {
  double E = 0, G = 0, area = 0, inertia = 0, torsion = 0, offset = 0, shear_area = 0;
  double polar = 0;  // about the centroid (m^4): the twisting's rotary inertia
  double density = 0;
};
GirderSection SectionOf(const Girder& girder, const SlabSection& slab);
// The St Venant torsion constant of a solid rectangle a x b (m^4; Roark's series form, within
// 0.1 % of the exact series for every aspect ratio).
double RectangleTorsionConstant(double a, double b);

// A girder deck's diaphragms: beams across the deck along its support lines and (or) the node
// columns at its mid-spans (parallel to the supports on a skewed deck), below the slab at their
// offset as a girder is, with a girder's section (its y unused).
struct Diaphragms {
  bool at_supports = false, at_midspans = false;
  Girder section;
  bool given() const { return at_supports || at_midspans; }
};

// A bearing of a finite-element deck: a point support of the slab at (support line, y), rigid
// (stiffness 0) or a vertical spring (N/m), and a rotational spring about the support line
// (N m/rad; 0: free to turn). A support line with bearings rests on them alone; one without rests
// along its whole length (a line support).
struct Bearing {
  int support = 0;  // 1..spans + 1 from x = 0
  double y = 0.0;
  double stiffness = 0.0;
  double rotational_stiffness = 0.0;
  // How far below the slab's mid-plane it holds the deck in plan (m; 0: at the mid-plane): what
  // matters for the bearing that holds the deck in plan (a support line's first on a girder's
  // axis: fe_deck.hpp, invariant 1), whose girder's section is the arm to its level; only 0 off
  // every girder's axis.
  double depth = 0.0;
  bool rigid() const { return stiffness == 0.0; }
};

// A finite-element deck's slab and mesh (deck.model "finite_element"): an isotropic solid slab
// ("slab": its material, the same for every span or one per span) or an orthotropic plate by its
// rigidities (DeckConfig's thickness, density, D_x, D_y, D_xy, nu_xy, as the Ritz plate takes
// them), the support lines skewed by one angle.
struct FiniteElementSlab {
  // The slab given by its material (true), or the plate by its rigidities (false).
  bool from_material = true;
  // The plate by its rigidities: its transverse shear rigidity (N/m, the same in both
  // directions); 0: none given, the plate does not deform in shear (Kirchhoff's plate, as the
  // Ritz plate; fe_deck.hpp says how).
  double shear_rigidity = 0.0;
  // The angle every support line makes with the y axis (degrees, 0: square supports): support k
  // runs through (X_k + y tan(skew), y); the spans are measured along x.
  double skew_deg = 0.0;
  // The slab of every span, in span order (from_material; "slab" as one object gives every span
  // the same); per_span: it was given as an array, one per span.
  std::vector<SlabSection> slabs;
  bool per_span = false;
  // Target element edge (m); 0: the default (fe_deck.hpp: min(span / 60, width / 30)).
  double element_size = 0.0;
  // Girders (ascending y) and bearings (by support, then y); none: a slab on line supports.
  std::vector<Girder> girders;
  std::vector<Bearing> bearings;
  Diaphragms diaphragms;
  // The bearings of support line `support` (1-based), ascending in y.
  std::vector<Bearing> BearingsOf(int support) const;
  // The node rows the mesh must have (deck/fe/plate_mesh.hpp): every girder's axis, the middle
  // between neighbouring girders (the edges of their shares, fe_effects.cpp), every bearing's y
  // and the centreline; empty for a slab on line supports (its rows are uniform).
  std::vector<double> RequiredRows(double width) const;

  // `spans`: the deck's span count (an array of slabs holds one per span); `width` the deck's.
  bool IsValid(std::size_t spans, double width, std::string* error) const;
  bool MembersValid(std::size_t spans, double width, std::string* error) const;
};

// Rayleigh damping, C = alpha M + beta K, given by two frequencies and the damping ratios there:
// xi(omega) = alpha / (2 omega) + beta omega / 2 through (f1_hz, zeta1) and (f2_hz, zeta2). It is
// diagonal in the undamped modes, so each mode gets its own ratio xi(omega_n).
struct RayleighDamping {
  bool given = false;
  double f1_hz = 0, zeta1 = 0, f2_hz = 0, zeta2 = 0;
  double Alpha() const;  // 1/s
  double Beta() const;   // s
  double RatioAt(double omega) const { return Alpha() / (2 * omega) + Beta() * omega / 2; }
  bool IsValid(std::string* error) const;
};

struct DeckConfig {
  DeckModel model = DeckModel::kRitzPlate;
  // Span lengths l_1..l_n (m), entrance to exit.
  std::vector<double> spans = {24.0, 30.0, 24.0};
  // Deck width b (m), between the free long edges.
  double width = 13.715;
  // Plate thickness h (m); the mass per area is density * thickness.
  double thickness = 0.212;
  // Density rho (kg/m^3).
  double density = 3265.0;
  // Flexural rigidity along x (N m).
  double D_x = 2.41e9;
  // Flexural rigidity across (N m).
  double D_y = 2.18e7;
  // Torsional rigidity (N m).
  double D_xy = 1.14e8;
  // Poisson ratio nu_xy; H = nu_xy D_y + 2 D_xy.
  double nu_xy = 0.3;
  // Modal damping ratio, the same for every mode (the paper gives none), unless Rayleigh damping
  // is given instead.
  double damping_ratio = 0.02;
  RayleighDamping rayleigh;
  // The damping ratio of the mode of circular frequency omega: the one owner of the rule.
  double DampingRatio(double omega) const {
    return rayleigh.given ? rayleigh.RatioAt(omega) : damping_ratio;
  }
  ModeSelection modes;
  RitzBasis basis;
  // model kFiniteElement: the slab and its mesh. A slab given by its material (fe.slabs) leaves
  // the Ritz plate's thickness, density, D_x, D_y, D_xy, nu_xy and basis unused (the finite-
  // element deck reads its slabs); a plate given by its rigidities uses the first six.
  FiniteElementSlab fe;

  // Sum of the spans: the deck's length along every line y = const.
  double length() const;
  // From x = 0 to the deck's farthest point along x: the length, and width x tan(skew) more on a
  // deck skewed by a positive angle (the last support line at y = width). A crossing runs until
  // its last wheel has passed it.
  double extent() const;
  // Where the line y = const enters the deck: y tan(skew) on a skewed finite-element deck, else 0
  // (support k crosses the line at LineStart(y) + the first k spans). The one owner of the skew's
  // geometry outside the mesh.
  double LineStart(double y) const;
  // Sections across a skewed deck run along its support lines: the one "at x" passes through
  // (x, width / 2) (the centre of the parallelogram for x = mid-span + LineStart(width / 2)).
  double mass_per_area() const { return density * thickness; }
  bool IsValid(std::string* error) const;
};

// The mesh a finite-element deck gets (deck/fe/fe_deck.hpp, invariant 4): elements per span and
// across the width, each an even count (a node column at mid-span, a node row on the centreline).
void FeMeshDivisions(const DeckConfig& config, std::vector<int>* per_span, int* across);
// That mesh's node columns (along the deck) and rows (across it).
void FeMeshSize(const DeckConfig& config, long* columns, long* rows);
// That mesh's node rows' y, ascending from 0 to the width: uniform on a slab (width j / across);
// on a girder deck every required row (FiniteElementSlab::RequiredRows) and between each two
// the fewest equal rows of at most the element size (the elements across at least
// kMinFeElementsAcross).
std::vector<double> FeMeshRows(const DeckConfig& config);

// Reads a deck; every error is a ConfigError naming the field (from `path`).
DeckConfig ReadDeckConfig(const Json& json, const std::string& path = "deck");

}  // namespace bridgemc
