// The vehicle library: examples/vehicles/*.json, built into the program (vehicle_library.cpp is
// generated from those files when CMake configures: engine/CMakeLists.txt), so that a case names
// a vehicle ("vehicle": "hs20_44") wherever it runs. Each file cites its source; the README's
// vehicle table lists them.
#pragma once

#include <string>
#include <vector>

namespace bridgemc {

// The JSON text of the library vehicle `name` (the file's name without .json), or nullptr.
const char* LibraryVehicleJson(const std::string& name);
// The names, sorted, for messages and `bridgemc vehicles`.
std::vector<std::string> LibraryVehicles();
// The same, comma-separated.
std::string LibraryVehicleNames();

}  // namespace bridgemc
