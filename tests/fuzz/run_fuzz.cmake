# Runs one libFuzzer harness for SECONDS on a fresh corpus seeded from SEEDS
# (a ;-separated list of folders) and, if SEEDER is set, by that program
# (given the corpus folder). Fails if the fuzzer finds a crash.
file(REMOVE_RECURSE ${CORPUS})
file(MAKE_DIRECTORY ${CORPUS})
foreach(dir ${SEEDS})
    file(GLOB seeds ${dir}/*)
    foreach(seed ${seeds})
        if(NOT IS_DIRECTORY ${seed})
            file(COPY ${seed} DESTINATION ${CORPUS})
        endif()
    endforeach()
endforeach()
if(SEEDER)
    execute_process(COMMAND ${SEEDER} ${CORPUS} RESULT_VARIABLE seeded)
    if(NOT seeded EQUAL 0)
        message(FATAL_ERROR "${SEEDER} could not write the seed corpus (exit ${seeded})")
    endif()
endif()
execute_process(
    COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 ${CORPUS}
    WORKING_DIRECTORY ${CORPUS}/..
    RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${FUZZER} failed (exit ${rc}); the crashing input is in ${CORPUS}/..")
endif()
