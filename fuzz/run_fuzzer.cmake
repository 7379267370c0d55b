# One bounded libFuzzer run (the fuzz_<target> tests of fuzz/CMakeLists.txt):
#   cmake -DFUZZER=bin -DWORK=dir -DINPUTS="a|b" [-DDICT=file] -P run_fuzzer.cmake
# WORK is emptied, every input file (dot files aside) of the INPUTS folders copied into
# WORK/corpus, and the fuzzer run on it for $OTAFORM_FUZZ_SECONDS (default 20) seconds with seed
# $OTAFORM_FUZZ_SEED (default 1). New coverage stays in WORK/corpus; a crash, sanitizer report,
# leak, timeout (> 25 s for one input) or memory blow-up (> 2 GiB) is written to WORK/artifacts/
# and fails the run.
set(seconds 20)
if(DEFINED ENV{OTAFORM_FUZZ_SECONDS})
  set(seconds $ENV{OTAFORM_FUZZ_SECONDS})
endif()
set(seed 1)
if(DEFINED ENV{OTAFORM_FUZZ_SEED})
  set(seed $ENV{OTAFORM_FUZZ_SEED})
endif()

# Sanitizer reports with a symbolized stack, every report fatal.
if(NOT DEFINED ENV{UBSAN_OPTIONS})
  set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
string(REPLACE "|" ";" inputs "${INPUTS}")
set(copied 0)
foreach(dir ${inputs})
  file(GLOB files LIST_DIRECTORIES false ${dir}/*)
  get_filename_component(dir_name ${dir} NAME)
  foreach(file ${files})
    get_filename_component(name ${file} NAME)
    if(NOT name MATCHES "^\\.")
      file(COPY_FILE ${file} ${WORK}/corpus/${dir_name}_${name})
      math(EXPR copied "${copied} + 1")
    endif()
  endforeach()
endforeach()

set(args -max_total_time=${seconds} -seed=${seed} -rss_limit_mb=2048 -timeout=25
    -print_final_stats=1 -artifact_prefix=${WORK}/artifacts/)
if(DICT)
  list(APPEND args -dict=${DICT})
endif()
message(STATUS "${FUZZER}: ${seconds} s, seed ${seed}, ${copied} seed inputs")
execute_process(COMMAND ${FUZZER} ${args} ${WORK}/corpus RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  file(GLOB artifacts ${WORK}/artifacts/*)
  message(FATAL_ERROR "${FUZZER} found something (exit ${result}): ${artifacts}\n"
                      "Reproduce: ${FUZZER} <artifact>; keep it under fuzz/regressions/.")
endif()
