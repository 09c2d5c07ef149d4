# common/base/: what every layer shares and that has no float arithmetic at
# all: status codes and messages (err), and the plain math types (types.h).
# libc only.
add_library(fight_base STATIC err.c)
target_include_directories(fight_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
