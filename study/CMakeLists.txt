# The command-line program.
add_executable(bridgemc
  cli/main.cpp
  cli/cli_common.cpp
  cli/cmd_modes.cpp
  cli/cmd_simulate.cpp
  cli/cmd_bench.cpp
  cli/run_overrides.cpp
  cli/history_recorder.cpp
)
target_link_libraries(bridgemc PRIVATE bridgemc_engine Boost::program_options OpenMP::OpenMP_CXX)
# The program lands at build/bridgemc, where the README and the tests look for it.
set_target_properties(bridgemc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
