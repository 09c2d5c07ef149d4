# client/: three programs and the library they share, each in its own room.
#   net/    fight_client: the protocol over ENet and the credential files
#   anim/   fight-anim, the command-line animation tool
#   bot/    fight-bot, the testers' headless client
#   fight/  fight, the game (window, renderer, editor, fights, replays)
add_subdirectory(net)
add_subdirectory(anim)
add_subdirectory(bot)
if(FIGHT_BUILD_CLIENT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fight/CMakeLists.txt)
    add_subdirectory(fight)
endif()
