// The suite report's section-6 verdicts computed from stores written here (known answers),
// without running anything: the higher-dimension rule and its counting of repeated runs.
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
