# Registers every Catch2 (v2) test case of TEST_EXECUTABLE with ctest, one ctest test per case,
# with its tags as ctest labels. Debian's Catch2 v2 discovery has no labels, and the README's
# test groups (unit, physics, study, cli, long) are labels. Run after each build of the tests.
#
# Inputs: TEST_EXECUTABLE, CTEST_FILE (the script to write), TEST_BUDGETS (the tags to map, each
# with its budget: "unit=30,physics=120,..."). A test's budget is the largest of its labels', set
# as its ctest TIMEOUT: a test that outgrows what its label promises fails, named, instead of
# slowing the suite unseen. A test with none of the tags is refused here: every test says what
# it is and what it costs. Test names must not contain ';' (a CMake list separator).

function(list_names spec out)
  execute_process(COMMAND "${TEST_EXECUTABLE}" ${spec} --list-test-names-only
                  OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(rc LESS 0)
    message(FATAL_ERROR "cannot list the tests of ${TEST_EXECUTABLE}: ${text}")
  endif()
  if(text MATCHES ";")
    message(FATAL_ERROR "a test name in ${TEST_EXECUTABLE} contains ';', which ctest cannot register")
  endif()
  string(REPLACE "\n" ";" lines "${text}")
  set(names "")
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    if(NOT line STREQUAL "")
      list(APPEND names "${line}")
    endif()
  endforeach()
  set(${out} "${names}" PARENT_SCOPE)
endfunction()

list_names("" all)
string(REPLACE "," ";" budgets "${TEST_BUDGETS}")
foreach(entry IN LISTS budgets)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 label)
  list(GET pair 1 seconds)
  list_names("[${label}]" tagged)
  foreach(name IN LISTS tagged)
    string(MD5 key "${name}")
    list(APPEND labels_${key} ${label})
    if(NOT DEFINED budget_${key} OR seconds GREATER budget_${key})
      set(budget_${key} ${seconds})
    endif()
  endforeach()
endforeach()

set(script "")
foreach(name IN LISTS all)
  set(spec "${name}")
  foreach(char , [ ])
    string(REPLACE "${char}" "\\${char}" spec "${spec}")
  endforeach()
  string(MD5 key "${name}")
  set(test_labels "${labels_${key}}")
  if(NOT DEFINED budget_${key})
    message(FATAL_ERROR "the test \"${name}\" has none of the labels ${TEST_BUDGETS}: tag it")
  endif()
  # --warn NoTests: a spec that matches no test case fails instead of passing quietly.
  string(APPEND script "add_test([==[${name}]==] [==[${TEST_EXECUTABLE}]==] [==[${spec}]==] --warn NoTests)\n")
  # Exit code 77 (testutil::Skip): the test cannot run here (a mount namespace it needs, say),
  # and ctest reports it skipped, not passed.
  string(APPEND script "set_tests_properties([==[${name}]==] PROPERTIES TIMEOUT ${budget_${key}} LABELS [==[${test_labels}]==] SKIP_RETURN_CODE 77)\n")
endforeach()
file(WRITE "${CTEST_FILE}" "${script}")
