// The results store knows no study: studies declare their tables, and every row a unit
// commits is checked against its declaration before it is inserted by column name.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <unistd.h>

#include <filesystem>

#include "peglab/core/errors.hpp"
#include "peglab/study/store.hpp"

namespace fs = std::filesystem;
using namespace peglab;

namespace {

struct Scratch {
  fs::path dir;
  explicit Scratch(const char* name) {
    dir = fs::temp_directory_path() / fmt::format("peglab_store_test_{}_{}", name, ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

TableSpec runs_table() {
  return {"trials",
          {{"engine", ColumnType::text}, {"seed", ColumnType::integer}, {"cost", ColumnType::real}},
          {"engine", "seed"}};
}

}  // namespace

TEST_CASE("store: a declared table takes rows by column name, in any order") {
  Scratch s("names");
  ResultStore store((s.dir / "r.sqlite").string());
  store.declare({runs_table()});
  StoreRows rows("trials");
  rows.add({{"seed", 2LL}, {"cost", 1.5}, {"engine", std::string("box2d")}});
  rows.add({{"seed", 3LL}, {"cost", StoreValue{}}, {"engine", std::string("mujoco")}});
  store.commit_run("unit/1", "trial", {rows}, "id", 1);
  const auto got = store.query("SELECT engine, seed, cost FROM trials ORDER BY seed");
  REQUIRE(got.size() == 2);
  CHECK(got[0] == std::vector<std::string>{"box2d", "2", "1.5"});
  CHECK(got[1] == std::vector<std::string>{"mujoco", "3", ""});  // NULL
  CHECK(store.query("SELECT phase FROM runs")[0][0] == "1");
}

TEST_CASE("store: a row that does not match its declaration is refused and nothing is written") {
  Scratch s("checks");
  ResultStore store((s.dir / "r.sqlite").string());
  store.declare({runs_table()});
  const auto refused = [&](const StoreRows& rows) {
    CHECK_THROWS_AS(store.commit_run("unit/x", "trial", {rows}), RunError);
    CHECK(store.finished().empty());
  };
  StoreRows undeclared("nosuch");
  undeclared.add({{"a", 1LL}});
  refused(undeclared);
  StoreRows wrong_type("trials");
  wrong_type.add({{"engine", std::string("box2d")}, {"seed", 1.0}, {"cost", 1.0}});
  refused(wrong_type);
  StoreRows missing("trials");
  missing.add({{"engine", std::string("box2d")}, {"seed", 1LL}});
  refused(missing);
  StoreRows unknown("trials");
  unknown.add({{"engine", std::string("b")}, {"seed", 1LL}, {"price", 1.0}});
  refused(unknown);
  // a later row naming other columns than the first is the study's mistake at once
  StoreRows uneven("trials");
  uneven.add({{"engine", std::string("b")}, {"seed", 1LL}, {"cost", 1.0}});
  CHECK_THROWS_AS(uneven.add({{"seed", 2LL}, {"engine", std::string("b")}, {"cost", 1.0}}),
                  RunError);
  // a unit with nothing to record is fine
  store.commit_run("unit/empty", "trial", {StoreRows("trials")});
  CHECK(store.finished().count("unit/empty") == 1);
}

TEST_CASE("store: a table declared again with other columns is refused") {
  Scratch s("redeclare");
  {
    ResultStore store((s.dir / "r.sqlite").string());
    store.declare({runs_table()});
  }
  ResultStore again((s.dir / "r.sqlite").string());
  TableSpec other = runs_table();
  other.columns.push_back({"extra", ColumnType::integer});
  CHECK_THROWS_AS(again.declare({other}), InputError);
  CHECK_NOTHROW(again.declare({runs_table()}));
}

TEST_CASE("store: merging creates the tables a shard has and copies its units once") {
  Scratch s("merge");
  const std::string shard = (s.dir / "shard.sqlite").string();
  {
    ResultStore part(shard);
    part.declare({runs_table()});
    StoreRows rows("trials");
    rows.add({{"engine", std::string("bullet")}, {"seed", 7LL}, {"cost", 2.0}});
    part.commit_run("unit/7", "trial", {rows}, "id7", 2);
  }
  ResultStore whole((s.dir / "whole.sqlite").string());
  whole.merge_from(shard);
  whole.merge_from(shard);  // idempotent
  CHECK(whole.query("SELECT engine, seed, cost FROM trials") ==
        std::vector<std::vector<std::string>>{{"bullet", "7", "2"}});
  CHECK(whole.query("SELECT key, phase FROM runs") ==
        std::vector<std::vector<std::string>>{{"unit/7", "2"}});
  CHECK_NOTHROW(whole.declare({runs_table()}));  // the suite that finishes it declares it again
}
