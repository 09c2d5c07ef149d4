# server/: fightd. The loop and the store are a library so the tests can drive
# the store directly; fightd is sv_main.c on top.
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# ICU: the confusable skeletons of player names (sv_name.c), the server's alone.
pkg_check_modules(ICU REQUIRED IMPORTED_TARGET icu-uc icu-i18n)

find_package(Threads REQUIRED)
add_library(fight_server STATIC db.c sv.c sv_admit.c sv_log.c sv_match.c sv_name.c sv_queue.c
            sv_stats.c sv_store.c)
target_include_directories(fight_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fight_server PUBLIC fight_common fight_seal PkgConfig::ENET PkgConfig::SQLITE
                      PkgConfig::SODIUM PkgConfig::ICU Threads::Threads)
target_compile_definitions(fight_server PRIVATE FIGHT_VERSION="${PROJECT_VERSION}")

add_executable(fightd sv_main.c)
target_link_libraries(fightd PRIVATE fight_server)

# fightd-bench: fightd that also offers unsealed sessions (SEAL_NONE in
# seal/seal.h) for fight-bench's measure of what sealing costs, beside the
# sealed ones in the same run. Built with the benchmarks only; fightd itself
# has no way to offer them.
if(FIGHT_BUILD_BENCH)
    add_executable(fightd-bench sv_main.c)
    target_link_libraries(fightd-bench PRIVATE fight_server)
    target_compile_definitions(fightd-bench PRIVATE FIGHTD_BENCH)
endif()
