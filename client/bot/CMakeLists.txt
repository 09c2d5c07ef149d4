# fight-bot: the testers' headless client (bot_* commands, see bot.h).
add_executable(fight-bot bot_main.c bot_account.c)
target_link_libraries(fight-bot PRIVATE fight_client)
