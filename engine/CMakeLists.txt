# The simulation engine: deck modes, vehicles, road, the coupled crossing and its reference.
#
# Targets (the layers: engine, storage, study; nothing imports upward):
#   bridgemc::engine            the library; its public face is include/bridgemc/*.hpp, the only
#                               headers a user of it (storage, study, a program outside) can see;
#   bridgemc::engine_api        the public face alone, header-only (storage needs the effect kinds
#                               and ConfigError, not the engine's code);
#   bridgemc::engine_internals  the engine's own folders on the include path too: for the tests of
#                               its parts (tests/), nothing else.
add_library(bridgemc_engine STATIC
  config/accuracy.cpp
  config/case_config.cpp
  config/input_file.cpp
  config/json_reader.cpp
  config/solver_config.cpp
  config/validation.cpp
  coupling/batch_workspace.cpp
  coupling/case_runner.cpp
  coupling/crossing.cpp
  coupling/crossing_batch.cpp
  coupling/crossing_tables.cpp
  coupling/static_table.cpp
  deck/beam_basis.cpp
  deck/deck_config.cpp
  deck/deck_modes.cpp
  deck/fe/fe_deck.cpp
  deck/fe/fe_effects.cpp
  deck/fe/fe_tracks.cpp
  deck/fe/girder_beam.cpp
  deck/fe/membrane_q4.cpp
  deck/fe/mitc4.cpp
  deck/fe/plate_mesh.cpp
  deck/fixed_blocking.cpp
  deck/line_mesh.cpp
  deck/residual_coupling.cpp
  deck/ritz_plate.cpp
  deck/static_basis.cpp
  deck/transverse_basis.cpp
  effects/effect_functionals.cpp
  effects/effects.cpp
  effects/run_summary.cpp
  road/measured_profile.cpp
  road/road_batch.cpp
  road/road_config.cpp
  road/road_phases.cpp
  road/road_profile.cpp
  road/road_sample.cpp
  vehicle/traffic.cpp
  vehicle/vehicle_config.cpp
  vehicle/vehicle_model.cpp
)
add_library(bridgemc::engine ALIAS bridgemc_engine)
set_target_properties(bridgemc_engine PROPERTIES EXPORT_NAME engine)
# The public face (include/bridgemc) is all that the other layers and programs outside see; the
# engine's own folders (deck/, road/, coupling/, ...) are on its private include path only.
add_library(bridgemc_engine_api INTERFACE)
add_library(bridgemc::engine_api ALIAS bridgemc_engine_api)
set_target_properties(bridgemc_engine_api PROPERTIES EXPORT_NAME engine_api)
target_include_directories(bridgemc_engine_api
                           INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bridgemc_engine_api INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json)
# Eigen aligns the public face's matrices to what the instruction set needs (16 bytes for SSE,
# 32 for AVX), and code built for two of them frees each other's memory wrongly: a program that
# links the engine compiles for the engine's instruction set (the package is for this machine's
# CPU, as the build is; measured: without this the test "engine package" aborts in free()).
if(BRIDGEMC_NATIVE)
  target_compile_options(bridgemc_engine_api INTERFACE -march=native -mno-avx512f)
endif()
target_include_directories(bridgemc_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bridgemc_engine PUBLIC bridgemc_engine_api)
add_library(bridgemc_engine_internals INTERFACE)
add_library(bridgemc::engine_internals ALIAS bridgemc_engine_internals)
target_include_directories(bridgemc_engine_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bridgemc_engine_internals INTERFACE bridgemc_engine)
target_include_directories(bridgemc_engine SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
target_link_libraries(bridgemc_engine PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::FFTW3 $<BUILD_INTERFACE:Spectra::Spectra>)

# The vehicle library, built in: one raw string per examples/vehicles/*.json (re-read whenever a
# file there changes or is added).
file(GLOB BRIDGEMC_VEHICLE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/vehicles/*.json)
list(SORT BRIDGEMC_VEHICLE_FILES)
# A file's content is read at configure time: an edit must re-run it (the glob alone notices only
# files added or removed).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BRIDGEMC_VEHICLE_FILES})
set(BRIDGEMC_VEHICLE_ENTRIES "")
foreach(f ${BRIDGEMC_VEHICLE_FILES})
  get_filename_component(name ${f} NAME_WE)
  file(READ ${f} text)
  string(APPEND BRIDGEMC_VEHICLE_ENTRIES "    {\"${name}\", R\"bridgemc_json(${text})bridgemc_json\"},\n")
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/vehicle/vehicle_library.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/vehicle_library.cpp @ONLY)
target_sources(bridgemc_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/vehicle_library.cpp)

# Installed: the library, its public face and a CMake package, so that a program outside this
# repository can run crossings (find_package(bridgemc) and link bridgemc::engine; the test
# "engine package" builds tests/engine_package against an installed copy).
install(TARGETS bridgemc_engine bridgemc_engine_api EXPORT bridgemcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/bridgemc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT bridgemcTargets NAMESPACE bridgemc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bridgemc)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/bridgemcConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/bridgemcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bridgemc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bridgemcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bridgemcConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bridgemcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bridgemc)
