// doctest's main for the guards of the numeric core (test_core_guards.cpp,
// test_solve_guards.cpp), in its own translation unit: a mutation of a core
// header recompiles the guards, not doctest.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
