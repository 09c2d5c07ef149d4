# server/db/: fightd's store behind one interface (db.h): players, attacks,
# loadouts, matches, on SQLite; and the look of player names (db_name, ICU's
# TR39 skeletons) that makes them unique. Only this folder talks to SQLite.
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(ICU REQUIRED IMPORTED_TARGET icu-uc icu-i18n)
add_library(fight_db STATIC db.c db_name.c)
target_include_directories(fight_db PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fight_db PUBLIC fight_net fight_io PkgConfig::SQLITE PkgConfig::ICU)
