// Catch2 main for the kinetic-theory tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
