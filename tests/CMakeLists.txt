# The test suite: Catch2 (Debian's v2, header only), one ctest test per test case.
# Labels: "unit" (fast checks of one part), "physics" (model against an independent result),
# "cli" (the program as a user runs it), "long" (long checks; CI runs them in a short form unless
# BRIDGEMC_LONG=1 is set, which the README explains).
find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(bridgemc_tests
  test_main.cpp
  test_beam_basis.cpp
  test_deck_levy.cpp
  test_deck_paper.cpp
  test_config.cpp
  test_cli.cpp
  test_vehicle.cpp
  test_road.cpp
  test_moving_loads.cpp
  test_paper_case.cpp
  test_alloc.cpp
  test_coupling_reference.cpp
)
target_link_libraries(bridgemc_tests PRIVATE bridgemc_engine Catch2::Catch2)
target_compile_definitions(bridgemc_tests PRIVATE
  BRIDGEMC_EXE="$<TARGET_FILE:bridgemc>"
  BRIDGEMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bridgemc_tests bridgemc)

# Tags in brackets become ctest labels: [unit], [physics], [cli], [long].
catch_discover_tests(bridgemc_tests ADD_TAGS_AS_LABELS PROPERTIES TIMEOUT 300)
