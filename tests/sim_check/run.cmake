# run.cmake: proves that the simulation's float rules are enforced.
#
#   1. The configure-time check (cmake/sim_check.cmake) on a fixture project:
#      every way of compiling a file that includes a simulation header with
#      contraction or fast-math must stop the configuration with a message
#      naming the file, the flag and where it came from, and the header and the
#      include chain; the allowed cases must configure.
#   2. The headers themselves: a file including every simulation header must
#      fail to compile under each fast-math flag the compiler reveals by a
#      macro, with sim_fp.h's message, and compile under the simulation's
#      rules (even after a -ffast-math that they override).
#
# -DROOT=source tree -DWORK=scratch folder -DCC=the build's C compiler
# -DCLANG=clang (may be empty) -DCC_ID=GNU|Clang
cmake_minimum_required(VERSION 3.25)

set(fixture ${ROOT}/tests/sim_check/fixture)
set(failures 0)

function(expect_configure compiler dir case want_ok needle)
    execute_process(
        COMMAND ${CMAKE_COMMAND} -S ${fixture} -B ${dir} -DCASE=${case} -DFIGHT_ROOT=${ROOT}
                -DCMAKE_C_COMPILER=${compiler} -DCMAKE_BUILD_TYPE=Release
        OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
    set(text "${out}${err}")
    # CMake wraps long messages: compare with the white space folded.
    string(REGEX REPLACE "[ \t\r\n]+" " " flat "${text}")
    set(ok TRUE)
    if(want_ok AND NOT rc EQUAL 0)
        set(ok FALSE)
    elseif(NOT want_ok AND rc EQUAL 0)
        set(ok FALSE)
    elseif(needle AND NOT flat MATCHES "${needle}")
        set(ok FALSE)
    endif()
    get_filename_component(cc_name ${compiler} NAME)
    if(ok)
        message(STATUS "ok   ${cc_name} ${case}")
    else()
        message(STATUS "FAIL ${cc_name} ${case}: exit ${rc}, expected ${want_ok} and \"${needle}\"\n${text}")
        math(EXPR f "${failures} + 1")
        set(failures ${f} PARENT_SCOPE)
    endif()
endfunction()

function(check_compiler compiler tag id)
    set(dir ${WORK}/${tag})
    file(REMOVE_RECURSE ${dir})
    expect_configure(${compiler} ${dir} good TRUE "")
    # The simulation's PUBLIC options come after the target's own: they win.
    expect_configure(${compiler} ${dir} linked_fast_math TRUE "")
    expect_configure(${compiler} ${dir} source_contraction FALSE
        "user\\.c \\(target fixture_user\\) is compiled with contraction fast: -ffp-contract=fast \\(its source COMPILE_OPTIONS\\) and includes the simulation header sim/simthing\\.h \\(user\\.c -> wrap\\.h -> simthing\\.h\\)")
    expect_configure(${compiler} ${dir} source_flags_on FALSE
        "user\\.c \\(target fixture_user\\) is compiled with contraction on: -ffp-contract=on \\(its COMPILE_FLAGS\\)")
    expect_configure(${compiler} ${dir} rogue_fast_math FALSE
        "rogue\\.c \\(target fixture_rogue\\) is compiled with -ffast-math \\(fixture_rogue's COMPILE_OPTIONS\\) and includes the simulation header sim/simthing\\.h \\(rogue\\.c -> simthing\\.h\\)")
    expect_configure(${compiler} ${dir} global_ofast FALSE
        "rogue\\.c \\(target fixture_rogue\\) is compiled with -Ofast \\(CMAKE_C_FLAGS\\)")
    expect_configure(${compiler} ${dir} interface_after FALSE
        "user\\.c \\(target fixture_user\\) is compiled with contraction fast: -ffp-contract=fast \\(the interface of fixture_fastlib\\)")
    expect_configure(${compiler} ${dir} genex FALSE
        "is compiled with a generator expression that sets float flags")
    expect_configure(${compiler} ${dir} unsafe FALSE
        "user\\.c \\(target fixture_user\\) is compiled with -fassociative-math \\(its source COMPILE_OPTIONS\\)")
    expect_configure(${compiler} ${dir} gnu_extensions FALSE
        "rogue\\.c \\(target fixture_rogue\\) is compiled with contraction (fast|on): no -ffp-contract flag \\((GCC|clang) contracts by default")
    # No flag at all: ISO C GCC does not contract, clang does.
    if(id MATCHES "Clang")
        expect_configure(${compiler} ${dir} default_contraction FALSE
            "rogue\\.c \\(target fixture_rogue\\) is compiled with contraction on: no -ffp-contract flag \\(clang contracts by default\\)")
    else()
        expect_configure(${compiler} ${dir} default_contraction TRUE "")
    endif()
    set(failures ${failures} PARENT_SCOPE)
endfunction()

check_compiler(${CC} ${CC_ID} ${CC_ID})
if(CLANG AND NOT CC_ID STREQUAL "Clang")
    check_compiler(${CLANG} clang Clang)
endif()

# 2. The #error in the headers.
set(src ${ROOT}/tests/sim_check/include_sim.c)
set(incs -I${ROOT}/common)
if(CC_ID STREQUAL "Clang")
    set(flag_sets "-ffast-math" "-Ofast" "-ffinite-math-only")
else()
    set(flag_sets "-ffast-math" "-Ofast" "-ffinite-math-only" "-freciprocal-math"
        "-fno-signed-zeros" "-funsafe-math-optimizations"
        "-fassociative-math -fno-signed-zeros -fno-trapping-math")
endif()
foreach(flags ${flag_sets})
    separate_arguments(flag_list UNIX_COMMAND "${flags}")
    execute_process(COMMAND ${CC} -std=c11 -fsyntax-only ${flag_list} ${incs} ${src}
                    OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
    if(rc EQUAL 0 OR NOT err MATCHES "the simulation's headers must not be compiled with")
        message(STATUS "FAIL headers under ${flags}: exit ${rc}\n${err}")
        math(EXPR failures "${failures} + 1")
    else()
        message(STATUS "ok   headers refuse ${flags}")
    endif()
endforeach()
foreach(flags "-ffp-contract=off -fno-fast-math" "-ffast-math -ffp-contract=off -fno-fast-math")
    separate_arguments(flag_list UNIX_COMMAND "${flags}")
    execute_process(COMMAND ${CC} -std=c11 -fsyntax-only -Wall -Wextra -Wpedantic ${flag_list} ${incs}
                            ${src}
                    OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(STATUS "FAIL headers under ${flags} should compile: exit ${rc}\n${err}")
        math(EXPR failures "${failures} + 1")
    else()
        message(STATUS "ok   headers compile under ${flags}")
    endif()
endforeach()

if(failures GREATER 0)
    message(FATAL_ERROR "${failures} float-rule checks failed")
endif()
