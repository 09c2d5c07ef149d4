# fight-bot: the testers' headless client (bot_* commands, see bot.h).
add_executable(fight-bot bot_main.c bot_account.c bot_fighter.c bot_match.c bot_replay.c
                         bot_util.c)
target_link_libraries(fight-bot PRIVATE fight_client)
