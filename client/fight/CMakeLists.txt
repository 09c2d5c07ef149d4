# client/fight/: fight mode. fight_fight_core is what it does without GL: the
# sources of states (fm_source.h: practice, here; a server; a replay), the
# key bindings, the practice bots and loadout, the prediction, the rules the
# HUD reads; unit-tested with cmocka. fight_fight is the room itself: the
# fight, the HUD and the match on a server.
add_library(fight_fight_core STATIC fm_keys.c fm_local.c fm_practice.c fm_predict.c fm_rules.c
                                    fm_show.c)
target_include_directories(fight_fight_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_fight_core PUBLIC fight_io)

add_library(fight_fight STATIC fm_fight.c fm_hud.c fm_net.c)
target_link_libraries(fight_fight PUBLIC fight_fight_core fight_replay fight_render fight_ui
                      fight_client)
