#include <doctest/doctest.h>

#include <string>

#include "input_error.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/experiments/experiment_file.hpp"

namespace peglab {
namespace {

ParamSet task_params() {
  return ParamSet("task 'demo'", {real_param("slot_width", 1.1, 0.1, 20.0, "[m]"),
                                  integer_param("horizon", 300, 1, 1000, "steps")});
}

const char* kFile =
    "[experiment]\n"
    "task = \"peg_insertion\"\n"
    "seeds = [1, 2, 3]\n"
    "\n"
    "[task]\n"
    "slot_width = 1.2\n"
    "horizon = 200\n";

}  // namespace

TEST_CASE("experiment_file_reads_strings_integers_and_parameters") {
  const ExperimentFile f = ExperimentFile::parse(kFile, "demo.toml");
  CHECK(f.string("experiment", "task") == "peg_insertion");
  CHECK(f.integers("experiment", "seeds") == std::vector<std::int64_t>{1, 2, 3});
  CHECK_FALSE(f.string("experiment", "absent").has_value());
  ParamSet p = task_params();
  f.apply("task", p);
  CHECK(p.real("slot_width") == 1.2);
  CHECK(p.integer("horizon") == 200);
}

TEST_CASE("experiment_file_unknown_key_names_file_line_and_key") {
  const ExperimentFile f =
      ExperimentFile::parse("[task]\nslot_width = 1.2\nslot_widht = 1.3\n", "bad.toml");
  ParamSet p = task_params();
  const std::string msg = test::input_error_of([&] { f.apply("task", p); });
  CHECK(msg.rfind("bad.toml:3: ", 0) == 0);
  CHECK(msg.find("slot_widht") != std::string::npos);
}

TEST_CASE("experiment_file_out_of_range_and_wrong_type_name_file_line_and_key") {
  ParamSet p = task_params();
  const ExperimentFile range = ExperimentFile::parse("[task]\n\nhorizon = 5000\n", "r.toml");
  const std::string msg = test::input_error_of([&] { range.apply("task", p); });
  CHECK(msg.rfind("r.toml:3: ", 0) == 0);
  CHECK(msg.find("horizon") != std::string::npos);
  CHECK(msg.find("[1, 1000]") != std::string::npos);
  const ExperimentFile type = ExperimentFile::parse("[task]\nhorizon = \"long\"\n", "t.toml");
  CHECK(test::input_error_of([&] { type.apply("task", p); }).rfind("t.toml:2: ", 0) == 0);
  const ExperimentFile task = ExperimentFile::parse("[experiment]\ntask = 3\n", "s.toml");
  CHECK(test::input_error_of([&] {
          (void)task.string("experiment", "task");
        }).rfind("s.toml:2: ", 0) == 0);
}

TEST_CASE("experiment_file_syntax_error_names_the_line") {
  const std::string msg = test::input_error_of(
      [] { (void)ExperimentFile::parse("[task]\nslot_width = = 1\n", "syn.toml"); });
  CHECK(msg.rfind("syn.toml:2: ", 0) == 0);
}

TEST_CASE("experiment_file_rejects_unknown_keys_and_tables") {
  const ExperimentFile f =
      ExperimentFile::parse("[experiment]\ntask = \"a\"\ncolour = \"red\"\n[extra]\n", "k.toml");
  const std::string msg = test::input_error_of([&] { f.require_keys_in("experiment", {"task"}); });
  CHECK(msg.rfind("k.toml:3: ", 0) == 0);
  CHECK(msg.find("colour") != std::string::npos);
  const std::string tables =
      test::input_error_of([&] { f.require_subtables_in("", {"experiment"}); });
  CHECK(tables.rfind("k.toml:4: ", 0) == 0);
  CHECK(tables.find("extra") != std::string::npos);
}

TEST_CASE("experiment_file_missing_file_is_an_input_error") {
  CHECK_THROWS_AS(ExperimentFile::load("/nonexistent/x.toml"), InputError);
}

}  // namespace peglab

namespace peglab {

TEST_CASE("experiment_file_set_overrides_and_creates_keys_as_if_the_file_said_them") {
  ExperimentFile f = ExperimentFile::parse(kFile, "demo.toml");
  f.set("task.horizon=250");           // an existing key
  f.set("experiment.backend=bullet");  // a bare word is a string
  f.set("experiment.seeds=[4, 5]");    // TOML values
  f.set("learner.pi2.h=5");            // tables are created
  CHECK(f.string("experiment", "backend") == "bullet");
  CHECK(f.integers("experiment", "seeds") == std::vector<std::int64_t>{4, 5});
  CHECK(f.has_table("learner.pi2"));
  CHECK(f.reals("learner.pi2", "h") == std::vector<double>{5.0});
  ParamSet p = task_params();
  f.apply("task", p);
  CHECK(p.integer("horizon") == 250);
  CHECK(p.real("slot_width") == 1.2);  // the file's other keys stay
}

TEST_CASE("experiment_file_errors_about_an_override_name_the_override") {
  ExperimentFile f = ExperimentFile::parse(kFile, "demo.toml");
  f.set("task.horizon=5000");
  ParamSet p = task_params();
  std::string msg = test::input_error_of([&] { f.apply("task", p); });
  CHECK(msg.rfind("--set task.horizon=5000: ", 0) == 0);
  CHECK(msg.find("[1, 1000]") != std::string::npos);
  f.set("extra.key=1");
  msg = test::input_error_of([&] { f.require_subtables_in("", {"experiment", "task"}); });
  CHECK(msg.rfind("--set extra.key=1: ", 0) == 0);
  CHECK(msg.find("[extra]") != std::string::npos);
  // a key the file has keeps its file line when another key is overridden
  msg = test::input_error_of([&] { f.require_keys_in("task", {"horizon"}); });
  CHECK(msg.rfind("demo.toml:6: ", 0) == 0);
  CHECK(test::input_error_of([&] { f.set("no_equals_sign"); }).find("expected table.key=value") !=
        std::string::npos);
  CHECK(test::input_error_of([&] {
          f.set("experiment.task.x=1");
        }).find("is a value, not a table") != std::string::npos);
  CHECK(test::input_error_of([&] { f.set(".x=1"); }).find("expected table.key=value") !=
        std::string::npos);
}

}  // namespace peglab
