# seal/: fight_seal, the sealed sessions fightd and its clients share (see
# seal.h for why it is a library of its own and not part of common/).
pkg_check_modules(SEAL_SODIUM REQUIRED IMPORTED_TARGET libsodium)
add_library(fight_seal STATIC seal.c)
# Included from the project root ("seal/seal.h"): it is a top-level part.
target_include_directories(fight_seal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_seal PUBLIC fight_base PkgConfig::SEAL_SODIUM)
