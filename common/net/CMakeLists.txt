# common/net/: the wire codec (proto): one field table per message, strict
# decoding, no allocation. Both sides link it; it knows neither ENet nor
# libsodium (the seal, seal/, is a library of its own).
add_library(fight_net STATIC proto.c)
target_include_directories(fight_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_net PUBLIC fight_io)
