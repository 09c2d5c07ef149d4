# fight-anim: the command-line animation tool (anim_* commands, see anim.h).
add_executable(fight-anim anim_main.c anim_math.c anim_attack.c anim_bvh.c anim_balance.c anim_golden.c anim_util.c)
target_compile_definitions(fight-anim PRIVATE FIGHT_DATA_DIR="${FIGHT_DATA_DIR}")
target_include_directories(fight-anim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight-anim PRIVATE fight_common)
