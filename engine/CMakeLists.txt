# The simulation engine: deck modes, vehicles, road, the coupled crossing and its reference.
add_library(bridgemc_engine STATIC
  beam_basis.cpp
  case_config.cpp
  crossing.cpp
  crossing_batch.cpp
  deck_config.cpp
  deck_modes.cpp
  effects.cpp
  fixed_blocking.cpp
  input_file.cpp
  json_reader.cpp
  road_config.cpp
  measured_profile.cpp
  residual_coupling.cpp
  road_phases.cpp
  road_sample.cpp
  case_runner.cpp
  road_batch.cpp
  road_profile.cpp
  run_summary.cpp
  solver_config.cpp
  static_basis.cpp
  transverse_basis.cpp
  validation.cpp
  vehicle_config.cpp
  traffic.cpp
  vehicle_model.cpp
)
target_include_directories(bridgemc_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bridgemc_engine SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
target_link_libraries(bridgemc_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::FFTW3)

# The vehicle library, built in: one raw string per examples/vehicles/*.json (re-read whenever a
# file there changes or is added).
file(GLOB BRIDGEMC_VEHICLE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/vehicles/*.json)
list(SORT BRIDGEMC_VEHICLE_FILES)
set(BRIDGEMC_VEHICLE_ENTRIES "")
foreach(f ${BRIDGEMC_VEHICLE_FILES})
  get_filename_component(name ${f} NAME_WE)
  file(READ ${f} text)
  string(APPEND BRIDGEMC_VEHICLE_ENTRIES "    {\"${name}\", R\"bridgemc_json(${text})bridgemc_json\"},\n")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/vehicle_library.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/vehicle_library.cpp @ONLY)
target_sources(bridgemc_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/vehicle_library.cpp)
