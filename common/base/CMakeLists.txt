# common/base/: what every layer shares and that has no float arithmetic at
# all: status codes and messages (err), the rules for names and the escaping
# of text a person reads (text: the simulation's messages quote script words
# through it), and the plain math types (types.h). libc only.
add_library(fight_base STATIC err.c text.c)
target_include_directories(fight_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
