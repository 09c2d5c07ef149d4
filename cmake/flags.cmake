# flags: the compile options every C file of the project gets, from the
# top-level build and from tests/cross/ (the simulation alone, for another
# CPU). FIGHT_WERROR (an option of both) adds -Werror.
# The flags STYLE.md asks for, on every target of ours.
set(FIGHT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(FIGHT_WERROR)
    list(APPEND FIGHT_WARNINGS -Werror)
endif()
add_compile_options(${FIGHT_WARNINGS})
# The same source must give the same floats on server and client: no fused
# multiply-add contraction, no fast-math reassociation, anywhere. (The
# simulation, common/sim, carries these rules itself as PUBLIC options, and
# cmake/sim_check.cmake refuses any file that includes its headers under
# other rules.) (errno from
# libm is never read, so sqrtf can be one instruction, and floating-point
# exceptions are never trapped, so selects can be if-converted and vectorised;
# neither changes a single result bit.)
add_compile_options(-ffp-contract=off -fno-fast-math -fno-math-errno -fno-trapping-math)
