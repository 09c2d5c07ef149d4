# common/mocap/: Biovision motion capture files (a strict reader) and the
# retargeting of a captured arm onto the fighter's (fight-anim import-bvh).
add_library(fight_mocap STATIC bvh.c retarget.c)
target_include_directories(fight_mocap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_mocap PUBLIC fight_io m)
