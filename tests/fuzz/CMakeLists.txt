# libFuzzer harnesses (FIGHT_FUZZ=ON, clang). Each one is also a ctest that runs
# it for FIGHT_FUZZ_SECONDS on a fresh corpus: its seed folders copied in, and
# its SEEDER program (if any) run first to write more seeds. A short run in CI;
# the longer run is in docs/testing.md ("Fuzzing").
set(FIGHT_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz harness runs under ctest")

# fight_fuzz(NAME SOURCE [SEEDS dir...] [LIBS lib...] [SEEDER target])
function(fight_fuzz name source)
    cmake_parse_arguments(F "" "SEEDER" "SEEDS;LIBS" ${ARGN})
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE fight_common ${F_LIBS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
    set(seeder "")
    if(F_SEEDER)
        set(seeder $<TARGET_FILE:${F_SEEDER}>)
    endif()
    add_test(NAME ${name}
        COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DCORPUS=${corpus}
                "-DSEEDS=${F_SEEDS}" -DSEEDER=${seeder} -DSECONDS=${FIGHT_FUZZ_SECONDS}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.cmake)
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

# The attack and rig JSON readers.
fight_fuzz(fuzz_attack fuzz_attack.c SEEDS ${FIGHT_DATA_DIR}/attacks ${FIGHT_DATA_DIR}/rig
           ${CMAKE_CURRENT_SOURCE_DIR}/seeds/attack)

# The wire codec: seeded with one encoding of every message.
add_executable(fuzz_proto_seeds fuzz_proto_seeds.c ../unit/proto_samples.c)
target_include_directories(fuzz_proto_seeds PRIVATE ../unit)
target_link_libraries(fuzz_proto_seeds PRIVATE fight_common)
fight_fuzz(fuzz_proto fuzz_proto.c SEEDER fuzz_proto_seeds)

# The BVH reader (and the number reader under it).
fight_fuzz(fuzz_bvh fuzz_bvh.c SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/../data/bvh
           ${CMAKE_CURRENT_SOURCE_DIR}/seeds/bvh)

# The bot script compiler, seeded with the stock scripts; what compiles is run.
fight_fuzz(fuzz_script fuzz_script.c SEEDS ${FIGHT_DATA_DIR}/bots)

# The replay decoder: seeded with recorded stock bot matches.
add_executable(fuzz_replay_seeds fuzz_replay_seeds.c)
target_link_libraries(fuzz_replay_seeds PRIVATE fight_common)
target_compile_definitions(fuzz_replay_seeds PRIVATE FIGHT_DATA_DIR="${FIGHT_DATA_DIR}")
fight_fuzz(fuzz_replay fuzz_replay.c SEEDER fuzz_replay_seeds)

# Snapshots: match_deserialize on any bytes, what it accepts stepped on.
add_executable(fuzz_state_seeds fuzz_state_seeds.c)
target_link_libraries(fuzz_state_seeds PRIVATE fight_common)
fight_fuzz(fuzz_state fuzz_state.c SEEDER fuzz_state_seeds)
foreach(t fuzz_state_seeds fuzz_state)
    target_compile_definitions(${t} PRIVATE FIGHT_DATA_DIR="${FIGHT_DATA_DIR}")
endforeach()
