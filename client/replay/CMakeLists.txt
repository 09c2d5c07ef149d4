# client/replay/: a replay re-simulated for watching, one of fight mode's
# sources of states (fight/fm_source.h). No GL.
add_library(fight_replay STATIC rp_replay.c)
target_include_directories(fight_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_replay PUBLIC fight_fight_core)
