# tests/cross/: the simulation alone, for another CPU.
#
# A project of its own (cmake -S tests/cross -B DIR with a cross compiler):
# common/base and common/sim as the main build has them, their float rules
# included (PUBLIC options of fight_sim), plus common/io/golden.c (with fight_base, libc
# only) and sim-golden,
# linked statically so that qemu-user runs it without the target's libraries.
# tests/cross/run.sh builds it and runs it on the golden hashes.
cmake_minimum_required(VERSION 3.16)
project(fight_cross C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
option(FIGHT_WERROR "Treat warnings as errors" OFF)
get_filename_component(FIGHT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
include(${FIGHT_ROOT}/cmake/flags.cmake)

add_subdirectory(${FIGHT_ROOT}/common/base base)
add_subdirectory(${FIGHT_ROOT}/common/sim sim)
add_executable(sim-golden sim_golden.c ${FIGHT_ROOT}/common/io/golden.c)
target_link_libraries(sim-golden PRIVATE fight_sim fight_sys)
target_link_options(sim-golden PRIVATE -static)
