# common/sim/: the combat simulation, its own target like Quake III's bg_ code,
# compiled into both server and client. libc (and fight_base) only: no cJSON,
# no allocation, no clock, no randomness but seeded, no libm transcendental, no
# CPU-dispatched code (tests/CMakeLists.txt checks the library's symbols).
#
# Its float rules travel with it: PUBLIC, so every file that links fight_sim
# (and can include its headers, whose inline arithmetic is compiled in the
# includer) is built without contraction or fast-math. sim_fp.h makes the
# fast-math macros an #error; cmake/sim_check.cmake catches contraction, which
# no macro reveals.
add_library(fight_sim STATIC
    attack_stats.c
    botmatch.c
    fmath.c
    hash.c
    hit.c
    mat4.c
    match.c
    pose.c
    quat.c
    replay.c
    rig.c
    script.c
    skel.c
    swing.c)
target_include_directories(fight_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# libm for its exact operations only (fmodf, sqrtf): tests/sim_check/symbols.cmake
# holds the list.
target_link_libraries(fight_sim PUBLIC fight_base m)
target_compile_options(fight_sim PUBLIC -ffp-contract=off -fno-fast-math)
