# common/skin/: skinned meshes and CPU skinning (rigid, linear blend, dual
# quaternion) with its fast paths, the arm mesh generated from the rig, and
# dual quaternions. The client's and the tools': fightd does not link it.
add_library(fight_skin STATIC armmesh.c dquat.c skin.c skin_base.c)
target_include_directories(fight_skin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fight_skin PUBLIC fight_sim fight_sys m)
# Skinning: the portable path vectorises at -O3 (no contraction either way);
# the AVX2 + FMA and AVX-512 paths are files of their own, each built for its
# instructions and run only when the CPU (and for AVX-512 the OS) has them
# (skin_kernels checks), so binaries stay portable.
set_source_files_properties(skin_base.c PROPERTIES COMPILE_OPTIONS "-O3")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    target_sources(fight_skin PRIVATE skin_avx2.c skin_avx512.c)
    # Contraction on in these two (after the project's -ffp-contract=off): the
    # DQS arithmetic they share with the baseline (skin_fast.h) becomes FMAs.
    set_source_files_properties(skin_avx2.c PROPERTIES COMPILE_OPTIONS
        "-O3;-mavx2;-mfma;-ffp-contract=fast")
    set_source_files_properties(skin_avx512.c PROPERTIES COMPILE_OPTIONS
        "-O3;-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;-mfma;-ffp-contract=fast")
    set_source_files_properties(skin.c skin_avx2.c skin_avx512.c PROPERTIES
        COMPILE_DEFINITIONS "SKIN_HAVE_AVX2=1;SKIN_HAVE_AVX512=1")
endif()
