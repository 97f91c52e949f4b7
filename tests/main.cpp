#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <algorithm>

// ctest runs each test case by name through catch_discover_tests, which keeps the names in a
// CMake list: a ';' splits a name there, and ctest then runs nothing under either half (and
// passes). Every test case's name is checked here, where a mistake is caught at once.
TEST_CASE("no test case name holds a semicolon (CMake's list separator)", "[tests]") {
  const auto& tests = Catch::getRegistryHub().getTestCaseRegistry().getAllTests();
  CHECK(tests.size() > 300);
  for (const Catch::TestCase& t : tests) {
    INFO(t.name);
    CHECK(std::find(t.name.begin(), t.name.end(), ';') == t.name.end());
  }
}
