# Fuzz targets (libFuzzer, with AddressSanitizer and UndefinedBehaviorSanitizer): the case reader,
# the study reader, the study file opener and the wire format between MPI ranks. Built by a Clang build with -DBRIDGEMC_FUZZ=ON
# (cmake/test.sh makes one in build-fuzz); each ctest test labelled "fuzz" runs one target on the
# seed corpus in tests/fuzz/corpus for BRIDGEMC_FUZZ_SECONDS (20 s, or 600 s with BRIDGEMC_LONG=1).
foreach(target case_reader study_reader study_file wire)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE bridgemc_study)
  target_compile_definitions(fuzz_${target} PRIVATE
    BRIDGEMC_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus/case")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

set(corpus_of_case_reader case)
set(corpus_of_study_reader study)
set(corpus_of_study_file study_file)
set(corpus_of_wire wire)
foreach(target case_reader study_reader study_file wire)
  set(work "${CMAKE_CURRENT_BINARY_DIR}/corpus_${target}")
  add_test(NAME "fuzz ${target}"
           COMMAND ${CMAKE_COMMAND} -D FUZZER=$<TARGET_FILE:fuzz_${target}> -D WORK=${work}
                   -D SEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus_of_${target}}
                   -P ${PROJECT_SOURCE_DIR}/cmake/RunFuzzer.cmake)
  set_tests_properties("fuzz ${target}" PROPERTIES LABELS fuzz TIMEOUT 900)
endforeach()
