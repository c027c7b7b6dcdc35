#include "bridgemc/effects.hpp"

#include <cmath>
#include <set>

#include "bridgemc/config_error.hpp"
#include "bridgemc/validation.hpp"

namespace bridgemc {

double SupportX(const DeckConfig& deck, int support) {
  double x = 0;
  for (int s = 0; s + 1 < support && s < static_cast<int>(deck.spans.size()); ++s)
    x += deck.spans[s];
  return x;
}

bool EffectConfig::IsValid(const DeckConfig& deck, const std::string& field,
                           std::string* error) const {
  const double L = deck.length(), b = deck.width;
  const int supports = static_cast<int>(deck.spans.size()) + 1;
  if (label.empty()) return Fail(error, field + ".label: must not be empty");
  auto inside = [&](const char* name, double v, double lo, double hi, bool open) {
    if (!std::isfinite(v) || (open ? !(v > lo && v < hi) : !(v >= lo && v <= hi)))
      return Fail(error, field + "." + name + ": must be " + (open ? "inside " : "on ") +
                             "the deck, " + Num(lo) + (open ? " < " : " <= ") + name +
                             (open ? " < " : " <= ") + Num(hi) + ", got " + Num(v));
    return true;
  };
  auto strip = [&] {
    if (!inside("y0", y0, 0, b, false) || !inside("y1", y1, 0, b, false)) return false;
    if (!(y1 > y0)) return Fail(error, field + ".y1: must be > y0");
    return true;
  };
  auto support_ok = [&] {
    if (support < 1 || support > supports)
      return Fail(error, field + ".support: must be a support line, 1.." +
                             std::to_string(supports) + " from x = 0, got " +
                             std::to_string(support));
    return true;
  };
  // On a skewed deck the line y enters at LineStart(y) (a point) and a section through (x, b/2)
  // runs along the supports (deck_config.hpp).
  const double at_y = deck.LineStart(y), mid = deck.LineStart(b / 2);
  switch (kind) {
    case EffectKind::kDeflection:
      if (!inside("y", y, 0, b, false) || !inside("x", x, at_y, at_y + L, true)) return false;
      for (int s = 2; s < supports; ++s) {
        if (std::abs(x - at_y - SupportX(deck, s)) < 1e-6 * L)
          return Fail(error, field + ".x: lies on the support at x = " +
                                 Num(at_y + SupportX(deck, s)) + ", where w = 0");
      }
      return true;
    case EffectKind::kMomentX:
    case EffectKind::kMomentY:
      return inside("y", y, 0, b, false) && inside("x", x, at_y, at_y + L, true);
    case EffectKind::kStripMoment:
      return inside("x", x, mid, mid + L, true) && strip();
    case EffectKind::kSectionMoment:
      return inside("x", x, mid, mid + L, true);
    case EffectKind::kReaction:
      return support_ok();
    case EffectKind::kGirderMoment: {
      const std::vector<Girder>& girders = deck.fe.girders;
      if (deck.model != DeckModel::kFiniteElement || girders.empty())
        return Fail(error, field +
                               ".kind: a girder_moment needs a finite-element deck with "
                               "girders (deck.girders)");
      bool on = false;
      std::string axes;
      for (const Girder& g : girders) {
        on = on || std::abs(g.y - y) <= 1e-9 * b;
        axes += (axes.empty() ? "" : ", ") + Num(g.y);
      }
      if (!std::isfinite(y) || !on)
        return Fail(error, field + ".y: must be a girder's axis (" + axes + "), got " + Num(y));
      return inside("x", x, at_y, at_y + L, false);
    }
    case EffectKind::kBearingReaction: {
      if (!support_ok()) return false;
      const std::vector<Bearing> bearings = deck.model == DeckModel::kFiniteElement
                                                ? deck.fe.BearingsOf(support)
                                                : std::vector<Bearing>{};
      if (bearings.empty())
        return Fail(error, field + ".support: support " + std::to_string(support) +
                               " has no bearings (deck.bearings; a line support's is a "
                               "reaction)");
      std::string at;
      for (const Bearing& g : bearings) {
        if (std::abs(g.y - y) <= 1e-9 * b) return true;
        at += (at.empty() ? "" : ", ") + Num(g.y);
      }
      return Fail(error, field + ".y: must be a bearing's y on support " + std::to_string(support) +
                             " (" + at + "), got " + Num(y));
    }
    case EffectKind::kStripReaction:
      if (!support_ok() || !strip()) return false;
      if (deck.model == DeckModel::kFiniteElement && !deck.fe.BearingsOf(support).empty())
        return Fail(error, field + ".support: support " + std::to_string(support) +
                               " rests on bearings: take their bearing_reaction");
      return true;
    case EffectKind::kSectionShear:
      if (!support_ok()) return false;
      if (side == ShearSide::kLeft && support == 1)
        return Fail(error, field + ".side: support 1 is the deck's start; no span lies left of it");
      if (side == ShearSide::kRight && support == supports)
        return Fail(error, field + ".side: support " + std::to_string(supports) +
                               " is the deck's end; no span lies right of it");
      return true;
  }
  return true;
}

std::vector<EffectConfig> DefaultEffects(const DeckConfig& deck, const std::vector<double>& px,
                                         const std::vector<double>& py,
                                         const std::vector<std::string>& labels, int girders) {
  std::vector<EffectConfig> e;
  auto add = [&](EffectKind kind, std::string label) {
    EffectConfig c;
    c.kind = kind;
    c.label = std::move(label);
    e.push_back(c);
    return &e.back();
  };
  for (std::size_t p = 0; p < px.size(); ++p) {
    EffectConfig* d = add(EffectKind::kDeflection, labels[p]);
    d->x = px[p], d->y = py[p];
  }
  for (std::size_t p = 0; p < px.size(); ++p) {
    std::string mx = "Mx:";
    mx += labels[p];
    EffectConfig* m = add(EffectKind::kMomentX, mx);
    m->x = px[p], m->y = py[p];
  }
  const int spans = static_cast<int>(deck.spans.size());
  const double b = deck.width;
  const bool own_girders = deck.model == DeckModel::kFiniteElement && !deck.fe.girders.empty();
  auto label_of = [](const char* head, int a, char sep, int c) {
    std::string label = head;
    label += std::to_string(a);
    label += sep;
    label += std::to_string(c);
    return label;
  };
  if (own_girders) {
    // A deck with girders: each girder's moment at every mid-span ("M:S1G1") and over every
    // inner support ("M:P2G1") instead of the plate's strips.
    const std::vector<Girder>& own = deck.fe.girders;
    auto girder_moment = [&](std::string label, double x_at_y0, double y) {
      EffectConfig* c = add(EffectKind::kGirderMoment, std::move(label));
      c->x = deck.LineStart(y) + x_at_y0, c->y = y;
    };
    for (int s = 1; s <= spans; ++s)
      for (std::size_t g = 0; g < own.size(); ++g)
        girder_moment(label_of("M:S", s, 'G', static_cast<int>(g) + 1),
                      SupportX(deck, s) + 0.5 * deck.spans[s - 1], own[g].y);
    for (int j = 2; j <= spans; ++j)
      for (std::size_t g = 0; g < own.size(); ++g)
        girder_moment(label_of("M:P", j, 'G', static_cast<int>(g) + 1), SupportX(deck, j),
                      own[g].y);
  } else {
    for (int s = 1; s <= spans; ++s) {
      const double mid = deck.LineStart(b / 2) + SupportX(deck, s) + 0.5 * deck.spans[s - 1];
      for (int g = 1; g <= girders; ++g) {
        EffectConfig* c = add(EffectKind::kStripMoment, label_of("M:S", s, 'G', g));
        c->x = mid, c->y0 = (g - 1) * b / girders, c->y1 = g * b / girders;
      }
    }
  }
  for (int s = 1; s <= spans; ++s) {
    std::string label = "M:S";
    label += std::to_string(s);
    add(EffectKind::kSectionMoment, label)->x =
        deck.LineStart(b / 2) + SupportX(deck, s) + 0.5 * deck.spans[s - 1];
  }
  for (int j = 2; j <= spans; ++j) {
    std::string label = "M:P";
    label += std::to_string(j);
    add(EffectKind::kSectionMoment, label)->x = deck.LineStart(b / 2) + SupportX(deck, j);
  }
  for (int j = 1; j <= spans + 1; ++j) {
    std::string label = "R:P";
    label += std::to_string(j);
    add(EffectKind::kReaction, label)->support = j;
    // A support line on bearings: each bearing's too ("R:P1B1", from y = 0).
    const std::vector<Bearing> bearings =
        deck.model == DeckModel::kFiniteElement ? deck.fe.BearingsOf(j) : std::vector<Bearing>{};
    for (std::size_t k = 0; k < bearings.size(); ++k) {
      EffectConfig* r =
          add(EffectKind::kBearingReaction, label_of("R:P", j, 'B', static_cast<int>(k) + 1));
      r->support = j, r->y = bearings[k].y;
    }
  }
  for (int j = 1; j <= spans + 1; ++j) {
    std::string label = "V:P";
    label += std::to_string(j);
    EffectConfig* v = add(EffectKind::kSectionShear, label);
    v->support = j;
    v->side = j == 1 ? ShearSide::kRight : j == spans + 1 ? ShearSide::kLeft : ShearSide::kAuto;
  }
  return e;
}

std::vector<EffectConfig> ReadEffects(const Json& j, const std::string& path) {
  if (!j.is_array()) throw ConfigError(path, "must be an array of effects");
  if (j.empty())
    throw ConfigError(path,
                      "must hold at least one effect (leave the key out for the default "
                      "set)");
  std::vector<EffectConfig> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    ObjectReader r(j[i], IndexPath(path, i));
    EffectConfig e;
    const std::string kind = r.String("kind");
    const auto k = ParseEffectKind(kind);
    if (!k) {
      std::string names;
      for (const auto& info : kEffectKinds)
        names += (names.empty() ? "" : ", ") + std::string(info.name);
      throw ConfigError(r.Path("kind"), "must be one of " + names);
    }
    e.kind = *k;
    e.label = r.String("label");
    // The locations the kind takes (its row of kEffectKinds), and a shear's side.
    const EffectKindInfo& info = Info(e.kind);
    if (info.at_support) e.support = r.Integer("support");
    if (info.at_x) e.x = r.Number("x");
    if (info.at_y) e.y = r.Number("y");
    if (info.strip) e.y0 = r.Number("y0"), e.y1 = r.Number("y1");
    if (e.kind == EffectKind::kSectionShear) {
      std::string side = "auto";
      r.Optional("side", &side);
      const auto parsed = ParseShearSide(side);
      if (!parsed) throw ConfigError(r.Path("side"), "must be \"auto\", \"left\" or \"right\"");
      e.side = *parsed;
    }
    // A key of another kind would be ignored: refuse it, naming what this kind takes.
    try {
      r.Finish();
    } catch (const ConfigError& err) {
      throw ConfigError(std::string(err.what()) + " (a " + kind + " takes " + Info(e.kind).where +
                        ")");
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace bridgemc
