# common/base/: what every layer shares.
#   fight_base  status codes and messages (err), the rules for names and the
#               escaping of text a person reads (text), the plain math types
#               (types.h). No allocation, no files, no float arithmetic: the
#               simulation links it, and tests/sim_check/symbols.cmake checks
#               the two together.
#   fight_sys   the one allocator (mem), whole-file reads and atomic writes
#               (file), the user's folders (path), decimal numbers (num),
#               the option tables of the programs (cli).
# Both libc only, so tests/cross can build them for any target.
add_library(fight_base STATIC err.c text.c)
target_include_directories(fight_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

add_library(fight_sys STATIC cli.c file.c mem.c num.c path.c)
target_link_libraries(fight_sys PUBLIC fight_base)
