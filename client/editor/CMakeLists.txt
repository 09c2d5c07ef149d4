# client/editor/: the attack editor. fight_editor_core is its logic without
# GL (picking, IK, undo, the swing as time sees it, the chain), unit-tested
# with cmocka; fight_editor is the editor itself (its actions, panels, view,
# the scene of an attack, the server panel and the settings file).
add_library(fight_editor_core STATIC ed_chain.c ed_ik.c ed_pick.c ed_swing.c ed_undo.c)
target_include_directories(fight_editor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_editor_core PUBLIC fight_camera fight_net fight_skin fight_mocap)

add_library(fight_editor STATIC ed_config.c ed_edit.c ed_frame.c ed_panels.c ed_scene.c ed_server.c ed_view.c)
target_link_libraries(fight_editor PUBLIC fight_editor_core fight_fight_core fight_render fight_ui
                      fight_client)
