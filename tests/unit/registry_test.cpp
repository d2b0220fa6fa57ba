#include <doctest/doctest.h>

#include <string>

#include "peglab/builtin/catalog.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/core/registry.hpp"

namespace peglab {
namespace {
struct Item {
  std::string name;
  std::string description;
};
}  // namespace

TEST_CASE("registry_finds_entries_and_names_the_known_ones_on_a_miss") {
  Registry<Item> r{"widget"};
  r.add({"beta", "b"});
  r.add({"alpha", "a"});
  CHECK(r.at("alpha").description == "a");
  try {
    r.at("gamma");
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "unknown widget 'gamma'; known widgets: alpha, beta");
  }
}

TEST_CASE("registry_refuses_a_name_twice_naming_both_origins") {
  Registry<Item> r{"widget"};
  r.add({"alpha", "a"});
  r.add({"beta", "b"}, "plugin /x/libw.so");
  CHECK(r.origin("alpha") == "built-in");
  CHECK(r.origin("beta") == "plugin /x/libw.so");
  CHECK(r.origin("gamma").empty());
  try {
    r.add({"alpha", "again"}, "plugin /y/libz.so");
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "widget 'alpha' is registered twice: by built-in and by plugin /y/libz.so");
  }
  CHECK(r.at("alpha").description == "a");  // the first stays
  CHECK_THROWS_AS(r.add({"", "nameless"}), InputError);
}

TEST_CASE("builtin_catalog_knows_the_peg_task_and_every_backend_name") {
  const Catalog c = builtin_catalog();
  CHECK(c.tasks.find("peg_insertion") != nullptr);
  CHECK(c.policies.find("pd") != nullptr);
  CHECK(c.policies.find("dmp") != nullptr);
  // a backend that was not built is still known, and says how to get it
  for (const char* name : {"box2d", "bullet", "mujoco"}) {
    const BackendEntry* e = c.backends.find(name);
    REQUIRE(e != nullptr);
    if (!e->built) CHECK_THROWS_AS(e->create(), InputError);
  }
}
}  // namespace peglab
