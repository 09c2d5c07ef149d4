# tests/: unit tests (cmocka) for every module, CLI tests against the real
# programs, and libFuzzer harnesses (FIGHT_FUZZ=ON with clang).
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)

# fight_test(NAME SOURCES... [LIBS ...]): a cmocka test linked with common/.
function(fight_test name)
    cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
    add_executable(${name} ${T_UNPARSED_ARGUMENTS} unit/test_util.c)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
    target_link_libraries(${name} PRIVATE fight_common PkgConfig::CMOCKA ${T_LIBS})
    target_compile_definitions(${name} PRIVATE
        FIGHT_DATA_DIR="${FIGHT_DATA_DIR}"
        FIGHT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
        FIGHT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

fight_test(test_quat unit/test_quat.c LIBS fight_quat_batch PkgConfig::CGLM)
fight_test(test_mat4 unit/test_mat4.c LIBS PkgConfig::CGLM)
fight_test(test_skel unit/test_skel.c)
fight_test(test_rig unit/test_rig.c)
fight_test(test_pose unit/test_pose.c)
fight_test(test_attack unit/test_attack.c LIBS PkgConfig::CGLM)
fight_test(test_json unit/test_json.c)
fight_test(test_text unit/test_text.c)
fight_test(test_hit unit/test_hit.c)
fight_test(test_swing unit/test_swing.c)
fight_test(test_hash unit/test_hash.c)
fight_test(test_match unit/test_match.c)
fight_test(test_script unit/test_script.c)
fight_test(test_stock unit/test_stock.c)
fight_test(test_replay unit/test_replay.c)
fight_test(test_determinism unit/test_determinism.c)
fight_test(test_fmath unit/test_fmath.c)
fight_test(test_skin unit/test_skin.c LIBS PkgConfig::CGLM)
fight_test(test_armmesh unit/test_armmesh.c)
fight_test(test_anim_cli unit/test_anim_cli.c)
add_dependencies(test_anim_cli fight-anim)
fight_test(test_balance_cli unit/test_balance_cli.c)
add_dependencies(test_balance_cli fight-anim)
fight_test(test_golden_cli unit/test_golden_cli.c)
add_dependencies(test_golden_cli fight-anim sim-golden)
target_compile_definitions(test_golden_cli PRIVATE SIM_GOLDEN="$<TARGET_FILE:sim-golden>")
fight_test(test_readme_combat unit/test_readme_combat.c)
add_dependencies(test_readme_combat fight-anim)
# The golden hashes: every match of the checked-in list played again, in this
# build (gcc, or clang with the sanitizers) and compared to the bit.
add_test(NAME sim_golden COMMAND fight-anim golden ${CMAKE_CURRENT_SOURCE_DIR}/data/sim_golden.txt
                                 --data ${FIGHT_DATA_DIR})
# The same hashes from the simulation alone: fight-anim writes the matches'
# inputs (the fixture), sim-golden (fight_sim and common/io/golden.c with the
# libc-only fight_base, nothing else) plays them here, and tests/cross/run.sh builds sim-golden for aarch64
# (Debian's cross gcc, statically) and runs it under qemu-user: another CPU,
# another compiler back end, the same bits. The aarch64 build is the same in
# every build of ours, so only the normal build runs it.
add_executable(sim-golden cross/sim_golden.c ${PROJECT_SOURCE_DIR}/common/io/golden.c)
target_link_libraries(sim-golden PRIVATE fight_sim fight_sys)
set_target_properties(sim-golden PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set(FIGHT_GOLDEN_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/tmp/golden.fixture)
add_test(NAME sim_golden_fixture
         COMMAND fight-anim golden --fixture ${FIGHT_GOLDEN_FIXTURE} --data ${FIGHT_DATA_DIR})
set_tests_properties(sim_golden_fixture PROPERTIES FIXTURES_SETUP golden_fixture)
add_test(NAME sim_golden_alone
         COMMAND sim-golden ${FIGHT_GOLDEN_FIXTURE} ${CMAKE_CURRENT_SOURCE_DIR}/data/sim_golden.txt)
set_tests_properties(sim_golden_alone PROPERTIES FIXTURES_REQUIRED golden_fixture)
if(NOT FIGHT_SANITIZE)
    add_test(NAME sim_golden_aarch64
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cross/run.sh aarch64
                     ${CMAKE_CURRENT_BINARY_DIR}/cross-aarch64 ${FIGHT_GOLDEN_FIXTURE}
                     ${CMAKE_CURRENT_SOURCE_DIR}/data/sim_golden.txt)
    set_tests_properties(sim_golden_aarch64 PROPERTIES FIXTURES_REQUIRED golden_fixture)
endif()
fight_test(test_proto unit/test_proto.c unit/proto_samples.c)
fight_test(test_proto_bytes unit/test_proto_bytes.c unit/proto_samples.c)
target_compile_definitions(test_proto_bytes PRIVATE
                           FIGHT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
fight_test(test_seal unit/test_seal.c LIBS fight_seal)
fight_test(test_db unit/test_db.c LIBS fight_server)
fight_test(test_sv_log unit/test_sv_log.c LIBS fight_server)
fight_test(test_db_name unit/test_db_name.c LIBS fight_db)
fight_test(test_sv_admit unit/test_sv_admit.c LIBS fight_server)
fight_test(test_sv_queue unit/test_sv_queue.c LIBS fight_server)
# sv_match through a fake import table: no socket, no storage thread.
fight_test(test_sv_match unit/test_sv_match.c LIBS fight_server)
fight_test(test_impair unit/test_impair.c LIBS fight_client)
# The client's match session, driven with no network (cl_match.h).
fight_test(test_cl_match unit/test_cl_match.c LIBS fight_client)

# Integration tests: the real fightd (harness.c starts it on a free port) and
# the real client library.
function(fight_integration_test name)
    fight_test(${name} integration/${name}.c integration/harness.c ${ARGN} LIBS fight_client)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
    add_dependencies(${name} fightd fight-bot)
endfunction()
fight_integration_test(test_server)
fight_integration_test(test_hostile integration/match_util.c)
# The clients against a hostile server (integration/fake_server.c): fight-bot,
# fight replay --list and the client library, each case under a deadline.
fight_integration_test(test_hostile_server integration/fake_server.c)
find_package(Threads REQUIRED)
target_link_libraries(test_hostile_server PRIVATE Threads::Threads)
if(TARGET fight)
    add_dependencies(test_hostile_server fight)
    target_compile_definitions(test_hostile_server PRIVATE FIGHT_GAME_BIN="$<TARGET_FILE:fight>")
endif()
fight_integration_test(test_bot_cli)
fight_integration_test(test_match_cli)
fight_integration_test(test_accounts integration/match_util.c)
fight_integration_test(test_seal_net)
fight_integration_test(test_spoof integration/match_util.c)
fight_integration_test(test_bot_batch)
# The README's ```sh sessions, run and compared (the convention is at the top
# of test_readme.c and in the README's "Tests").
fight_integration_test(test_readme)
add_dependencies(test_readme fight-anim)
target_compile_definitions(test_readme PRIVATE FIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
fight_integration_test(test_flood integration/flood.c)
fight_integration_test(test_server_files)
fight_integration_test(test_log_meter)
target_link_libraries(test_server_files PRIVATE fight_server) # SQLite, to make foreign files
# Matches: whole matches, forfeits, loss, spectators, replays (match_util.c
# drives the clients); the store directly, to plant a large replay.
fight_integration_test(test_matches integration/match_util.c)
target_link_libraries(test_matches PRIVATE fight_server)
# The load test: 128 bots in 64 matches for 30 s and four savers. Alone, so
# that no other test of this suite shares the cores with it; the sanitizer
# build reports its lateness instead of asserting the one-tick bound (unless
# fightd got its real-time priority). A thread of the test probes the
# machine's own stalls, which a tick may be late by.
fight_integration_test(test_load)
find_package(Threads REQUIRED)
target_link_libraries(test_load PRIVATE Threads::Threads)
target_link_libraries(test_seal_net PRIVATE Threads::Threads) # its stand-in server
# TIMEOUT: the swarm's own deadline (SWARM_DEADLINE_S, 420 s) and a margin.
set_tests_properties(test_load PROPERTIES RUN_SERIAL TRUE TIMEOUT 480)
if(FIGHT_SANITIZE)
    target_compile_definitions(test_load PRIVATE FIGHT_TEST_SANITIZED=1)
endif()

# Motion capture: assimp's BVH importer is the independent reference, linked
# into the tests only.
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
fight_test(test_num unit/test_num.c)
fight_test(test_cli unit/test_cli.c)
# docs/programs.md against every built program's --help (tests/programs_doc.sh
# writes it).
fight_test(test_programs_doc unit/test_programs_doc.c)
add_dependencies(test_programs_doc fightd fight-bot fight-anim)
target_compile_definitions(test_programs_doc PRIVATE FIGHT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
fight_test(test_bvh unit/test_bvh.c LIBS fight_quat_batch PkgConfig::ASSIMP)
fight_test(test_retarget unit/test_retarget.c)
fight_test(test_bvh_cli unit/test_bvh_cli.c)
add_dependencies(test_bvh_cli fight-anim)
foreach(t test_bvh test_bvh_cli)
    target_compile_definitions(${t} PRIVATE FIGHT_CMU_BVH_DIR="${FIGHT_CMU_BVH_DIR}"
                               FIGHT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()

# The simulation's float rules: the configure-time check on a fixture project
# (every way to break them must stop the configuration, naming file and
# header) and the headers' #error under fast-math (tests/sim_check/run.cmake).
find_program(FIGHT_CLANG clang)
add_test(NAME sim_float_rules
    COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sim_check
            -DCC=${CMAKE_C_COMPILER} -DCLANG=${FIGHT_CLANG} -DCC_ID=${CMAKE_C_COMPILER_ID}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_check/run.cmake)
# What the simulation library calls: its own code and libc's exact operations
# only; no libm transcendental, clock, randomness, allocation or ifunc. The
# self-test runs the same check on fight_io (cJSON, malloc), which must fail it.
add_test(NAME sim_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
            "-DLIBS=$<TARGET_FILE:fight_sim>$<SEMICOLON>$<TARGET_FILE:fight_base>"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_check/symbols.cmake)
add_test(NAME sim_symbols_selftest
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:fight_io>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_check/symbols.cmake)
set_tests_properties(sim_symbols_selftest PROPERTIES WILL_FAIL TRUE)

# No two files of the project use each other, as the linker sees them
# (deps/cycles.cmake): every object of every target, read with nm. The list
# of objects is written once every folder has made its targets. The
# self-test's fixture is two files that do use each other: it must fail.
add_library(fight_deps_fixture OBJECT deps/fixture/ping.c deps/fixture/pong.c)
function(fight_deps_objects)
    set(dirs ${CMAKE_SOURCE_DIR})
    set(lines "")
    while(dirs)
        list(POP_FRONT dirs dir)
        get_property(subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
        list(APPEND dirs ${subs})
        get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
        foreach(t ${targets})
            get_target_property(type ${t} TYPE)
            if(t STREQUAL "fight_deps_fixture" OR NOT type MATCHES
                                                   "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
                continue()
            endif()
            string(APPEND lines "${t}|$<JOIN:$<TARGET_OBJECTS:${t}>,$<COMMA>>\n")
        endforeach()
    endwhile()
    file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/deps/objects.txt CONTENT "${lines}")
    file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/deps/fixture.txt
         CONTENT "fight_deps_fixture|$<JOIN:$<TARGET_OBJECTS:fight_deps_fixture>,$<COMMA>>\n")
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL fight_deps_objects)
add_test(NAME deps_no_cycles
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJECTS=${CMAKE_BINARY_DIR}/deps/objects.txt
            -DBUILD_ROOT=${CMAKE_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/deps/cycles.cmake)
add_test(NAME deps_no_cycles_selftest
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJECTS=${CMAKE_BINARY_DIR}/deps/fixture.txt
            -DBUILD_ROOT=${CMAKE_BINARY_DIR} -DKNOWN=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/deps/cycles.cmake)
set_tests_properties(deps_no_cycles_selftest PROPERTIES PASS_REGULAR_EXPRESSION
    "circle of 2 files: tests/deps/fixture/ping.c <-> tests/deps/fixture/pong.c")

# The game client's logic without GL (client/editor/'s fight_editor_core,
# with client/render/'s fight_camera): the cameras, picking, IK, undo, the
# editor's swing sampling and chains.
if(TARGET fight_editor_core)
    foreach(t test_cam test_pick test_ik test_undo test_edswing)
        fight_test(${t} unit/${t}.c LIBS fight_editor_core)
    endforeach()
endif()

# Fight and replay mode without GL (client/fight/'s fight_fight_core and
# client/replay/): the key bindings, the rules the HUD reads, the practice and
# replay sources, and the prediction against a simulated server.
if(TARGET fight_replay)
    foreach(t test_fm_keys test_fm_rules test_fm_local test_fm_practice test_fm_predict
              test_rp_replay)
        fight_test(${t} unit/${t}.c LIBS fight_replay)
    endforeach()
endif()

# Render tests: real OpenGL (Mesa llvmpipe under Xvfb; each re-runs itself
# under xvfb-run when there is no display), the real fight program and
# fightd. Mesa's own allocations that outlive the process are suppressed for
# LeakSanitizer (render/lsan.supp: the driver's libraries only).
if(TARGET fight)
    pkg_check_modules(RT_STB REQUIRED IMPORTED_TARGET stb)
    function(fight_render_test name)
        fight_test(${name} render/${name}.c render/render_util.c render/ui_drive.c ${ARGN}
                   LIBS fight_app PkgConfig::RT_STB)
        target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/render)
        target_compile_definitions(${name} PRIVATE
            FIGHT_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/render/golden")
        add_dependencies(${name} fight)
        # One llvmpipe thread: ctest runs two tests at a time on two cores, and
        # llvmpipe would take both (the pictures are the same either way).
        set_tests_properties(${name} PROPERTIES ENVIRONMENT
            "CMOCKA_MESSAGE_OUTPUT=stdout;LP_NUM_THREADS=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/render/lsan.supp:print_suppressions=0")
    endfunction()
    fight_render_test(test_golden)
    add_dependencies(test_golden fight-anim) # it makes the committed replay again
    fight_render_test(test_gpu_skin)
    fight_render_test(test_fight_cli integration/harness.c)
    target_include_directories(test_fight_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
    fight_render_test(test_fight_ui render/hud_check.c)
    foreach(t test_fight_ui test_golden test_fight_cli)
        target_compile_definitions(${t} PRIVATE FIGHT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    endforeach()
    fight_render_test(test_editor_ui integration/harness.c integration/fake_server.c)
    target_include_directories(test_editor_ui PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
    target_link_libraries(test_editor_ui PRIVATE fight_quat_batch Threads::Threads)
    add_dependencies(test_editor_ui fightd)
    fight_render_test(test_fight_net integration/harness.c render/hud_check.c)
    target_include_directories(test_fight_net PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
    add_dependencies(test_fight_net fightd)
    fight_render_test(test_play integration/harness.c)
    target_include_directories(test_play PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
    add_dependencies(test_play fightd)
endif()

if(TARGET fight)
    add_dependencies(test_programs_doc fight) # fight-bench: tests/bench/CMakeLists.txt
endif()

if(FIGHT_FUZZ)
    add_subdirectory(fuzz)
endif()
