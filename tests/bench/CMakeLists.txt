# fight-bench: benchmarks with side-by-side peers (see README "Benchmarks").
pkg_check_modules(BENCH_CGLM REQUIRED IMPORTED_TARGET cglm)
pkg_check_modules(BENCH_ASSIMP REQUIRED IMPORTED_TARGET assimp)
add_executable(fight-bench bench_main.c bench.c bench_slerp.c bench_skin.c bench_bvh.c bench_server.c
               bench_render.c bench_combat.c bench_flood.c bench_codec.c
               ${CMAKE_SOURCE_DIR}/tests/unit/proto_samples.c
               ${CMAKE_SOURCE_DIR}/tests/integration/harness.c
               ${CMAKE_SOURCE_DIR}/tests/integration/flood.c
               ${CMAKE_SOURCE_DIR}/tests/integration/match_util.c)
target_link_libraries(fight-bench PRIVATE fight_common fight_client fight_quat_batch PkgConfig::BENCH_CGLM
                      PkgConfig::BENCH_ASSIMP m)
# The server and flood groups start the real fightd with the integration tests'
# harness; flood attacks it with their hostile hosts (flood.c).
target_include_directories(fight-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/integration
                           ${CMAKE_SOURCE_DIR}/tests/unit)
set(BENCH_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${BENCH_TMP})
target_compile_definitions(fight-bench PRIVATE FIGHT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                           FIGHT_TEST_TMP="${BENCH_TMP}" FIGHT_CMU_BVH_DIR="${FIGHT_CMU_BVH_DIR}"
                           FIGHT_DATA_DIR="${FIGHT_DATA_DIR}")
add_dependencies(fight-bench fightd fightd-bench)
# The render group launches the game client (client/app/cl_bench.c).
if(TARGET fight)
    add_dependencies(fight-bench fight)
endif()
# A smoke run keeps the benchmarks from rotting; it measures nothing.
add_test(NAME bench_smoke COMMAND fight-bench --quick)
# The render group's llvmpipe on one thread, as the render tests (tests/).
set_tests_properties(bench_smoke PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1")
# docs/programs.md holds fight-bench's --help too (tests/unit/test_programs_doc.c).
if(TARGET test_programs_doc)
    add_dependencies(test_programs_doc fight-bench)
endif()
