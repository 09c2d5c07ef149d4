# tests/fuzz/: libFuzzer harnesses (FIGHT_FUZZ=ON, clang). Each harness is one
# fight_fuzz() line; ctest runs it for FIGHT_FUZZ_SECONDS on its corpus:
#   corpus/NAME in the build folder (grows as it runs; a SEEDER program can fill
#   it first) and seeds/NAME in the source tree when that folder exists.
# A longer run by hand: build-asan/bin/NAME -max_total_time=3600 \
#   build-asan/tests/fuzz/corpus/NAME
set(FIGHT_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz harness runs under ctest")

# fight_fuzz(NAME SOURCES... [LIBS libs...] [SEEDER target])
function(fight_fuzz name)
    cmake_parse_arguments(F "" "SEEDER" "LIBS" ${ARGN})
    add_executable(${name} ${F_UNPARSED_ARGUMENTS})
    target_link_libraries(${name} PRIVATE fight_common ${F_LIBS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${corpus})
    set(dirs ${corpus})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
        list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    endif()
    add_test(NAME ${name} COMMAND ${name} -max_total_time=${FIGHT_FUZZ_SECONDS} -timeout=10
                                  -print_final_stats=1 ${dirs})
    if(F_SEEDER)
        add_test(NAME ${name}_seed COMMAND ${F_SEEDER} ${corpus})
        set_tests_properties(${name}_seed PROPERTIES FIXTURES_SETUP ${name}_corpus)
        set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${name}_corpus)
    endif()
endfunction()

# The wire codec: seeded with one encoding of every message.
add_executable(fuzz_proto_seeds fuzz_proto_seeds.c ../unit/proto_samples.c)
target_include_directories(fuzz_proto_seeds PRIVATE ../unit)
target_link_libraries(fuzz_proto_seeds PRIVATE fight_common)
fight_fuzz(fuzz_proto fuzz_proto.c SEEDER fuzz_proto_seeds)
