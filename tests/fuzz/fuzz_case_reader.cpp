// Fuzz target: the case reader. Any bytes go through the checked JSON parser, the strict reader,
// validation, the vehicle's assembly and the memory plan; the only acceptable failure is a
// ConfigError (a message naming a field). Anything else, a crash, a hang or a sanitizer report,
// is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bridgemc/case_config.hpp"
#include "bridgemc/case_runner.hpp"
#include "bridgemc/vehicle_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const bridgemc::CaseConfig c = bridgemc::ReadCaseConfig(bridgemc::ParseJsonText(text, "fuzz"));
    const bridgemc::VehicleModel v = bridgemc::BuildVehicle(c.vehicle);
    (void)bridgemc::PlannedMemoryBytes(c, 1, bridgemc::PlannedSteps(c, c.vehicle, c.run.speed_kmh));
    (void)v;
  } catch (const bridgemc::ConfigError&) {
  }
  return 0;
}
