// The section-6 studies' report parts computed from stores written here (known answers),
// without running anything: the higher-dimension rule and its counting of repeated runs,
// and the disturbance studies' counting of repeated policies. The studies are loaded from a
// suite file as a suite loads them (peglab/study/study.hpp).
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "peglab/builtin/catalog.hpp"
#include "peglab/studies/dimensions.hpp"
#include "peglab/studies/disturbance.hpp"
#include "peglab/studies/learning.hpp"
#include "peglab/studies/tuning.hpp"
#include "peglab/study/study.hpp"

namespace fs = std::filesystem;
using namespace peglab;

namespace {

struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / fmt::format("peglab_report_test_{}", ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "linear.toml")
        << "[experiment]\npolicy = \"linear_gaussian\"\nlearner = \"reinforce\"\n[task]\n"
           "substeps = 8\nhorizon = 50\n";
  }
  ~Scratch() { fs::remove_all(dir); }
};

// The suite file's studies, loaded as a suite loads them (the learning study first)
struct Loaded {
  Catalog catalog = builtin_catalog();
  std::shared_ptr<SuiteContext> context;
  Loaded(const fs::path& dir, const std::string& tables) {
    const std::string text = fmt::format(
        "[suite]\nbackends = [\"box2d\"]\nseeds = [1, 2, 3]\n[learning.dmp]\n"
        "experiment = \"{}/mini_dmp.toml\"\nlearners = [\"pi2\", \"reinforce\", "
        "\"fd\"]\n[learning.linear]\nexperiment = \"{}\"\nlearners = "
        "[\"reinforce\"]\n{}",
        PEGLAB_TEST_CLI_DIR, (dir / "linear.toml").string(), tables);
    auto file = std::make_shared<ExperimentFile>(
        ExperimentFile::parse(text, (dir / "suite.toml").string()));
    context = std::make_shared<SuiteContext>(catalog, file, std::vector<std::string>{"box2d"},
                                             std::vector<std::uint64_t>{1, 2, 3});
    for (const StudyEntry* e : {&catalog.studies.at("learning"), &catalog.studies.at("robustness"),
                                &catalog.studies.at("dimensions")}) {
      if (auto study = e->load(*context)) context->add(e->name, std::move(study));
    }
  }
  const Study& study(const std::string& name) const {
    for (const auto& [n, s] : context->studies()) {
      if (n == name) return *s;
    }
    throw std::runtime_error("no study " + name);
  }
  // a store with every loaded study's tables
  std::unique_ptr<ResultStore> store(const fs::path& path) const {
    auto s = std::make_unique<ResultStore>(path.string());
    for (const auto& [n, study] : context->studies()) s->declare(study->tables());
    return s;
  }
  // the study's report part, its claims after it
  std::string report(const std::string& name, const ResultStore& s, const fs::path& dir) const {
    ReportWriter w((dir / "figures").string());
    study(name).report(s, w);
    std::string text = w.body();
    for (const Finding& f : w.findings()) text += f.bullet() + "\n";
    return text;
  }
};

// one dimensions row; learned runs take `rollouts` to succeed, the others none
void add_run(ResultStore& store, const std::string& learner, int bases, const std::string& dofs,
             int seed, bool learned, long long rollouts, double final_cost) {
  const std::string key =
      fmt::format("dimensions/dmp/{}/{}/box2d/{}/{}", bases, dofs, learner, seed);
  StoreRows rows("dimensions");
  rows.add({{"key", key},
            {"grp", std::string("dmp")},
            {"backend", std::string("box2d")},
            {"learner", learner},
            {"seed", static_cast<long long>(seed)},
            {"bases", static_cast<long long>(bases)},
            {"dofs", dofs},
            {"parameters", static_cast<long long>(bases * (dofs == "y+theta" ? 2 : 3))},
            {"learned", static_cast<long long>(learned)},
            {"rollouts_to_success", learned ? StoreValue{rollouts} : StoreValue{}},
            {"iterations", 10LL},
            {"final_noise_free_cost", final_cost}});
  store.commit_run(key, "dimensions", {rows});
}

const char* kDimensions =
    "[dimensions]\ngroup = \"dmp\"\nbases = [1, 10]\ndofs = [[\"y\", \"theta\"], [\"x\", \"y\", "
    "\"theta\"]]\n";

}  // namespace

TEST_CASE("report: the higher-dimension verdict pools DOF sets at the largest p") {
  Scratch scratch;
  const Loaded suite(scratch.dir, kDimensions);
  const auto store = suite.store(scratch.dir / "results.sqlite");
  // reinforce learns everywhere: 6 distinct runs at p = 10 -> Wilson [0.61, 1] > 1/2
  // pi2 learns at p = 1 only: 0/6 at p = 10 -> [0, 0.39] < 1/2
  for (const char* dofs : {"y+theta", "x+y+theta"}) {
    for (int seed = 1; seed <= 3; ++seed) {
      for (int p : {1, 10}) {
        add_run(*store, "reinforce", p, dofs, seed, true, 100 + 10 * seed, 1000.0 + seed);
        add_run(*store, "pi2", p, dofs, seed, p == 1, 200 + 10 * seed, 2000.0 + seed + p);
      }
    }
  }
  const std::string r = suite.report("dimensions", *store, scratch.dir);
  CHECK(r.find("## Higher-dimensional policies (the seed's section 6)") != std::string::npos);
  CHECK(r.find("| box2d | reinforce | x+y+theta (30) | 3/3, 120 | 3/3, 120 |") !=
        std::string::npos);
  CHECK(r.find("| box2d | pi2 | y+theta (20) | 3/3, 220 | 0/3, – |") != std::string::npos);
  CHECK(r.find("- box2d, reinforce: at p = 10, 6/6 distinct runs learned [Wilson 0.61, 1.00]") !=
        std::string::npos);
  CHECK(r.find("- box2d, pi2: at p = 10, 0/6 distinct runs learned [Wilson 0.00, 0.39]") !=
        std::string::npos);
  // exact binomial tests against one half, 1/64 each, Holm over the two learners: 1/32
  CHECK(r.find("**box2d, reinforce, section 6: \"the methods could not learn higher-dimensional "
               "parameters\"** — does not agree") != std::string::npos);
  CHECK(r.find("**box2d, pi2, section 6: \"the methods could not learn higher-dimensional "
               "parameters\"** — agrees") != std::string::npos);
  CHECK(r.find("for the claim p = 0.0312") != std::string::npos);
}

TEST_CASE("report: runs of one cell with identical results count once") {
  Scratch scratch;
  const Loaded suite(scratch.dir, kDimensions);
  const auto store = suite.store(scratch.dir / "results.sqlite");
  // a noise-free learner: every seed gives the same run, learned in 96 rollouts
  for (const char* dofs : {"y+theta", "x+y+theta"}) {
    for (int seed = 1; seed <= 3; ++seed) add_run(*store, "fd", 10, dofs, seed, true, 96, 500.0);
  }
  const std::string r = suite.report("dimensions", *store, scratch.dir);
  CHECK(r.find("| box2d | fd | y+theta (20) | 1/1 (×3), 96 |") != std::string::npos);
  // 2 distinct runs, not 6: [0.34, 1.00] straddles one half
  CHECK(r.find("- box2d, fd: at p = 10, 2/2 distinct runs learned [Wilson 0.34, 1.00]") !=
        std::string::npos);
  // 2 of 2 above one half: p = 1/4 against, which decides nothing
  CHECK(r.find("**box2d, fd, section 6: \"the methods could not learn higher-dimensional "
               "parameters\"** — inconclusive") != std::string::npos);
  // all of 2 learned: the exact binomial test against one half needs 5 runs at that rate
  // (scipy: binomtest(5, 5, 0.5, alternative="greater") = 1/32 <= 0.05, 4 of 4 gives 1/16)
  CHECK(r.find("To decide it: about 5 distinct runs at the observed effect") != std::string::npos);
}

namespace {

// a learned run of group "dmp" or "linear" and its robustness rows: `successes` of 10
// episodes at the magnitudes 0 and 1
void add_pushed_run(ResultStore& store, const std::string& policy, const std::string& learner,
                    int seed, const std::string& theta, long long at_zero, long long at_one) {
  const std::string group = policy == "dmp" ? "dmp" : "linear";
  const std::string key = fmt::format("learn/{}/box2d/{}/{}", group, learner, seed);
  StoreRows run("learning_runs");
  run.add({{"key", key},
           {"grp", group},
           {"policy", policy},
           {"backend", std::string("box2d")},
           {"learner", learner},
           {"seed", static_cast<long long>(seed)},
           {"learned", 1LL},
           {"rollouts_to_success", 50LL},
           {"iterations", 10LL},
           {"final_noise_free_cost", 1.0},
           {"theta", theta}});
  store.commit_run(key, "learning", {run});
  StoreRows rows("robustness");
  for (const auto& [m, k] : {std::pair{0.0, at_zero}, std::pair{1.0, at_one}}) {
    rows.add({{"grp", group},
              {"policy", policy},
              {"backend", std::string("box2d")},
              {"learner", learner},
              {"seed", static_cast<long long>(seed)},
              {"magnitude", m},
              {"samples", 10LL},
              {"successes", k},
              {"diverged", 0LL}});
  }
  store.commit_run(fmt::format("robustness/{}/box2d/{}/{}", group, learner, seed), "robustness",
                   {rows});
}

}  // namespace

TEST_CASE("report: a repeated learned policy counts once under disturbances") {
  Scratch scratch;
  const Loaded suite(scratch.dir,
                     "[robustness]\ngroups = [\"dmp\", \"linear\"]\nmagnitudes = [0, 1]\n"
                     "direction = \"lateral\"\nsamples = 10\n");
  const auto store = suite.store(scratch.dir / "results.sqlite");
  // FD (noise-free) learns one policy for seeds 1-3, which fails every push; REINFORCE
  // learns three distinct policies, which stand every push
  for (int seed = 1; seed <= 3; ++seed) {
    add_pushed_run(*store, "dmp", "fd", seed, "0.5;0.25", 10, 0);
    add_pushed_run(*store, "dmp", "reinforce", seed, fmt::format("0.{};0.25", seed), 10, 10);
  }
  add_pushed_run(*store, "linear_gaussian", "reinforce", 1, "1;2;3", 10, 10);

  // the CSV's view: a repeat names the first seed of its policy
  suite.study("robustness").export_csv(*store, scratch.dir);
  std::ifstream csv(scratch.dir / "robustness.csv");
  std::string header, line;
  std::getline(csv, header);
  CHECK(header ==
        "group,policy,backend,learner,seed,magnitude,samples,successes,diverged,"
        "same_policy_as");
  std::vector<std::string> fd_rows;
  while (std::getline(csv, line)) {
    if (line.find(",fd,") != std::string::npos && line.find(",1,10,0,0,") != std::string::npos) {
      fd_rows.push_back(line);
    }
  }
  CHECK(fd_rows == std::vector<std::string>{"dmp,dmp,box2d,fd,1,1,10,0,0,1",
                                            "dmp,dmp,box2d,fd,2,1,10,0,0,1",
                                            "dmp,dmp,box2d,fd,3,1,10,0,0,1"});
  // 4 distinct policies of 6 runs: 30/40 at magnitude 1 (Wilson [0.60, 0.86]), never below
  // one half; counting FD three times would give 30/60 and a 50% magnitude of 1
  const std::string r = suite.report("robustness", *store, scratch.dir);
  CHECK(r.find("| box2d | dmp | 4 (6) | 0: 40/40 [0.91, 1.00]; 1: 30/40 [0.60, 0.86] | above "
               "the grid |") != std::string::npos);
  CHECK(r.find("| box2d | linear_gaussian | 1 (1) | 0: 10/10") != std::string::npos);
  // and the pooled curve in the summary the figure draws
  std::ifstream summary(scratch.dir / "robustness_summary.csv");
  std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  CHECK(text.find("box2d,dmp,1,4,6,30,40,0.75,") != std::string::npos);
}

namespace {

// a learning run of group "dmp": learned after `rollouts` (or not, censored there), with
// one iteration row at its end
void add_learning_run(ResultStore& store, const std::string& learner, int seed, bool learned,
                      long long rollouts, const std::string& theta) {
  const std::string key = fmt::format("learn/dmp/box2d/{}/{}", learner, seed);
  const NamedValues who = {{"key", key},
                           {"grp", std::string("dmp")},
                           {"policy", std::string("dmp")},
                           {"backend", std::string("box2d")},
                           {"learner", learner},
                           {"seed", static_cast<long long>(seed)}};
  StoreRows run("learning_runs"), iteration("learning_iterations");
  NamedValues r = who;
  r.insert(r.end(), {{"learned", static_cast<long long>(learned)},
                     {"rollouts_to_success", learned ? StoreValue{rollouts} : StoreValue{}},
                     {"iterations", 10LL},
                     {"final_noise_free_cost", 1000.0},
                     {"theta", theta}});
  run.add(r);
  NamedValues i = who;
  i.insert(i.end(), {{"iteration", 10LL},
                     {"rollouts", rollouts},
                     {"batch_mean_cost", 1000.0},
                     {"noise_free_cost", 1000.0},
                     {"success", static_cast<long long>(learned)},
                     {"excluded", 0LL}});
  iteration.add(i);
  store.commit_run(key, "learning", {iteration, run});
}

struct SeedClaims : Loaded {
  explicit SeedClaims(const fs::path& dir) : Loaded(dir, "") {
    if (auto study = catalog.studies.at("seed_claims").load(*context)) {
      context->add("seed_claims", std::move(study));
    }
  }
};

const char* kOrdering =
    "DMP: \"REINFORCE outperformed PI² which outperformed Finite Differences\"** — ";

}  // namespace

TEST_CASE("report: tied learners leave the ordering claim inconclusive") {
  Scratch scratch;
  const SeedClaims suite(scratch.dir);
  const auto store = suite.store(scratch.dir / "results.sqlite");
  // every learner learns every seed after 100 rollouts; FD repeats one run
  for (int seed = 1; seed <= 3; ++seed) {
    add_learning_run(*store, "fd", seed, true, 100, "0.5;0");
    add_learning_run(*store, "reinforce", seed, true, 100, fmt::format("0.{};1", seed));
    add_learning_run(*store, "pi2", seed, true, 100, fmt::format("0.{};2", seed));
  }
  const std::string r = suite.report("seed_claims", *store, scratch.dir);
  CHECK(r.find(std::string(kOrdering) + "inconclusive") != std::string::npos);
  // the rule is on the line, and a tie decides nothing either way
  CHECK(r.find("log-rank") != std::string::npos);
  CHECK(r.find("for the claim p = 1, against it p = 1") != std::string::npos);
  CHECK(r.find("FD 3 seeds (one distinct run)") != std::string::npos);
  // and no line claims that some number of seeds would decide a tie
  CHECK(r.find("To decide it: about") == std::string::npos);
}

TEST_CASE("report: the ordering claim is decided against when the data say so") {
  Scratch scratch;
  const SeedClaims suite(scratch.dir);
  const auto store = suite.store(scratch.dir / "results.sqlite");
  // FD learns at 96 for every seed; PI² after it on all 8 seeds: the sign test against
  // FD's constant gives 1/256 for "FD sooner", x2 (Bonferroni over the two parts) = 1/128
  for (int seed = 1; seed <= 8; ++seed) {
    add_learning_run(*store, "fd", seed, true, 96, "0.5;0");
    add_learning_run(*store, "reinforce", seed, true, 100 + seed, fmt::format("0.{};1", seed));
    add_learning_run(*store, "pi2", seed, true, 400 + seed, fmt::format("0.{};2", seed));
  }
  const std::string r = suite.report("seed_claims", *store, scratch.dir);
  CHECK(r.find(std::string(kOrdering) + "does not agree") != std::string::npos);
  CHECK(r.find("against it p = 0.00781") != std::string::npos);
}

namespace {

// one phase-1 run of the tuning study: pi2 on group dmp at the index-th value
void add_tuning_run(ResultStore& store, std::size_t index, int seed, bool learned,
                    long long rollouts, double final_cost) {
  const std::string key = fmt::format("tuning/tune/dmp/box2d/pi2/{}/{}", index, seed);
  StoreRows rows("tuning_runs");
  rows.add({{"key", key},
            {"grp", std::string("dmp")},
            {"policy", std::string("dmp")},
            {"backend", std::string("box2d")},
            {"learner", std::string("pi2")},
            {"seed", static_cast<long long>(seed)},
            {"phase", std::string("tune")},
            {"setting", std::string("policy.variance")},
            {"value_index", static_cast<long long>(index)},
            {"value", 0.0},
            {"budget", 100LL},
            {"learned", static_cast<long long>(learned)},
            {"rollouts_to_success", learned ? StoreValue{rollouts} : StoreValue{}},
            {"iterations", 10LL},
            {"final_noise_free_cost", final_cost}});
  store.commit_run(key, "tuning", {rows});
}

struct Tuned : Loaded {
  explicit Tuned(const fs::path& dir)
      : Loaded(dir,
               "[tuning]\ngroups = [\"dmp\"]\nseeds = [7, 8]\n[tuning.pi2]\nset = "
               "\"policy.variance\"\nvalues = [0.001, 0.01, 0.1]\n") {
    context->add("tuning", catalog.studies.at("tuning").load(*context));
  }
};

}  // namespace

TEST_CASE("tuning: the most tuning seeds learned, then the fewest rollouts, decide") {
  Scratch scratch;
  const Tuned suite(scratch.dir);
  const auto store = suite.store(scratch.dir / "results.sqlite");
  const auto& study = dynamic_cast<const TuningStudy&>(suite.study("tuning"));
  const LearningGroup& dmp = *suite.context->find<LearningStudy>("learning")->group("dmp");
  const TuningGrid& grid = study.grids().front();
  // value 0: 1 of 2 learned quickly; value 1: 2 of 2 in 60 and 80; value 2: 2 of 2 in 20, 100
  add_tuning_run(*store, 0, 7, true, 10, 5.0);
  TuningChoice c = study.choice(*store, dmp, "box2d", grid);
  CHECK_FALSE(c.complete);  // a grid half run chooses nothing
  add_tuning_run(*store, 0, 8, false, 0, 9.0);
  add_tuning_run(*store, 1, 7, true, 60, 5.0);
  add_tuning_run(*store, 1, 8, true, 80, 5.0);
  add_tuning_run(*store, 2, 7, true, 20, 5.0);
  add_tuning_run(*store, 2, 8, true, 100, 5.0);
  c = study.choice(*store, dmp, "box2d", grid);
  CHECK(c.complete);
  CHECK(c.learned == std::vector<int>{1, 2, 2});
  // a run that did not learn counts its budget: value 0 averages (10 + 100) / 2
  CHECK(c.mean_rollouts == std::vector<double>{55.0, 70.0, 60.0});
  CHECK(c.index == 2);  // most learned (1 and 2 tie), then the fewer rollouts on average
}

TEST_CASE("decide_family: Holm over the family, a contradiction wins, a tie never decides") {
  const auto finding = [](double p_for, double p_against) {
    Finding f;
    f.claim = "c";
    f.engine = "e";
    f.p_for = p_for;
    f.p_against = p_against;
    return f;
  };
  std::vector<Finding> family = {finding(0.01, 1),      finding(0.02, 1),
                                 finding(0.04, 1),      finding(1, 1),
                                 finding(0.001, 0.001), finding(std::nan(""), std::nan(""))};
  decide_family(family);
  // Holm over the 5 tested: p for 0.001, 0.01, 0.02, 0.04, 1 -> 0.005, 0.04, 0.06, 0.08, 1
  CHECK(family[0].p_for_adjusted == doctest::Approx(0.04));
  CHECK(family[0].verdict == "agrees");
  CHECK(family[1].verdict == "inconclusive");  // 0.06 after the adjustment
  CHECK(family[2].verdict == "inconclusive");
  CHECK(family[3].verdict == "inconclusive");    // a tie: p = 1 both ways
  CHECK(family[4].verdict == "does not agree");  // significant both ways: against wins
  CHECK(family[5].verdict == "no estimate");
  CHECK(family[0].family_size == 5);
  CHECK(family[0].bullet().find("Holm over the 5 engines and groups") != std::string::npos);
}
