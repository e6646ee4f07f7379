#include "fdaqc/mpi/engine.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"

#ifdef FDAQC_HAVE_MPI
#include <mpi.h>

#include <nlohmann/json.hpp>

#include "fdaqc/core/record_io.h"
#endif

namespace fdaqc::mpi {

namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : -1;
}

Session* g_session = nullptr;

// A launcher (mpirun, or srun --mpi=pmix/pmi2) started this process as a rank.
bool started_as_rank() {
  return env_int("OMPI_COMM_WORLD_RANK") >= 0 || env_int("PMIX_RANK") >= 0 ||
         env_int("PMI_RANK") >= 0;
}

}  // namespace

#ifndef FDAQC_HAVE_MPI

namespace {

// The ranks the launcher started, as far as the environment says (PMIx alone does not say:
// then "more than one" is assumed, which only matters to a build without MPI).
int launched_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (env_int(name) > 0) return env_int(name);
  return started_as_rank() ? 2 : 1;
}

}  // namespace

bool built_with_mpi() { return false; }

Session::Session(int*, char***) {
  size_ = launched_ranks();
  g_session = this;
}

Session::~Session() { g_session = nullptr; }

Session* Session::current() { return g_session; }

PairEngine& Session::coordinator() {
  throw ConfigError(
      "this fdaqc was built without MPI (cmake -DFDAQC_WITH_MPI=ON, Debian "
      "package libopenmpi-dev)");
}

void serve_analyze(const LoadedConfig&, const ResolvedPipeline&, int) {
  throw ConfigError("this fdaqc was built without MPI and cannot serve pairs to rank 0");
}

#else

bool built_with_mpi() { return true; }

namespace {

// Message tags. Rank r ≠ 0 asks with kRequest for every idle thread; rank 0 answers each with
// kWork (a source and its targets) or kNone (nothing left). Records go to rank 0 as kResult
// (one journal line each); kDone is a rank's last message. kError carries why a rank cannot go
// on; rank 0 then sends kStop to every rank still working, and each answers with kDone.
enum Tag : int { kRequest = 1, kWork, kNone, kResult, kDone, kError, kStop };

// Every wait polls with a short sleep: Open MPI's blocking calls spin, which would take a core
// from the threads that compute (2 cores run 2 ranks × 1 thread). 1 ms is nothing against a
// source (tens of maps of ~10 ms or more).
constexpr auto kPoll = std::chrono::milliseconds(1);

bool g_started = false;  // this rank has taken part in start_together()

// Every rank calls this exactly once: when it is ready to compute (ok) or when it gives up
// before (its error, --help, a refused config). All go on only if all are ready.
bool start_together(bool ok) {
  g_started = true;
  int mine = ok ? 1 : 0, all = 0;
  MPI_Request request;
  MPI_Iallreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(kPoll);
  }
  return all == 1;
}

void send(int to, Tag tag, const std::vector<int>& ints) {
  int none = 0;
  MPI_Send(ints.empty() ? &none : ints.data(), static_cast<int>(ints.size()), MPI_INT, to, tag,
           MPI_COMM_WORLD);
}

void send(int to, Tag tag, const std::string& text) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::vector<int> receive_ints(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_INT, &count);
  std::vector<int> v(static_cast<size_t>(count) + 1);  // + 1: never a null buffer
  MPI_Recv(v.data(), count, MPI_INT, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  v.resize(static_cast<size_t>(count));
  return v;
}

std::string receive_text(const MPI_Status& probed) {
  int count = 0;
  MPI_Get_count(&probed, MPI_CHAR, &count);
  std::string s(static_cast<size_t>(count) + 1, '\0');
  MPI_Recv(s.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  s.resize(static_cast<size_t>(count));
  return s;
}

// The next message from `from` (MPI_ANY_SOURCE: anyone), if one is there.
bool probe(int from, MPI_Status& status) {
  int flag = 0;
  MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  return flag != 0;
}

std::string what(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown error";
  }
}

// Rank 0: sources go to whoever asks first, rank 0's own threads included; records are passed
// to `accept` on this (the main) thread only, as they arrive.
class Coordinator final : public PairEngine {
 public:
  explicit Coordinator(int ranks) : ranks_(ranks) {}

  void run(const std::vector<SourceWork>& work, const PairMapper& mapper, int threads,
           const std::function<void(const PairRecord&)>& accept) override {
    counts_.assign(static_cast<size_t>(ranks_), 0);
    if (!start_together(true))
      throw Error(
          "another rank of the MPI job failed before the pairs started (its message "
          "is above); nothing was computed");
    std::mutex mutex;
    size_t next = 0;
    std::deque<PairRecord> outbox;
    std::exception_ptr local_error;
    std::atomic<bool> stop{false};
    auto take = [&]() -> const SourceWork* {
      std::lock_guard<std::mutex> lock(mutex);
      return next < work.size() ? &work[next++] : nullptr;
    };
    const int local_threads = std::max(1, threads);
    int running = local_threads;
    std::vector<std::thread> pool;
    for (int t = 0; t < local_threads; ++t)
      pool.emplace_back([&] {
        try {
          while (const SourceWork* w = stop ? nullptr : take())
            mapper.map_source(
                *w,
                [&](const PairRecord& r) {
                  std::lock_guard<std::mutex> lock(mutex);
                  outbox.push_back(r);
                },
                &stop);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!local_error) local_error = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mutex);
        --running;
      });
    std::vector<bool> finished(static_cast<size_t>(ranks_), false);
    finished[0] = true;
    int ranks_left = ranks_ - 1;
    const std::vector<std::string> metric_names = mapper.pipeline().metric_names();
    try {
      for (;;) {
        std::deque<PairRecord> arrived;
        int still_running = 0;
        std::exception_ptr error;
        {
          std::lock_guard<std::mutex> lock(mutex);
          arrived.swap(outbox);
          still_running = running;
          error = local_error;
        }
        bool busy = !arrived.empty();
        for (const PairRecord& r : arrived) {
          accept(r);
          ++counts_[0];
        }
        if (error) throw Error("MPI rank 0: " + what(error));
        MPI_Status status;
        if (probe(MPI_ANY_SOURCE, status)) {
          busy = true;
          const int from = status.MPI_SOURCE;
          switch (status.MPI_TAG) {
            case kRequest: {
              receive_ints(status);
              const SourceWork* w = stop ? nullptr : take();
              if (!w) {
                send(from, kNone, std::vector<int>{});
                break;
              }
              std::vector<int> message{w->source};
              message.insert(message.end(), w->targets.begin(), w->targets.end());
              send(from, kWork, message);
              break;
            }
            case kResult:
              accept(record_from_json<PairRecord>(nlohmann::json::parse(receive_text(status)),
                                                  metric_names));
              ++counts_[static_cast<size_t>(from)];
              break;
            case kDone:
              receive_ints(status);
              finished[static_cast<size_t>(from)] = true;
              --ranks_left;
              break;
            case kError:
              throw Error("MPI rank " + std::to_string(from) + ": " + receive_text(status));
            default:
              receive_ints(status);
              throw Error("MPI rank " + std::to_string(from) + " sent an unexpected message (tag " +
                          std::to_string(status.MPI_TAG) + ")");
          }
        }
        if (still_running == 0 && ranks_left == 0 && !busy) break;
        if (!busy) std::this_thread::sleep_for(kPoll);
      }
    } catch (...) {
      stop = true;
      {
        std::lock_guard<std::mutex> lock(mutex);
        next = work.size();
      }
      stop_ranks(finished);
      for (auto& t : pool) t.join();
      throw;
    }
    for (auto& t : pool) t.join();
  }

  std::vector<long> pairs_per_process() const override { return counts_; }

 private:
  // Tells every rank still working to stop and waits for each to confirm (kDone), dropping what
  // they send meanwhile, so no rank is left blocked when rank 0 reports the failure.
  static void stop_ranks(std::vector<bool>& finished) {
    int left = 0;
    for (size_t r = 1; r < finished.size(); ++r)
      if (!finished[r]) {
        send(static_cast<int>(r), kStop, std::vector<int>{});
        ++left;
      }
    while (left > 0) {
      MPI_Status status;
      if (!probe(MPI_ANY_SOURCE, status)) {
        std::this_thread::sleep_for(kPoll);
        continue;
      }
      const bool done = status.MPI_TAG == kDone;
      if (status.MPI_TAG == kResult || status.MPI_TAG == kError)
        receive_text(status);
      else
        receive_ints(status);
      if (done && !finished[static_cast<size_t>(status.MPI_SOURCE)]) {
        finished[static_cast<size_t>(status.MPI_SOURCE)] = true;
        --left;
      }
    }
  }

  int ranks_;
  std::vector<long> counts_;
};

// A rank ≠ 0: `threads` threads compute the sources rank 0 hands out; the main thread does all
// the MPI calls (MPI_THREAD_FUNNELED).
void serve(const PairMapper& mapper, int threads, int rank) {
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<SourceWork> queue;
  std::vector<std::string> outbox;  // journal lines
  bool no_more = false;
  int waiting = 0, running = std::max(1, threads);
  std::exception_ptr error;
  std::atomic<bool> stop{false};
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t)
    pool.emplace_back([&] {
      try {
        for (;;) {
          SourceWork w;
          {
            std::unique_lock<std::mutex> lock(mutex);
            ++waiting;
            wake.wait(lock, [&] { return stop || !queue.empty() || no_more; });
            --waiting;
            if (stop || queue.empty()) break;
            w = std::move(queue.front());
            queue.pop_front();
          }
          mapper.map_source(
              w,
              [&](const PairRecord& r) {
                const std::string line = journal_line(r);
                std::lock_guard<std::mutex> lock(mutex);
                outbox.push_back(line);
              },
              &stop);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      --running;
    });
  auto halt = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    wake.notify_all();
    for (auto& t : pool) t.join();
  };
  int asked = 0;  // requests rank 0 has not answered yet
  for (;;) {
    std::vector<std::string> lines;
    int want = 0, still_running = 0;
    std::exception_ptr failed;
    {
      std::lock_guard<std::mutex> lock(mutex);
      lines.swap(outbox);
      want = no_more ? 0 : waiting - static_cast<int>(queue.size()) - asked;
      still_running = running;
      failed = error;
    }
    bool busy = !lines.empty();
    for (const std::string& line : lines) send(0, kResult, line);
    if (failed) {
      // Rank 0 records the reason, stops everyone and asks this rank to stop too.
      send(0, kError, what(failed));
      halt();
      for (MPI_Status status;;) {
        if (!probe(0, status)) {
          std::this_thread::sleep_for(kPoll);
          continue;
        }
        receive_ints(status);
        if (status.MPI_TAG == kStop) break;
      }
      send(0, kDone, std::vector<int>{});
      std::rethrow_exception(failed);
    }
    for (; want > 0; --want, ++asked) send(0, kRequest, std::vector<int>{});
    MPI_Status status;
    if (probe(0, status)) {
      busy = true;
      std::vector<int> message = receive_ints(status);
      if (status.MPI_TAG == kStop) {
        halt();
        send(0, kDone, std::vector<int>{});
        throw Error("MPI rank " + std::to_string(rank) +
                    ": stopped because rank 0 ended the job (its message says why)");
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        --asked;
        if (status.MPI_TAG == kWork && !message.empty()) {
          SourceWork w;
          w.source = message[0];
          w.targets.assign(message.begin() + 1, message.end());
          queue.push_back(std::move(w));
        } else {
          no_more = true;
        }
      }
      wake.notify_all();
    }
    if (!busy && still_running == 0 && asked == 0) break;  // every thread saw no_more
    if (!busy) std::this_thread::sleep_for(kPoll);
  }
  for (auto& t : pool) t.join();
  send(0, kDone, std::vector<int>{});
}

}  // namespace

Session::Session(int* argc, char*** argv) {
  g_session = this;
  if (!started_as_rank()) return;  // a plain process
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  g_session = nullptr;
  if (!active_) return;
  if (!g_started && size_ > 1) start_together(false);
  MPI_Finalize();
}

Session* Session::current() { return g_session; }

PairEngine& Session::coordinator() {
  if (!active_ || rank_ != 0)
    throw InputError("Session::coordinator: only rank 0 of an MPI job coordinates");
  static Coordinator engine(size_);
  return engine;
}

void serve_analyze(const LoadedConfig& loaded, const ResolvedPipeline& pipeline, int threads) {
  Session* session = Session::current();
  if (!session || !session->active() || session->rank() == 0)
    throw InputError("serve_analyze: only ranks other than 0 of an MPI job serve pairs");
  // The same dataset and shapes as rank 0 (whose run.log reports the loading).
  std::vector<Specimen> specimens;
  std::unique_ptr<PairMapper> mapper;
  try {
    const std::string manifest = resolve_path(loaded, loaded.config.dataset.manifest);
    if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
    specimens = io::load_dataset(manifest, loaded.config.dataset.loading);
    mapper = std::make_unique<PairMapper>(specimens, pipeline, loaded.config.dataset.n_samples,
                                          loaded.config.dataset.use_landmarks, threads,
                                          pair_registration_options(loaded.config.registration));
  } catch (...) {
    start_together(false);
    throw;
  }
  if (!start_together(true))
    throw Error("MPI rank " + std::to_string(session->rank()) +
                ": stopped because another rank failed before the pairs started");
  serve(*mapper, threads, session->rank());
}

#endif

}  // namespace fdaqc::mpi
