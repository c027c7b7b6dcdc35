# Writes bridgemc's man page (MAN) from the program's own help with help2man (Debian's
# help2man): the top-level --help and --version, and a section per command and study
# subcommand with that command's --help, so the page is this build's options and cannot drift.
# Run by the manpage target: cmake -D BRIDGEMC=... -D HELP2MAN=... -D MAN=... -P ManPage.cmake
set(include "${MAN}.h2m")
set(text "[DESCRIPTION]\nbridgemc computes the dynamic amplification (DAF) of every load effect of a bridge deck\nunder trucks on rough roads, one crossing or Monte Carlo studies stored in SQLite. The\nREADME and docs/ of its source are the manual.\n\n[COMMANDS]\n")
foreach(command modes vehicles simulate converge bench "study run" "study resume" "study status"
        "study report" "study verify" "study replay")
  separate_arguments(args UNIX_COMMAND "${command} --help")
  execute_process(COMMAND ${BRIDGEMC} ${args} OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "bridgemc ${command} --help exited ${rc}")
  endif()
  # Roff: a literal backslash doubled, a line starting with a dot or quote escaped.
  string(REPLACE "\\" "\\\\" help "${help}")
  string(REGEX REPLACE "\n([.'])" "\n\\\\&\\1" help "${help}")
  string(APPEND text ".SS \"bridgemc ${command}\"\n.nf\n${help}.fi\n")
endforeach()
string(APPEND text "\n[EXIT STATUS]\n0 done, 1 a run failed or a check did not hold, 2 bad input (the field and the value\nare named; nothing is written), 3 a file cannot be read, written or trusted, 4 the study is\nbeing run by another process, 130 interrupted by SIGINT or SIGTERM.\n")
file(WRITE "${include}" "${text}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr
                        --name "dynamic amplification of bridge decks under trucks on rough roads"
                        --include "${include}" --output "${MAN}" ${BRIDGEMC}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man exited ${rc}")
endif()
