// The kinds of load effect and the sides of a section shear: one table each, serving JSON, the
// command line, printing and the study file (whose `effects.kind` column holds these names).
// Header-only and free of the engine's types, so the store can read and check a kind too.
#pragma once

#include <optional>
#include <string_view>
#include <utility>

namespace bridgemc {

enum class EffectKind {
  kDeflection,
  kMomentX,
  kMomentY,
  kStripMoment,
  kSectionMoment,
  kReaction,
  kStripReaction,
  kSectionShear,
  kGirderMoment,
  kBearingReaction,
};

struct EffectKindInfo {
  EffectKind kind;
  const char* name;   // in JSON, on the command line, in the study file
  const char* unit;   // SI
  const char* where;  // which location fields it takes, for messages
  // Which locations it has (the others are null in JSON and in the study file).
  bool at_x, at_y, strip, at_support;
};
inline constexpr EffectKindInfo kEffectKinds[] = {
    {EffectKind::kDeflection, "deflection", "m", "x, y", true, true, false, false},
    {EffectKind::kMomentX, "moment_x", "N m/m", "x, y", true, true, false, false},
    {EffectKind::kMomentY, "moment_y", "N m/m", "x, y", true, true, false, false},
    {EffectKind::kStripMoment, "strip_moment", "N m", "x, y0, y1", true, false, true, false},
    {EffectKind::kSectionMoment, "section_moment", "N m", "x", true, false, false, false},
    {EffectKind::kReaction, "reaction", "N", "support", false, false, false, true},
    {EffectKind::kStripReaction, "strip_reaction", "N", "support, y0, y1", false, false, true,
     true},
    {EffectKind::kSectionShear, "section_shear", "N", "support, side", false, false, false, true},
    // A finite-element deck's girder on the axis y, and bearing at (support, y).
    {EffectKind::kGirderMoment, "girder_moment", "N m", "x, y", true, true, false, false},
    {EffectKind::kBearingReaction, "bearing_reaction", "N", "support, y", false, true, false, true},
};

inline const EffectKindInfo& Info(EffectKind kind) {
  for (const auto& i : kEffectKinds) {
    if (i.kind == kind) return i;
  }
  return kEffectKinds[0];
}

inline std::optional<EffectKind> ParseEffectKind(std::string_view name) {
  for (const auto& i : kEffectKinds) {
    if (name == i.name) return i.kind;
  }
  return std::nullopt;
}

// Which side of a support a section shear is taken on.
enum class ShearSide { kAuto, kLeft, kRight };
inline constexpr std::pair<ShearSide, const char*> kShearSides[] = {
    {ShearSide::kAuto, "auto"}, {ShearSide::kLeft, "left"}, {ShearSide::kRight, "right"}};

inline const char* ShearSideName(ShearSide side) {
  for (const auto& [s, name] : kShearSides) {
    if (s == side) return name;
  }
  return "?";
}

inline std::optional<ShearSide> ParseShearSide(std::string_view name) {
  for (const auto& [s, n] : kShearSides) {
    if (name == n) return s;
  }
  return std::nullopt;
}

}  // namespace bridgemc
