# client/ui/: panels, text and widgets: a thin C face of Dear ImGui (ui.cpp,
# the project's one C++ file), the font it draws with (ui_font.c) and the
# colour table of the HUD and the panels (theme.c).
add_library(fight_ui STATIC theme.c ui.cpp ui_font.c)
target_link_libraries(fight_ui PUBLIC fight_render fight_assets PkgConfig::FIGHT_STB
                      ${FIGHT_IMGUI_TARGET})
