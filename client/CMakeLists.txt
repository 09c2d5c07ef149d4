# client/: three programs and the libraries they share, a folder per part,
# each a target, all included from this folder's root ("net/cl_net.h"):
#   net/      fight_client: the protocol over ENet, what a client trusts of a
#             server, the credential files (fight, fight-bot and the tests)
#   anim/     fight-anim, the command-line animation tool
#   bot/      fight-bot, the testers' headless client
# and the game, fight (FIGHT_BUILD_CLIENT):
#   assets/   fight_assets: the data files compiled in (shaders, fonts, stock)
#   render/   fight_camera (the cameras' math, no GL) and fight_render: the
#             window and its GL 3.3 context, the renderer; the only GL
#   ui/       fight_ui: the panels, Dear ImGui behind a C face (ui.cpp, the
#             project's one C++ file)
#   editor/   fight_editor_core (picking, IK, undo, swings, chains: no GL) and
#             fight_editor: the attack editor
#   fight/    fight_fight_core (keys, practice, prediction, the HUD's rules: no
#             GL) and fight_fight: fight mode, the HUD, matches on a server
#   replay/   fight_replay: a replay re-simulated for watching (no GL)
#   app/      fight_app and fight: the program's commands, the rooms of the one
#             window, the local fightd
add_subdirectory(net)
add_subdirectory(anim)
add_subdirectory(bot)
if(FIGHT_BUILD_CLIENT)
    pkg_check_modules(FIGHT_GLFW REQUIRED IMPORTED_TARGET glfw3>=3.3)
    pkg_check_modules(FIGHT_EPOXY REQUIRED IMPORTED_TARGET epoxy)
    pkg_check_modules(FIGHT_STB REQUIRED IMPORTED_TARGET stb)

    # Dear ImGui: Debian's libimgui-dev 1.86, whose GLFW and OpenGL 3 backends are
    # compiled into libimgui.a. Debian 12 ships an imgui.pc; packagings without one
    # (and older Debian releases) get the header and the library found by name.
    pkg_check_modules(FIGHT_IMGUI IMPORTED_TARGET imgui)
    if(FIGHT_IMGUI_FOUND)
        set(FIGHT_IMGUI_TARGET PkgConfig::FIGHT_IMGUI)
    else()
        find_path(FIGHT_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)
        find_library(FIGHT_IMGUI_LIBRARY imgui REQUIRED)
        add_library(fight_imgui INTERFACE)
        target_include_directories(fight_imgui SYSTEM INTERFACE ${FIGHT_IMGUI_INCLUDE})
        target_link_libraries(fight_imgui INTERFACE ${FIGHT_IMGUI_LIBRARY} PkgConfig::FIGHT_STB)
        set(FIGHT_IMGUI_TARGET fight_imgui)
    endif()

    add_subdirectory(assets)
    add_subdirectory(render)
    add_subdirectory(ui)
    add_subdirectory(editor)
    add_subdirectory(fight)
    add_subdirectory(replay)
    add_subdirectory(app)
endif()
