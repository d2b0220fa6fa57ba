// The suite report's section-6 verdicts computed from stores written here (known answers),
// without running anything: the higher-dimension rule and its counting of repeated runs, and
// the disturbance studies' counting of repeated policies.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "peglab/experiments/report.hpp"
#include "peglab/experiments/store.hpp"

namespace fs = std::filesystem;
using namespace peglab;

namespace {

struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / fmt::format("peglab_report_test_{}", ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

// one dimensions row; learned runs take `rollouts` to succeed, the others none
void add_run(ResultStore& store, const std::string& learner, int bases, const std::string& dofs,
             int seed, bool learned, long long rollouts, double final_cost) {
  const std::string key =
      fmt::format("dimensions/dmp/{}/{}/box2d/{}/{}", bases, dofs, learner, seed);
  store.commit_run(
      key, "dimensions",
      {StoreRows{"dimensions",
                 {{key, std::string("dmp"), std::string("box2d"), learner,
                   static_cast<long long>(seed), static_cast<long long>(bases), dofs,
                   static_cast<long long>(bases * (dofs == "y+theta" ? 2 : 3)),
                   static_cast<long long>(learned), learned ? StoreValue{rollouts} : StoreValue{},
                   10LL, final_cost}}}});
}

std::string report_of(const ResultStore& store, const fs::path& dir) {
  ReportInputs in;
  in.suite_path = "dims.toml";
  in.backends = {"box2d"};
  in.seeds = {1, 2, 3};
  in.dimensions = true;
  in.figures_dir = (dir / "figures").string();
  write_report(store, in, (dir / "report.md").string());
  std::ifstream f(dir / "report.md");
  std::stringstream text;
  text << f.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("report: the higher-dimension verdict pools DOF sets at the largest p") {
  Scratch scratch;
  ResultStore store((scratch.dir / "results.sqlite").string());
  // reinforce learns everywhere: 6 distinct runs at p = 10 -> Wilson [0.61, 1] > 1/2
  // pi2 learns at p = 1 only: 0/6 at p = 10 -> [0, 0.39] < 1/2
  for (const char* dofs : {"y+theta", "x+y+theta"}) {
    for (int seed = 1; seed <= 3; ++seed) {
      for (int p : {1, 10}) {
        add_run(store, "reinforce", p, dofs, seed, true, 100 + 10 * seed, 1000.0 + seed);
        add_run(store, "pi2", p, dofs, seed, p == 1, 200 + 10 * seed, 2000.0 + seed + p);
      }
    }
  }
  const std::string r = report_of(store, scratch.dir);
  CHECK(r.find("## Higher-dimensional policies (the seed's section 6)") != std::string::npos);
  CHECK(r.find("| box2d | reinforce | x+y+theta (30) | 3/3, 120 | 3/3, 120 |") !=
        std::string::npos);
  CHECK(r.find("| box2d | pi2 | y+theta (20) | 3/3, 220 | 0/3, – |") != std::string::npos);
  CHECK(r.find("- box2d, reinforce: at p = 10, 6/6 distinct runs learned [0.61, 1.00] — does not "
               "agree") != std::string::npos);
  CHECK(r.find("- box2d, pi2: at p = 10, 0/6 distinct runs learned [0.00, 0.39] — agrees") !=
        std::string::npos);
  CHECK(r.find("**box2d, reinforce, section 6: \"the methods could not learn higher-dimensional "
               "parameters\"** — does not agree") != std::string::npos);
}

TEST_CASE("report: runs of one cell with identical results count once") {
  Scratch scratch;
  ResultStore store((scratch.dir / "results.sqlite").string());
  // a noise-free learner: every seed gives the same run, learned in 96 rollouts
  for (const char* dofs : {"y+theta", "x+y+theta"}) {
    for (int seed = 1; seed <= 3; ++seed) add_run(store, "fd", 10, dofs, seed, true, 96, 500.0);
  }
  const std::string r = report_of(store, scratch.dir);
  CHECK(r.find("| box2d | fd | y+theta (20) | 1/1 (×3), 96 |") != std::string::npos);
  // 2 distinct runs, not 6: [0.34, 1.00] straddles one half
  CHECK(r.find("- box2d, fd: at p = 10, 2/2 distinct runs learned [0.34, 1.00] — inconclusive") !=
        std::string::npos);
}

namespace {

// a learned run of group "dmp" or "linear" and its robustness rows: `successes` of 10
// episodes at the magnitudes 0 and 1
void add_pushed_run(ResultStore& store, const std::string& policy, const std::string& learner,
                    int seed, const std::string& theta, long long at_zero, long long at_one) {
  const std::string group = policy == "dmp" ? "dmp" : "linear";
  const std::string key = fmt::format("learn/{}/box2d/{}/{}", group, learner, seed);
  store.commit_run(
      key, "learning",
      {StoreRows{"learning_runs",
                 {{key, group, policy, std::string("box2d"), learner, static_cast<long long>(seed),
                   1LL, StoreValue{50LL}, 10LL, 1.0, theta}}}});
  const std::string pushed = fmt::format("robustness/{}/box2d/{}/{}", group, learner, seed);
  StoreRows rows{"robustness", {}};
  for (const auto& [m, k] : {std::pair{0.0, at_zero}, std::pair{1.0, at_one}}) {
    rows.rows.push_back({group, policy, std::string("box2d"), learner, static_cast<long long>(seed),
                         m, 10LL, k, 0LL});
  }
  store.commit_run(pushed, "robustness", {rows});
}

}  // namespace

TEST_CASE("report: a repeated learned policy counts once under disturbances") {
  Scratch scratch;
  ResultStore store((scratch.dir / "results.sqlite").string());
  // FD (noise-free) learns one policy for seeds 1-3, which fails every push; REINFORCE
  // learns three distinct policies, which stand every push
  for (int seed = 1; seed <= 3; ++seed) {
    add_pushed_run(store, "dmp", "fd", seed, "0.5;0.25", 10, 0);
    add_pushed_run(store, "dmp", "reinforce", seed, fmt::format("0.{};0.25", seed), 10, 10);
  }
  add_pushed_run(store, "linear_gaussian", "reinforce", 1, "1;2;3", 10, 10);

  // the CSV's view: a repeat names the first seed of its policy
  const auto same = store.query("SELECT learner, seed, same_policy_as FROM (" +
                                disturbance_rows_query("robustness") +
                                ") WHERE magnitude = 1 ORDER BY learner, grp, seed");
  REQUIRE(same.size() == 7);
  CHECK(same[0] == std::vector<std::string>{"fd", "1", "1"});
  CHECK(same[1] == std::vector<std::string>{"fd", "2", "1"});
  CHECK(same[2] == std::vector<std::string>{"fd", "3", "1"});
  CHECK(same[3] == std::vector<std::string>{"reinforce", "1", "1"});
  CHECK(same[4] == std::vector<std::string>{"reinforce", "2", "2"});
  CHECK(same[5] == std::vector<std::string>{"reinforce", "3", "3"});

  ReportInputs in;
  in.suite_path = "pushes.toml";
  in.backends = {"box2d"};
  in.seeds = {1, 2, 3};
  in.disturbances = {ReportDisturbance{"robustness", "lateral impulses", false}};
  in.figures_dir = (scratch.dir / "figures").string();
  write_report(store, in, (scratch.dir / "report.md").string());
  std::ifstream f(scratch.dir / "report.md");
  std::stringstream text;
  text << f.rdbuf();
  const std::string r = text.str();
  // 4 distinct policies of 6 runs: 30/40 at magnitude 1 (Wilson [0.60, 0.86]), never below
  // one half; counting FD three times would give 30/60 and a 50% magnitude of 1
  CHECK(r.find("| box2d | dmp | 4 (6) | 0: 40/40 [0.91, 1.00]; 1: 30/40 [0.60, 0.86] | above "
               "the grid |") != std::string::npos);
  CHECK(r.find("| box2d | linear_gaussian | 1 (1) | 0: 10/10") != std::string::npos);
}
