// The coordinator/worker protocol of a suite over several processes, with the processes
// as threads of this one and the messages in memory (peglab/study/messenger.hpp):
// the same code paths as under mpirun, without MPI, so that they also run under the
// sanitizers (where MPI is configured out). tests/cli/mpi_test.sh runs them over MPI.

#include <doctest/doctest.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "peglab/builtin/catalog.hpp"
#include "peglab/core/errors.hpp"
#include "peglab/study/messenger.hpp"
#include "peglab/study/suite.hpp"

namespace fs = std::filesystem;
using namespace peglab;

namespace {

// Every rank's mailbox, in memory
struct Hub {
  explicit Hub(int size) : boxes(static_cast<std::size_t>(size)) {}
  std::mutex mutex;
  std::vector<std::deque<Message>> boxes;
};

class LocalMessenger final : public Messenger {
 public:
  LocalMessenger(Hub& hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return static_cast<int>(hub_.boxes.size()); }
  std::string host() const override { return "thread" + std::to_string(rank_); }
  void send(int to, int tag, const std::string& bytes) override {
    std::lock_guard<std::mutex> lock(hub_.mutex);
    hub_.boxes.at(static_cast<std::size_t>(to)).push_back({rank_, tag, bytes});
  }
  std::optional<Message> poll() override {
    std::lock_guard<std::mutex> lock(hub_.mutex);
    auto& box = hub_.boxes[static_cast<std::size_t>(rank_)];
    if (box.empty()) return std::nullopt;
    Message m = std::move(box.front());
    box.pop_front();
    return m;
  }

 private:
  Hub& hub_;
  int rank_;
};

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch folder with the CLI tests' mini suite and its experiment file
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("peglab_distributed_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* file : {"mini_suite.toml", "mini_dmp.toml"}) {
    fs::copy_file(fs::path(PEGLAB_TEST_CLI_DIR) / file, dir / file);
  }
  return dir;
}

SuiteArgs suite_args(const fs::path& dir, const std::string& file, const std::string& out) {
  SuiteArgs a;
  a.file = (dir / file).string();
  a.out = (dir / out).string();
  a.jobs = 1;
  a.python = "/bin/false";  // no figures: the CSVs are compared
  return a;
}

// Runs a suite as rank 0 plus workers (threads); returns rank 0's status. worker_file
// is the suite file the workers read (the coordinator's unless given).
int run_distributed(const Catalog& catalog, const fs::path& dir, const std::string& out,
                    int workers, const std::string& worker_file = "mini_suite.toml") {
  Hub hub(workers + 1);
  std::vector<LocalMessenger> messengers;
  for (int r = 0; r <= workers; ++r) messengers.emplace_back(hub, r);
  std::vector<int> worker_status(static_cast<std::size_t>(workers), -1);
  std::vector<std::thread> threads;
  for (int r = 1; r <= workers; ++r) {
    threads.emplace_back([&, r] {
      SuiteArgs a = suite_args(dir, worker_file, out);
      a.messenger = &messengers[static_cast<std::size_t>(r)];
      worker_status[static_cast<std::size_t>(r - 1)] = run_suite(catalog, a);
    });
  }
  SuiteArgs a = suite_args(dir, "mini_suite.toml", out);
  a.messenger = &messengers[0];
  int status = -1;
  try {
    status = run_suite(catalog, a);
  } catch (...) {
    for (std::thread& t : threads) t.join();  // every worker was told to end
    throw;
  }
  for (std::thread& t : threads) t.join();
  for (const int s : worker_status) CHECK(s == 0);
  return status;
}

}  // namespace

TEST_CASE("a suite over a coordinator and two workers gives the one-process CSVs, byte for byte") {
  const Catalog catalog = builtin_catalog();
  const fs::path dir = scratch("same");
  REQUIRE(run_suite(catalog, suite_args(dir, "mini_suite.toml", "whole")) == 0);
  REQUIRE(run_distributed(catalog, dir, "shared", 2) == 0);
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(dir / "whole" / "csv")) {
    const fs::path other = dir / "shared" / "csv" / entry.path().filename();
    REQUIRE(fs::exists(other));
    CHECK_MESSAGE(bytes_of(entry.path()) == bytes_of(other), entry.path().filename().string());
    ++compared;
  }
  CHECK(compared >= 8);
}

TEST_CASE("a worker that read other inputs is refused before any store is made") {
  const Catalog catalog = builtin_catalog();
  const fs::path dir = scratch("other");
  {
    std::ifstream in(dir / "mini_suite.toml");
    std::stringstream text;
    text << in.rdbuf();
    std::string changed = text.str();
    const auto at = changed.find("seeds = [1, 2]");
    REQUIRE(at != std::string::npos);
    changed.replace(at, 14, "seeds = [1, 3]");
    std::ofstream(dir / "other_suite.toml") << changed;
  }
  try {
    run_distributed(catalog, dir, "refused", 2, "other_suite.toml");
    FAIL("the mismatched worker was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("has other inputs than rank 0") != std::string::npos);
  }
  CHECK(!fs::exists(dir / "refused" / "results.sqlite"));
}

TEST_CASE("with one worker running two units at a time the results are the same") {
  const Catalog catalog = builtin_catalog();
  const fs::path dir = scratch("slots");
  REQUIRE(run_suite(catalog, suite_args(dir, "mini_suite.toml", "whole")) == 0);
  Hub hub(2);
  LocalMessenger coordinator(hub, 0), worker(hub, 1);
  std::thread t([&] {
    SuiteArgs a = suite_args(dir, "mini_suite.toml", "slots");
    a.messenger = &worker;
    a.jobs = 2;  // the worker's slots
    CHECK(run_suite(catalog, a) == 0);
  });
  SuiteArgs a = suite_args(dir, "mini_suite.toml", "slots");
  a.messenger = &coordinator;
  const int status = run_suite(catalog, a);
  t.join();
  REQUIRE(status == 0);
  for (const auto& entry : fs::directory_iterator(dir / "whole" / "csv")) {
    CHECK_MESSAGE(
        bytes_of(entry.path()) == bytes_of(dir / "slots" / "csv" / entry.path().filename()),
        entry.path().filename().string());
  }
}
