#include "bridgemc/solver_config.hpp"

#include <cmath>

#include "bridgemc/config_error.hpp"
#include "bridgemc/enum_names.hpp"
#include "bridgemc/json_reader.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"

namespace bridgemc {

namespace {
constexpr EnumName<Coupling> kCouplings[] = {{Coupling::kDirect, "direct"},
                                             {Coupling::kIterative, "iterative"}};
constexpr EnumName<ContactModel> kContactModels[] = {{ContactModel::kLinear, "linear"},
                                                     {ContactModel::kUnilateral, "unilateral"}};
}  // namespace

std::string CouplingName(Coupling c) { return NameIn(kCouplings, c); }
Coupling CouplingFromName(const std::string& name, const std::string& field) {
  return ParseIn(kCouplings, name, field);
}
std::string ContactModelName(ContactModel m) { return NameIn(kContactModels, m); }
ContactModel ContactModelFromName(const std::string& name, const std::string& field) {
  return ParseIn(kContactModels, name, field);
}

bool ContactConfig::IsValid(std::string* error) const {
  if (!std::isfinite(patch_length) || patch_length < 0)
    return Fail(error, "contact.patch_length: must be >= 0");
  if (!AtMost(error, "contact.patch_length", patch_length, limits::kMaxPatch, "m",
              "a truck tyre's patch is 0.1-0.3 m long"))
    return false;
  return true;
}

bool SolverConfig::IsValid(std::string* error) const {
  namespace lim = limits;
  if (!std::isfinite(dt) || dt < 0) return Fail(error, "solver.dt: must be > 0");
  if (dt > lim::kMaxDt)
    return Fail(error, "solver.dt: must be <= 0.05 s to follow a vehicle crossing");
  if (dt != 0 && !AtLeast(error, "solver.dt", dt, lim::kMinDt, "s")) return false;
  if (!std::isfinite(newmark_gamma) || newmark_gamma < 0.5)
    return Fail(error, "solver.newmark_gamma: must be >= 0.5");
  if (!AtMost(error, "solver.newmark_gamma", newmark_gamma, 1.0)) return false;
  if (!std::isfinite(newmark_beta) ||
      newmark_beta < 0.25 * (newmark_gamma + 0.5) * (newmark_gamma + 0.5) - 1e-12)
    return Fail(error,
                "solver.newmark_beta: must be >= (gamma + 1/2)^2 / 4 (unconditional stability)");
  if (!AtMost(error, "solver.newmark_beta", newmark_beta, 1.0)) return false;
  if (!std::isfinite(tolerance) || tolerance <= 0)
    return Fail(error, "solver.tolerance: must be > 0");
  if (!AtLeast(error, "solver.tolerance", tolerance, lim::kMinTolerance, "",
               "below the rounding of a double") ||
      !AtMost(error, "solver.tolerance", tolerance, lim::kMaxTolerance))
    return false;
  if (max_iterations < 1) return Fail(error, "solver.max_iterations: must be >= 1");
  if (!AtMost(error, "solver.max_iterations", max_iterations, lim::kMaxIterations)) return false;
  if (!std::isfinite(tail) || tail < 0) return Fail(error, "solver.tail: must be >= 0");
  if (!AtMost(error, "solver.tail", tail, lim::kMaxTail, "s")) return false;
  if (!std::isfinite(approach) || approach < 0) return Fail(error, "solver.approach: must be >= 0");
  if (!AtMost(error, "solver.approach", approach, lim::kMaxApproach, "m")) return false;
  if (!(run_up.decay >= 1e-9 && run_up.decay <= 0.5))
    return Fail(error,
                "solver.run_up.decay: must be in [1e-9, 0.5] (the start transient's "
                "fraction left when the vehicle reaches the deck)");
  if (!std::isfinite(static_step) || static_step <= 0)
    return Fail(error, "solver.static_step: must be > 0");
  if (!AtLeast(error, "solver.static_step", static_step, lim::kMinStaticStep, "m") ||
      !AtMost(error, "solver.static_step", static_step, lim::kMaxStaticStep, "m"))
    return false;
  return true;
}

// Reading (every error a ConfigError naming the field).

ContactConfig ReadContactConfig(ObjectReader r) {
  ContactConfig c;
  std::string model = "linear";
  r.Optional("model", &model);
  c.model = ContactModelFromName(model, r.Path("model"));
  r.Optional("patch_length", &c.patch_length);
  r.Finish();
  return c;
}

SolverConfig ReadSolverConfig(ObjectReader r) {
  SolverConfig s;
  r.Optional("dt", &s.dt);
  if (r.Has("dt") && !(s.dt > 0)) throw ConfigError(r.Path("dt"), "must be > 0");
  r.Optional("newmark_gamma", &s.newmark_gamma);
  r.Optional("newmark_beta", &s.newmark_beta);
  std::string coupling = "direct";
  r.Optional("coupling", &coupling);
  s.coupling = CouplingFromName(coupling, r.Path("coupling"));
  r.Optional("tolerance", &s.tolerance);
  r.Optional("max_iterations", &s.max_iterations);
  r.Optional("tail", &s.tail);
  if (r.Has("approach")) {
    const Json& a = r.Raw("approach");
    if (a.is_string()) {
      if (a.get<std::string>() != "auto")
        throw ConfigError(r.Path("approach"), "must be a length in m or \"auto\"");
      s.approach_auto = true;
    } else {
      s.approach = r.Number("approach");
      s.approach_auto = false;
    }
  }
  if (r.Has("run_up")) {
    if (!s.approach_auto)
      throw ConfigError(r.Path("run_up"),
                        "sets the rule of an \"auto\" approach, and solver.approach is a length");
    ObjectReader u = r.Object("run_up");
    u.Optional("decay", &s.run_up.decay);
    std::string modes = "excited";
    u.Optional("modes", &modes);
    if (modes != "excited" && modes != "all")
      throw ConfigError(u.Path("modes"), "must be \"excited\" or \"all\", got \"" + modes + "\"");
    s.run_up.excited_only = modes == "excited";
    u.Finish();
  }
  r.Optional("static_step", &s.static_step);
  r.Optional("static_correction", &s.static_correction);
  r.Finish();
  return s;
}

}  // namespace bridgemc
