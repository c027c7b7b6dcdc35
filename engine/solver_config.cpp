#include "solver_config.hpp"

#include <cmath>
#include "validation.hpp"

namespace bridgemc {

std::string CouplingName(Coupling c) { return c == Coupling::kDirect ? "direct" : "iterative"; }
std::string ContactModelName(ContactModel m) {
  return m == ContactModel::kLinear ? "linear" : "unilateral";
}

bool ContactConfig::IsValid(std::string* error) const {
  if (!std::isfinite(patch_length) || patch_length < 0)
    return Fail(error, "contact.patch_length: must be >= 0");
  return true;
}

bool SolverConfig::IsValid(std::string* error) const {
  if (!std::isfinite(dt) || dt <= 0) return Fail(error, "solver.dt: must be > 0");
  if (dt > 0.05) return Fail(error, "solver.dt: must be <= 0.05 s to follow a vehicle crossing");
  if (!std::isfinite(newmark_gamma) || newmark_gamma < 0.5)
    return Fail(error, "solver.newmark_gamma: must be >= 0.5");
  if (!std::isfinite(newmark_beta) ||
      newmark_beta < 0.25 * (newmark_gamma + 0.5) * (newmark_gamma + 0.5) - 1e-12)
    return Fail(error,
                "solver.newmark_beta: must be >= (gamma + 1/2)^2 / 4 (unconditional stability)");
  if (!std::isfinite(tolerance) || tolerance <= 0)
    return Fail(error, "solver.tolerance: must be > 0");
  if (max_iterations < 1) return Fail(error, "solver.max_iterations: must be >= 1");
  if (!std::isfinite(tail) || tail < 0) return Fail(error, "solver.tail: must be >= 0");
  if (!std::isfinite(approach) || approach < 0) return Fail(error, "solver.approach: must be >= 0");
  if (!std::isfinite(static_step) || static_step <= 0)
    return Fail(error, "solver.static_step: must be > 0");
  return true;
}

}  // namespace bridgemc
