# common/: the code both sides must agree on, bit for bit. libc, libm and cJSON only.
#   base/  fight_base: err and the plain math types (no float arithmetic)
#   sim/   fight_sim: the combat simulation, with its float rules (see there)
#   .      fight_common: files (JSON, BVH), the wire codec, skinning, the arm
#          mesh, motion capture retargeting; built on fight_sim
add_subdirectory(base)
add_subdirectory(sim)

set(RIG_JSON ${FIGHT_DATA_DIR}/rig/arm.json)
set(RIG_C ${CMAKE_CURRENT_BINARY_DIR}/rig_builtin.c)
add_custom_command(
    OUTPUT ${RIG_C}
    COMMAND ${CMAKE_COMMAND} -DIN=${RIG_JSON} -DOUT=${RIG_C} -DNAME=rig_builtin_json
            -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
    DEPENDS ${RIG_JSON} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
    COMMENT "Embedding data/rig/arm.json")

add_library(fight_common STATIC
    armmesh.c
    attack.c
    bvh.c
    dquat.c
    file.c
    json.c
    mem.c
    num.c
    path.c
    pose_file.c
    proto.c
    quat_batch.c
    quat_conv.c
    retarget.c
    rig_file.c
    script_file.c
    skin.c
    skin_base.c
    text.c
    ${RIG_C})
target_include_directories(fight_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fight_common PUBLIC fight_sim PkgConfig::CJSON m)
# The generated table is not ours to lint.
set_source_files_properties(${RIG_C} PROPERTIES COMPILE_OPTIONS "-Wno-overlength-strings")
# The batch loops are written to vectorise; -O3 lets GCC do it whatever the
# build type (results are the same bits: no contraction, no reassociation).
set_source_files_properties(quat_batch.c PROPERTIES COMPILE_OPTIONS "-O3")
# Skinning: the portable path vectorises at -O3 (no contraction either way);
# the AVX2 + FMA and AVX-512 paths are files of their own, each built for its
# instructions and run only when the CPU (and for AVX-512 the OS) has them
# (skin_kernels checks), so binaries stay portable.
set_source_files_properties(skin_base.c PROPERTIES COMPILE_OPTIONS "-O3")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    target_sources(fight_common PRIVATE skin_avx2.c skin_avx512.c)
    # Contraction on in these two (after the project's -ffp-contract=off): the
    # DQS arithmetic they share with the baseline (skin_fast.h) becomes FMAs.
    set_source_files_properties(skin_avx2.c PROPERTIES COMPILE_OPTIONS
        "-O3;-mavx2;-mfma;-ffp-contract=fast")
    set_source_files_properties(skin_avx512.c PROPERTIES COMPILE_OPTIONS
        "-O3;-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mfma;-ffp-contract=fast")
    set_source_files_properties(skin.c skin_avx2.c skin_avx512.c PROPERTIES
        COMPILE_DEFINITIONS "SKIN_HAVE_AVX2=1;SKIN_HAVE_AVX512=1")
endif()
