# Fight: top-level build. Every executable lands in build/bin/.
cmake_minimum_required(VERSION 3.25)
project(fight VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(FIGHT_WERROR "Treat warnings as errors" OFF)
option(FIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FIGHT_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(FIGHT_BUILD_TESTS "Build the unit, integration and fuzz tests" ON)
option(FIGHT_BUILD_BENCH "Build fight-bench" ON)
option(FIGHT_BUILD_CLIENT "Build the graphical client (needs GLFW and libepoxy)" ON)

# The warnings STYLE.md asks for and the float rules, on every target of
# ours (tests/cross/ builds the simulation alone with the same file).
include(cmake/flags.cmake)

if(FIGHT_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

if(FIGHT_FUZZ)
    if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "FIGHT_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The project's one C++ file, client/ui/ui.cpp (the thin C wrapper over
# Dear ImGui), needs a C++ compiler. It is enabled here, at the top, because
# the targets linking it (fight, the render tests) live in several folders,
# and only when the client is built. With clang as the C compiler (the
# sanitizer build) clang++ is taken, so one toolchain compiles and instruments
# both languages.
if(FIGHT_BUILD_CLIENT)
    if(NOT DEFINED CMAKE_CXX_COMPILER AND NOT DEFINED ENV{CXX}
       AND CMAKE_C_COMPILER_ID MATCHES "Clang")
        get_filename_component(FIGHT_CC_DIR "${CMAKE_C_COMPILER}" DIRECTORY)
        get_filename_component(FIGHT_CC_NAME "${CMAKE_C_COMPILER}" NAME)
        string(REPLACE "clang" "clang++" FIGHT_CXX_NAME "${FIGHT_CC_NAME}")
        set(FIGHT_CLANGXX "${FIGHT_CC_DIR}/${FIGHT_CXX_NAME}")
        if(EXISTS "${FIGHT_CLANGXX}")
            set(CMAKE_CXX_COMPILER "${FIGHT_CLANGXX}")
        endif()
    endif()
    enable_language(CXX)
    set(CMAKE_CXX_STANDARD 11)
    set(CMAKE_CXX_STANDARD_REQUIRED ON)
    set(CMAKE_CXX_EXTENSIONS OFF)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

set(FIGHT_DATA_DIR ${CMAKE_SOURCE_DIR}/data)
# The real CMU motion capture takes of Debian's assimp-testmodels: the BVH
# tests, the stock mocap attack and fight-bench's bvh group read them.
set(FIGHT_CMU_BVH_DIR /usr/share/assimp/models/BVH CACHE PATH "Folder of 01_01.bvh, 01_03.bvh, Boxing_Toes.bvh")

enable_testing()

add_subdirectory(common)
add_subdirectory(seal)
add_subdirectory(server)
add_subdirectory(client)
# The batched slerp (tests/bench/quat_batch.c): fight-bench's fast path and
# the reference slerp the tests hold it to; no program uses it. The loops are
# written to vectorise: -O3 lets GCC do it whatever the build type (the same
# bits: no contraction, no reassociation).
if(FIGHT_BUILD_TESTS OR FIGHT_BUILD_BENCH)
    add_library(fight_quat_batch STATIC tests/bench/quat_batch.c)
    target_include_directories(fight_quat_batch PUBLIC ${CMAKE_SOURCE_DIR}/tests/bench)
    target_link_libraries(fight_quat_batch PUBLIC fight_sim)
    set_source_files_properties(tests/bench/quat_batch.c PROPERTIES COMPILE_OPTIONS "-O3")
endif()
if(FIGHT_BUILD_TESTS)
    add_subdirectory(tests)
endif()
if(FIGHT_BUILD_BENCH)
    add_subdirectory(tests/bench)
endif()

# Last, when every target exists: no file that includes a simulation header
# may be compiled with contraction or fast-math.
include(cmake/sim_check.cmake)
fight_sim_check(${CMAKE_SOURCE_DIR}/common/sim)
