// The Catch2 main of exodyn_unit_tests; the test cases are in tests/unit/test_*.cpp.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
