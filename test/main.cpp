// The test suite's main (Catch2 v2). Tests are evidence: each states the property it checks against
// analytic truth or real data.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
