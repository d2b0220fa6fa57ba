// A suite over several processes (`mpirun -n N peglab suite FILE --out DIR`): rank 0 is the
// coordinator — the only process that opens DIR, it hands out units largest expected
// cost first and commits each result as it arrives — and every other rank is a worker
// that builds the same plan from the same files and runs the units it is sent.
//
// Protocol (tags below): each worker sends HELLO (its suite digest, slots, host); the
// coordinator refuses a worker whose digest differs from its own. Then WORK(key) →
// RESULT(key, id, seconds, rows) until the phase is done. Phase 2 is built from phase 1's
// results: the coordinator sends PHASE with a snapshot of its store, from which each worker
// plans phase 2 exactly as the coordinator did.
// STOP ends a worker; INTERRUPT makes its running units return early (Ctrl-C).
//
// Deadlock freedom with blocking sends: a worker's main thread only sends RESULT, HELLO
// or FAILED, and the coordinator polls between its own sends; the coordinator sends a
// large message (PHASE) only when no unit is out, so no worker is sending then.

#include <fmt/format.h>

#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "distributed_suite.hpp"
#include "peglab/core/errors.hpp"

namespace peglab::suite_detail {
namespace {

enum Tag : int {
  kHello = 1,
  kResult = 2,
  kFailed = 3,  // a worker could not start (its message; kind 2 = input error)
  kWork = 10,
  kPhase = 11,
  kStop = 12,
  kInterrupt = 13,
};

// ---- bytes ---------------------------------------------------------------------------

class Writer {
 public:
  void u64(std::uint64_t v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void f64(double v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }  // exact
  void text(const std::string& s) {
    u64(s.size());
    bytes_ += s;
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, int from) : bytes_(bytes), from_(from) {}
  std::uint64_t u64() {
    std::uint64_t v = 0;
    std::memcpy(&v, take(sizeof v), sizeof v);
    return v;
  }
  double f64() {
    double v = 0;
    std::memcpy(&v, take(sizeof v), sizeof v);
    return v;
  }
  std::string text() {
    const std::uint64_t n = u64();
    if (n > bytes_.size()) bad();
    return {take(static_cast<std::size_t>(n)), static_cast<std::size_t>(n)};
  }

 private:
  const char* take(std::size_t n) {
    if (bytes_.size() - at_ < n) bad();
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  [[noreturn]] void bad() const {
    throw RunError(fmt::format("a malformed message from rank {} (another peglab binary?)", from_));
  }
  const std::string& bytes_;
  int from_;
  std::size_t at_ = 0;
};

struct UnitResult {
  std::string key, id, error;
  double seconds = 0.0;
  bool stopped = false;  // interrupted: no rows, nothing to commit
  std::vector<StoreRows> rows;
};

std::string encode(const UnitResult& r) {
  Writer w;
  w.text(r.key);
  w.text(r.id);
  w.text(r.error);
  w.f64(r.seconds);
  w.u64(r.stopped ? 1 : 0);
  w.u64(r.rows.size());
  for (const StoreRows& t : r.rows) {
    w.text(t.table);
    w.u64(t.columns.size());
    for (const std::string& c : t.columns) w.text(c);
    w.u64(t.rows.size());
    for (const StoreRow& row : t.rows) {
      w.u64(row.size());
      for (const StoreValue& v : row) {
        w.u64(v.index());
        if (const auto* i = std::get_if<long long>(&v)) w.u64(static_cast<std::uint64_t>(*i));
        if (const auto* d = std::get_if<double>(&v)) w.f64(*d);
        if (const auto* s = std::get_if<std::string>(&v)) w.text(*s);
      }
    }
  }
  return w.take();
}

UnitResult decode(const std::string& bytes, int from) {
  Reader in(bytes, from);
  UnitResult r;
  r.key = in.text();
  r.id = in.text();
  r.error = in.text();
  r.seconds = in.f64();
  r.stopped = in.u64() != 0;
  const std::uint64_t tables = in.u64();
  for (std::uint64_t t = 0; t < tables; ++t) {
    StoreRows rows(in.text());
    const std::uint64_t columns_named = in.u64();
    if (columns_named > bytes.size())
      throw RunError(fmt::format("a malformed result from rank {}", from));
    for (std::uint64_t c = 0; c < columns_named; ++c) rows.columns.push_back(in.text());
    const std::uint64_t n = in.u64();
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::uint64_t columns = in.u64();
      StoreRow row;
      for (std::uint64_t c = 0; c < columns; ++c) {
        switch (in.u64()) {
          case 0:
            row.emplace_back();
            break;
          case 1:
            row.emplace_back(static_cast<long long>(in.u64()));
            break;
          case 2:
            row.emplace_back(in.f64());
            break;
          case 3:
            row.emplace_back(in.text());
            break;
          default:
            throw RunError(fmt::format("a malformed result from rank {}", from));
        }
      }
      rows.rows.push_back(std::move(row));
    }
    r.rows.push_back(std::move(rows));
  }
  return r;
}

void pause_briefly() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }

// PEGLAB_TEST_WORKER_DIE_AFTER=N (tests only): rank 1 SIGKILLs itself when its N-th unit
// has run, before sending the result, as a node that dies mid-suite would
long worker_die_after() {
  const char* v = std::getenv("PEGLAB_TEST_WORKER_DIE_AFTER");
  return v ? std::atol(v) : 0L;
}

// A worker's threads: `slots` units at a time from a queue, results to the main thread
// (only the main thread talks MPI).
class UnitPool {
 public:
  explicit UnitPool(int slots) {
    for (int i = 0; i < slots; ++i) threads_.emplace_back([this] { serve(); });
  }
  ~UnitPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  UnitPool(const UnitPool&) = delete;
  UnitPool& operator=(const UnitPool&) = delete;

  void submit(const PlannedUnit* unit) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(unit);
      ++busy_;
    }
    wake_.notify_one();
  }
  std::optional<UnitResult> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (results_.empty()) return std::nullopt;
    UnitResult r = std::move(results_.front());
    results_.pop_front();
    --busy_;
    return r;
  }
  bool idle() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return busy_ == 0;
  }

 private:
  void serve() {
    for (;;) {
      const PlannedUnit* unit = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return quit_ || !queue_.empty(); });
        if (queue_.empty()) return;
        unit = queue_.front();
        queue_.pop_front();
      }
      UnitResult r;
      r.key = unit->key();
      r.id = unit->id;
      const auto began = std::chrono::steady_clock::now();
      try {
        r.rows = unit->unit.run();
        r.stopped = g_stop.load() && r.rows.empty();
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      std::lock_guard<std::mutex> lock(mutex_);
      results_.push_back(std::move(r));
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<const PlannedUnit*> queue_;
  std::deque<UnitResult> results_;
  long busy_ = 0;  // submitted and not yet taken
  bool quit_ = false;
  std::vector<std::thread> threads_;
};

std::map<std::string, const PlannedUnit*> by_key(const std::vector<PlannedUnit>& units) {
  std::map<std::string, const PlannedUnit*> map;
  for (const PlannedUnit& u : units) map.emplace(u.key(), &u);
  return map;
}

}  // namespace

// ---- the coordinator (rank 0) --------------------------------------------------------

namespace {
// STOP sent in this run: a worker that has ended gets no more messages
bool g_workers_stopped = false;
}  // namespace

void arm_stop_workers() { g_workers_stopped = false; }

Coordinator::Coordinator(Messenger& messenger) : messenger_(messenger) {
  arm_stop_workers();  // a new run: its workers have not been told to end
  slots_.assign(static_cast<std::size_t>(messenger.size()), 0);
  out_.assign(static_cast<std::size_t>(messenger.size()), 0);
  hosts_.assign(static_cast<std::size_t>(messenger.size()), "");
}

Coordinator::~Coordinator() {
  try {
    release();
  } catch (...) {
    // the process is ending on another error; mpirun reaps what is left
  }
}

std::string Coordinator::rank_name(int rank) const {
  const std::string& host = hosts_[static_cast<std::size_t>(rank)];
  return host.empty() ? fmt::format("rank {}", rank) : fmt::format("rank {} on {}", rank, host);
}

void Coordinator::start(const std::string& digest) {
  int greeted = 0;
  while (greeted < messenger_.size() - 1) {
    const std::optional<Message> m = messenger_.poll();
    if (!m) {
      pause_briefly();
      continue;
    }
    Reader in(m->bytes, m->from);
    if (m->tag == kFailed) {
      const bool input = in.u64() == 2;
      const std::string text = fmt::format("rank {}: {}", m->from, in.text());
      if (input) throw InputError(text);
      throw RunError(text);
    }
    if (m->tag != kHello) throw RunError(fmt::format("rank {} spoke out of turn", m->from));
    const std::string theirs = in.text();
    const auto slots = static_cast<int>(in.u64());
    hosts_[static_cast<std::size_t>(m->from)] = in.text();
    if (theirs != digest) {
      throw InputError(fmt::format(
          "{} has other inputs than rank 0 on {} (suite digest {} vs {}): its suite file, an "
          "experiment file, a plugin or its peglab version differs; give every node the same "
          "files and binary",
          rank_name(m->from), messenger_.host(), theirs.substr(0, 12), digest.substr(0, 12)));
    }
    slots_[static_cast<std::size_t>(m->from)] = std::max(1, slots);
    ++greeted;
  }
  started_ = true;
}

bool Coordinator::run(std::vector<PlannedUnit>& units, ResultStore& store, const std::string& phase,
                      long& done, long total, std::chrono::steady_clock::time_point start) {
  // largest expected cost first (ties: the suite's order), so the long runs do not start last
  std::vector<std::size_t> order(units.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return units[a].unit.expected_cost > units[b].unit.expected_cost;
  });
  const std::map<std::string, const PlannedUnit*> index = by_key(units);
  std::size_t next = 0;
  long in_flight = 0;
  bool interrupted_sent = false;
  std::string failure;
  for (;;) {
    const bool stopping = g_stop.load() || !failure.empty();
    if (stopping && !interrupted_sent) {
      for (int r = 1; r < messenger_.size(); ++r) messenger_.send(r, kInterrupt, "");
      interrupted_sent = true;
    }
    for (int r = 1; r < messenger_.size() && !stopping && next < order.size(); ++r) {
      const auto w = static_cast<std::size_t>(r);
      while (out_[w] < slots_[w] && next < order.size()) {
        messenger_.send(r, kWork, units[order[next++]].key());
        ++out_[w];
        ++in_flight;
      }
    }
    if (in_flight == 0 && (stopping || next == order.size())) break;
    std::optional<Message> m = messenger_.poll();
    if (!m) {
      pause_briefly();
      continue;
    }
    const auto busy_from = std::chrono::steady_clock::now();
    if (m->tag != kResult) {
      throw RunError(
          fmt::format("{} sent an unexpected message (tag {})", rank_name(m->from), m->tag));
    }
    --out_[static_cast<std::size_t>(m->from)];
    --in_flight;
    UnitResult r = decode(m->bytes, m->from);
    const auto it = index.find(r.key);
    if (it == index.end() || it->second->id != r.id) {
      throw RunError(
          fmt::format("{} returned unit '{}' with id {}, which this suite does not "
                      "have: its plan differs from rank 0's",
                      rank_name(m->from), r.key, r.id.substr(0, 12)));
    }
    if (!r.error.empty()) {
      if (failure.empty())
        failure = fmt::format("{} (run {} on {})", r.error, r.key, rank_name(m->from));
      continue;
    }
    if (r.stopped) continue;
    store.commit_run(r.key, it->second->unit.kind, r.rows, r.id, it->second->phase, r.seconds,
                     it->second->unit.expected_cost);
    ++done;
    ++units_committed_;
    print_progress(done, total, r.key, phase, start, ", " + rank_name(m->from));
    busy_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - busy_from).count();
  }
  if (!failure.empty()) throw RunError(failure);
  return !g_stop.load();
}

void Coordinator::next_phase(const ResultStore& store) {
  const std::string snapshot = store.snapshot();
  for (int r = 1; r < messenger_.size(); ++r) messenger_.send(r, kPhase, snapshot);
}

void stop_workers(Messenger& messenger) {
  if (g_workers_stopped || messenger.rank() != 0) return;
  g_workers_stopped = true;
  for (int r = 1; r < messenger.size(); ++r) messenger.send(r, kStop, "");
}

void Coordinator::release() {
  if (released_) return;
  released_ = true;
  stop_workers(messenger_);
  if (started_ && units_committed_ > 0) {
    fmt::print(
        "coordinator: {} units committed, {:.2f} ms each to receive, check, commit and "
        "hand out the next\n",
        units_committed_, 1e3 * busy_seconds_ / static_cast<double>(units_committed_));
  }
}

// ---- a worker (every other rank) -----------------------------------------------------

namespace {

// A worker's start: the suite loaded and planned, HELLO sent (or FAILED with why not)
std::optional<SuiteSpec> start_worker(const Catalog& catalog, const SuiteArgs& args,
                                      Messenger& messenger, std::vector<PlannedUnit>& units) {
  const auto fail = [&](int kind, const std::string& text) {
    Writer w;
    w.u64(static_cast<std::uint64_t>(kind));
    w.text(text);
    messenger.send(0, kFailed, w.take());
  };
  std::optional<SuiteSpec> spec;
  try {
    if (!args.worker_failure.empty()) {
      fail(args.worker_failure_is_input ? 2 : 1, args.worker_failure);
    } else {
      spec = load_suite(catalog, args.file);
      units = plan_independent(*spec);
    }
  } catch (const InputError& e) {
    fail(2, e.what());
  } catch (const std::exception& e) {
    fail(1, e.what());
  }
  if (spec) {
    Writer hello;
    hello.text(suite_digest(*spec));
    hello.u64(static_cast<std::uint64_t>(std::max(1, args.jobs)));
    hello.text(messenger.host());
    messenger.send(0, kHello, hello.take());
  }
  return spec;
}

// What the coordinator sends a worker: work, an interrupt, phase 2's store, or the end
class WorkerLoop {
 public:
  WorkerLoop(const SuiteSpec* spec, Messenger& messenger, std::vector<PlannedUnit> units, int slots)
      : spec_(spec), messenger_(messenger), units_(std::move(units)), pool_(slots) {
    index_ = by_key(units_);
  }
  // Until STOP: returns when told to end
  void run() {
    const long die_after = messenger_.rank() == 1 ? worker_die_after() : 0;
    long ran = 0;
    for (bool stop = false; !stop;) {
      bool busy = false;
      while (std::optional<Message> m = messenger_.poll()) {
        busy = true;
        if (m->tag == kStop) {
          stop = true;
          break;
        }
        handle(*m);
      }
      while (std::optional<UnitResult> r = pool_.take()) {
        busy = true;
        if (die_after > 0 && ++ran >= die_after) std::raise(SIGKILL);  // test hook
        messenger_.send(0, kResult, encode(*r));
      }
      if (!busy) pause_briefly();
    }
    if (!pool_.idle()) g_stop.store(true);  // stopped with units running: end them early
  }

 private:
  void handle(const Message& m) {
    if (m.tag == kInterrupt) {
      g_stop.store(true);
    } else if (m.tag == kWork) {
      const auto it = index_.find(m.bytes);
      if (it != index_.end()) return pool_.submit(it->second);
      UnitResult r;
      r.key = m.bytes;
      r.error = fmt::format("rank {} has no unit '{}'", messenger_.rank(), m.bytes);
      messenger_.send(0, kResult, encode(r));
    } else if (m.tag == kPhase) {
      if (!pool_.idle()) {
        throw RunError("the coordinator began phase 2 while this worker had a unit out");
      }
      phase1_ = ResultStore::from_snapshot(m.bytes);  // the coordinator's results
      units_ = plan_dependent(*spec_, *phase1_, {});
      index_ = by_key(units_);
    }
  }
  const SuiteSpec* spec_;
  Messenger& messenger_;
  std::vector<PlannedUnit> units_;
  std::map<std::string, const PlannedUnit*> index_;
  std::unique_ptr<ResultStore> phase1_;
  UnitPool pool_;  // last: its threads end before the units they run
};

}  // namespace

int serve_suite(const Catalog& catalog, const SuiteArgs& args, Messenger& messenger) {
  std::vector<PlannedUnit> units;
  const std::optional<SuiteSpec> spec = start_worker(catalog, args, messenger, units);
  g_stop.store(false);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  {
    WorkerLoop loop(spec ? &*spec : nullptr, messenger, std::move(units), std::max(1, args.jobs));
    loop.run();
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return spec ? 0 : 2;
}

}  // namespace peglab::suite_detail
