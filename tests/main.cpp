// The Catch2 main of pavetwin_tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
