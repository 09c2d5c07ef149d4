# common/: the code both sides must agree on, bit for bit. libc, libm and cJSON only.
set(RIG_JSON ${FIGHT_DATA_DIR}/rig/arm.json)
set(RIG_C ${CMAKE_CURRENT_BINARY_DIR}/rig_builtin.c)
add_custom_command(
    OUTPUT ${RIG_C}
    COMMAND ${CMAKE_COMMAND} -DIN=${RIG_JSON} -DOUT=${RIG_C} -DNAME=rig_builtin_json
            -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
    DEPENDS ${RIG_JSON} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
    COMMENT "Embedding data/rig/arm.json")

add_library(fight_common STATIC
    attack.c
    bvh.c
    err.c
    fmath.c
    hit.c
    json.c
    mat4.c
    mem.c
    num.c
    pose.c
    quat.c
    retarget.c
    rig.c
    skel.c
    swing.c
    text.c
    ${RIG_C})
target_include_directories(fight_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fight_common PUBLIC PkgConfig::CJSON m)
# The generated table is not ours to lint.
set_source_files_properties(${RIG_C} PROPERTIES COMPILE_OPTIONS "-Wno-overlength-strings")
# The batch loops are written to vectorise; -O3 lets GCC do it whatever the
# build type (results are the same bits: no contraction, no reassociation).
set_source_files_properties(quat.c PROPERTIES COMPILE_OPTIONS "-O3")
