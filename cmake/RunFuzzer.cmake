# Runs one libFuzzer target for a while on its seed corpus; fails if the fuzzer finds a crash, a
# leak, a sanitizer report or a timeout. Inputs: FUZZER, WORK (a corpus folder of its own, where
# new inputs go), SEEDS (the committed seed corpus, read only). BRIDGEMC_LONG=1 runs 600 s instead
# of BRIDGEMC_FUZZ_SECONDS (default 20).
set(seconds 20)
if(DEFINED ENV{BRIDGEMC_FUZZ_SECONDS})
  set(seconds $ENV{BRIDGEMC_FUZZ_SECONDS})
endif()
if("$ENV{BRIDGEMC_LONG}" STREQUAL "1")
  set(seconds 600)
endif()
file(MAKE_DIRECTORY "${WORK}")
execute_process(
  COMMAND "${FUZZER}" "${WORK}" "${SEEDS}" -max_total_time=${seconds} -timeout=20
          -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1
  WORKING_DIRECTORY "${WORK}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FUZZER} found a failure (exit ${rc}); the input is in ${WORK}")
endif()
