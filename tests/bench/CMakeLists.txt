# fight-bench: benchmarks with side-by-side peers (see README "Benchmarks").
pkg_check_modules(BENCH_CGLM REQUIRED IMPORTED_TARGET cglm)
pkg_check_modules(BENCH_ASSIMP REQUIRED IMPORTED_TARGET assimp)
add_executable(fight-bench bench_main.c bench.c bench_slerp.c bench_bvh.c)
target_link_libraries(fight-bench PRIVATE fight_common PkgConfig::BENCH_CGLM PkgConfig::BENCH_ASSIMP m)
target_compile_definitions(fight-bench PRIVATE FIGHT_CMU_BVH_DIR="${FIGHT_CMU_BVH_DIR}")
# A smoke run keeps the benchmarks from rotting; it measures nothing.
add_test(NAME bench_smoke COMMAND fight-bench --quick)
