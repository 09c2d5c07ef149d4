# symbols.cmake: what the simulation library calls, read from its symbols.
#
# The simulation may depend on libc's exact operations only: no libm
# transcendental (sin, atan2, ... whose last bit differs between C library
# versions), no clock, no unseeded or hidden randomness, no environment, no
# allocation, and no CPU-dispatched code (target_clones and ifuncs pick a
# path per machine). Every symbol libfight_sim.a (and fight_base, which it
# links) leaves undefined must be one of its own or on the list below;
# sanitizer and coverage runtimes are allowed in the instrumented builds. And
# no symbol may be an ifunc.
#
# -DNM=nm -DLIBS=lib1;lib2
cmake_minimum_required(VERSION 3.25)

set(allowed
    # memory and strings
    memcpy memmove memset memcmp strlen strcmp strncmp strchr
    # messages into the caller's Err
    vsnprintf snprintf
    # exact IEEE operations (correctly rounded or exact by definition)
    sqrtf fabsf fminf fmaxf floorf ceilf truncf roundf lroundf lrintf rintf nearbyintf fmodf
    copysignf
    # what compilers emit on their own
    __stack_chk_fail)
set(allowed_re "^(__asan_|__ubsan_|__sanitizer_|__sancov_|__msan_|__tsan_|__lsan_)")

set(defined "")
set(undefined "")
set(ifuncs "")
foreach(lib ${LIBS})
    execute_process(COMMAND ${NM} -P ${lib} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "${NM} -P ${lib} failed (exit ${rc})")
    endif()
    string(REPLACE "\n" ";" lines "${out}")
    foreach(line ${lines})
        # "name type [value size]"; archive members are "lib[member.o]:"
        if(NOT line MATCHES "^([^ ]+) ([A-Za-z]) ")
            continue()
        endif()
        set(name ${CMAKE_MATCH_1})
        set(type ${CMAKE_MATCH_2})
        if(type STREQUAL "U")
            list(APPEND undefined ${name})
        elseif(type STREQUAL "i")
            list(APPEND ifuncs ${name})
        else()
            list(APPEND defined ${name})
        endif()
    endforeach()
endforeach()
list(REMOVE_DUPLICATES undefined)

set(bad "")
foreach(name ${undefined})
    if(name IN_LIST defined OR name IN_LIST allowed OR name MATCHES "${allowed_re}")
        continue()
    endif()
    list(APPEND bad ${name})
endforeach()
list(LENGTH undefined n_undefined)
if(bad OR ifuncs)
    message(FATAL_ERROR
        "the simulation calls what it must not (docs/architecture.md, \"The rules each part keeps\"):\n"
        "  not allowed: ${bad}\n  ifuncs (CPU dispatch): ${ifuncs}")
endif()
message(STATUS "fight_sim: ${n_undefined} undefined symbols, all its own or allowed")
