# server/: fightd. Its network and storage threads are a library
# (fight_server: sv*.c) so the tests can drive them; fightd is sv_main.c on
# top. The store is behind server/db/ (fight_db), the one place that knows
# SQLite. Included from the project root ("server/sv.h", "server/db/db.h").
add_subdirectory(db)
pkg_check_modules(ENET REQUIRED IMPORTED_TARGET libenet)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

find_package(Threads REQUIRED)
add_library(fight_server STATIC sv.c sv_admit.c sv_log.c sv_match.c sv_queue.c sv_stats.c
            sv_store.c)
target_include_directories(fight_server PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fight_server PUBLIC fight_db fight_net fight_io fight_sim fight_seal
                      PkgConfig::ENET PkgConfig::SODIUM Threads::Threads)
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
