# The client library: the protocol over ENet, what it trusts of a server
# (cl_check) and the credential files. fight,
# fight-bot and the integration tests all use it.
pkg_check_modules(CL_ENET REQUIRED IMPORTED_TARGET libenet)
pkg_check_modules(CL_SODIUM REQUIRED IMPORTED_TARGET libsodium)
add_library(fight_client STATIC cl_net.c cl_match.c cl_check.c cl_impair.c cl_cred.c)
target_include_directories(fight_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_client PUBLIC fight_net fight_io fight_seal PkgConfig::CL_ENET PkgConfig::CL_SODIUM)
target_compile_definitions(fight_client PRIVATE FIGHT_VERSION="${PROJECT_VERSION}")
