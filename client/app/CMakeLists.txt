# client/app/: the fight program: its commands (cl.h), the window's rooms and
# the way between them (cl_room), the local fightd of `fight play`, headless
# pictures (`fight render`) and the benchmark command. fight is cl_main.c.
add_library(fight_app STATIC
    cl_app.c cl_args.c cl_bench.c cl_edit.c cl_fight.c cl_fightd.c cl_online.c cl_play.c
    cl_render.c cl_room.c)
target_include_directories(fight_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_app PUBLIC fight_editor fight_fight PkgConfig::FIGHT_STB)
target_compile_definitions(fight_app PRIVATE FIGHT_VERSION="${PROJECT_VERSION}")

add_executable(fight cl_main.c)
target_link_libraries(fight PRIVATE fight_app)
target_compile_definitions(fight PRIVATE FIGHT_VERSION="${PROJECT_VERSION}")
