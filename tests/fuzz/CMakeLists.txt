# libFuzzer harnesses (FIGHT_FUZZ=ON, clang). Each one is also a ctest that runs
# it for FIGHT_FUZZ_SECONDS on its seed corpus: a short run in CI. The longer
# run is documented in the README ("Fuzzing").
set(FIGHT_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz harness runs under ctest")

# fight_fuzz(NAME SOURCE SEED_DIR... [LIBS ...]): builds NAME from SOURCE and
# registers a ctest that fuzzes it with the seeds copied into a fresh corpus.
function(fight_fuzz name source)
    cmake_parse_arguments(F "" "" "SEEDS;LIBS" ${ARGN})
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE fight_common ${F_LIBS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
    add_test(NAME ${name}
        COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DCORPUS=${corpus}
                "-DSEEDS=${F_SEEDS}" -DSECONDS=${FIGHT_FUZZ_SECONDS}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

fight_fuzz(fuzz_attack fuzz_attack.c SEEDS ${FIGHT_DATA_DIR}/attacks ${FIGHT_DATA_DIR}/rig
           ${CMAKE_CURRENT_SOURCE_DIR}/seeds/attack)
fight_fuzz(fuzz_bvh fuzz_bvh.c SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/../data/bvh
           ${CMAKE_CURRENT_SOURCE_DIR}/seeds/bvh)
