# common/: the code both sides must agree on, bit for bit. libc, libm and cJSON
# only: no GL, no network, no database. A folder per part, each a target, all
# included from this folder's root ("sim/match.h"):
#   base/   fight_base: errors and names; fight_sys: memory, files, paths,
#           numbers (both libc only)
#   sim/    fight_sim: the combat simulation, with its float rules (see there)
#   io/     fight_io: the files people read and write (JSON, attacks, poses, the
#           rig, bot scripts, replays as text, the golden hashes, the stock data)
#   net/    fight_net: the wire codec
#   skin/   fight_skin: skinning, the arm mesh, dual quaternions (the client's)
#   mocap/  fight_mocap: BVH motion capture and its retargeting onto the arm
add_subdirectory(base)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(net)
add_subdirectory(skin)
add_subdirectory(mocap)

# Everything above, for the tools and tests that use all of it.
add_library(fight_common INTERFACE)
target_link_libraries(fight_common INTERFACE fight_base fight_sys fight_sim fight_io fight_net fight_skin
                      fight_mocap)
