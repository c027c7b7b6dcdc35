// How a crossing is integrated and how tyres meet the road.
#pragma once

#include <string>
#include "bridgemc/json_reader.hpp"

namespace bridgemc {

enum class Coupling { kDirect, kIterative };

// How long an "auto" run-up lasts (VehicleRunUpTime): until the start transient of the slowest
// mode it counts has decayed to `decay`, counting the modes the road's start excites
// (`excited_only`) or every mode. The default is bridgemc 0.10's; 0.9 and older ran with
// {0.01, every mode}, which a stored study of theirs is read with (study_config.cpp).
struct RunUpRule {
  double decay = 1e-3;
  bool excited_only = true;
};
enum class ContactModel { kLinear, kUnilateral };

struct ContactConfig {
  // kLinear: the paper's model, P_k may go negative (counted as lift-off). kUnilateral: P_k >= 0,
  // a wheel whose force would turn negative leaves the road until it lands again.
  ContactModel model = ContactModel::kLinear;
  // Tyre patch length (m) over which the road is averaged; 0 is the paper's point contact.
  double patch_length = 0.0;

  bool IsValid(std::string* error) const;
};

struct SolverConfig {
  // Time step (s); 0: chosen from the case's DAF tolerance (accuracy.hpp).
  double dt = 0.0;
  // Newmark parameters; the defaults are the average acceleration rule (unconditionally stable).
  double newmark_gamma = 0.5;
  double newmark_beta = 0.25;
  // kDirect: the coupled step solved at once through the contact forces. kIterative: the paper's
  // scheme, vehicle and deck in turn until the contact forces converge.
  Coupling coupling = Coupling::kDirect;
  // Iterative coupling: converged when max |dP| <= tolerance * (largest static wheel load).
  double tolerance = 1.0e-10;
  // Iterative coupling: iterations allowed per step; more is an error, not a silent result.
  int max_iterations = 50;
  // Free vibration simulated after the last axle leaves the deck (s).
  double tail = 0.0;
  // Road driven before the deck, on which the vehicle's motion develops (m); 0 is the paper's
  // start with the front axle at x = 0. With approach_auto (JSON "approach": "auto", the default
  // when the key is absent) it is the run-up: the speed times the time in which the vehicle's
  // slowest transient the road excites decays to 0.1 % (VehicleRunUpTime), so the truck reaches the
  // deck in its stationary response to the road.
  double approach = 0.0;
  bool approach_auto = true;
  // The run-up's rule (JSON "run_up": {"decay": 0.001, "modes": "excited" | "all"}), with
  // approach_auto only.
  RunUpRule run_up;
  // Spacing of the vehicle positions of the quasi-static reference (m).
  double static_step = 0.02;
  // Add the truncated modes' static flexibility to every output and under the wheels (the static
  // correction). Off, the run and its quasi-static reference see the kept modes alone: for
  // convergence studies and for checks against modal references.
  bool static_correction = true;

  bool IsValid(std::string* error) const;
};

// One table each: JSON and command-line name and back (ConfigError at `field` for a name not in
// it, enum_names.hpp).
std::string CouplingName(Coupling c);
Coupling CouplingFromName(const std::string& name, const std::string& field);
std::string ContactModelName(ContactModel m);
ContactModel ContactModelFromName(const std::string& name, const std::string& field);

// Read the contact and solver objects (ConfigError naming the field).
ContactConfig ReadContactConfig(ObjectReader r);
SolverConfig ReadSolverConfig(ObjectReader r);

}  // namespace bridgemc
