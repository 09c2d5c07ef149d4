# client/ui/: panels, text and widgets: a thin C face of Dear ImGui (ui.cpp,
# the project's one C++ file) and the font it draws with (ui_font.c).
add_library(fight_ui STATIC ui.cpp ui_font.c)
target_link_libraries(fight_ui PUBLIC fight_render fight_assets PkgConfig::FIGHT_STB
                      ${FIGHT_IMGUI_TARGET})
