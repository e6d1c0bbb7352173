// Catch2's main for the host test programs.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
