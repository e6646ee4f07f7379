#include "fdaqc/pipeline/pairwise.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/curve/registration_inverse.h"
#include "fdaqc/pipeline/fingerprint.h"
#include "fdaqc/pipeline/interrupt.h"
#include "fdaqc/pipeline/progress.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

Shard Shard::parse(const std::string& text) {
  Shard s;
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    const std::string count = text.substr(slash + 1);
    s.count = std::stoi(count, &used);
    if (used != count.size()) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw ConfigError("--shard '" + text + "': expected k/n, e.g. 0/2");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count)
    throw ConfigError("--shard '" + text + "': need 0 <= k < n");
  return s;
}

std::string journal_line(const PairRecord& r) { return record_to_json(r).dump(); }

std::vector<PairRecord> read_journal(const std::filesystem::path& journal,
                                     const std::vector<std::string>& metric_names) {
  std::vector<PairRecord> out;
  std::ifstream in(journal);
  if (!in) return out;
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].empty() || (k == 0 && is_journal_header(lines[k]))) continue;
    try {
      out.push_back(record_from_json<PairRecord>(nlohmann::json::parse(lines[k]), metric_names));
    } catch (const std::exception& e) {
      // A run killed while writing leaves at most one partial line, the last one.
      if (k + 1 == lines.size()) break;
      throw IOError(journal.string() + ":" + std::to_string(k + 1) + ": malformed journal line (" +
                    e.what() + ")");
    }
  }
  return out;
}

namespace {

// Runs `work(k)` for k in [0, count) on `threads` threads, taking indices in order.
template <class F>
void parallel_for(int count, int threads, F&& work) {
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::exception_ptr first_error;
  auto loop = [&] {
    for (int k = next++; k < count; k = next++) {
      try {
        work(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, std::min(threads, count)); ++t) pool.emplace_back(loop);
  loop();
  for (auto& t : pool) t.join();
  if (first_error) std::rethrow_exception(first_error);
}

[[noreturn]] void throw_interrupted(long computed, long todo, const PairwiseOptions& options,
                                    RunFolder* folder) {
  std::string what = "interrupted by " + stop_signal_name() + " after " + std::to_string(computed) +
                     " of " + std::to_string(todo) + " pairs";
  if (!options.journal.empty())
    what += "; the finished pairs are in " + options.journal.filename().string() +
            ", continue with --resume";
  if (folder) folder->log(what);
  throw Interrupted(what);
}

// The default engine: the sources are taken in order by `threads` threads of this process.
class ThreadEngine final : public PairEngine {
 public:
  void run(const std::vector<SourceWork>& work, const PairMapper& mapper, int threads,
           const std::function<void(const PairRecord&)>& accept) override {
    std::mutex accept_mutex;
    std::atomic<bool> stop{false};  // the run fails with the first error of `accept`
    parallel_for(static_cast<int>(work.size()), threads, [&](int k) {
      mapper.map_source(
          work[static_cast<size_t>(k)],
          [&](const PairRecord& r) {
            std::lock_guard<std::mutex> lock(accept_mutex);
            if (stop) return;
            try {
              accept(r);
            } catch (...) {
              stop = true;
              throw;
            }
          },
          &stop);
    });
  }
};

}  // namespace

// The registrations a → b (a < b) of one process, each kept from when it is first needed (by
// a → b or by b → a, whichever comes first) until both directions have taken it. The first
// thread to ask for a pair registers it; another asking meanwhile waits for that result instead
// of registering it twice. When the entries exceed the memory budget, those whose reverse
// direction comes latest (largest b: sources are handed out in increasing order) are dropped; a
// dropped pair is registered again if asked for, with the same result, so nothing but the time
// depends on the budget, the threads, the ranks or the order of the work.
class PairRegistrationCache {
 public:
  PairRegistrationCache(int n, std::size_t budget)
      : n_(n), budget_(budget), registered_once_(static_cast<size_t>(n) * n, false) {}

  // The registration a → b (a < b): computed by `compute` unless kept or being computed.
  // `direction` is 0 for a → b and 1 for b → a; the entry is released once both were taken.
  // An Error thrown by `compute` is kept and rethrown to both directions.
  template <class F>
  RegistrationResult get(int a, int b, int direction, F&& compute) {
    std::shared_ptr<Entry> entry;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& slot = entries_[{b, a}];
      if (!slot) slot = std::make_shared<Entry>();
      entry = slot;
    }
    {
      std::lock_guard<std::mutex> lock(entry->mutex);
      if (!entry->ready) {
        try {
          entry->result = compute();
        } catch (const Error&) {
          entry->error = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mutex_);
        entry->ready = true;
        ++registered_;
        auto seen = registered_once_[static_cast<size_t>(a) * n_ + b];
        if (seen) ++repeated_;
        seen = true;
        entry->bytes =
            kEntryOverhead + static_cast<std::size_t>(entry->result.gamma.size()) * sizeof(double);
        bytes_ += entry->bytes;
      }
    }
    RegistrationResult result;
    std::exception_ptr error;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      entry->taken |= 1 << direction;
      result = entry->result;
      error = entry->error;
      auto it = entries_.find({b, a});
      if (it != entries_.end() && it->second == entry && entry->taken == 3) drop(it);
      // Over budget: drop the finished entries whose reverse direction is furthest away.
      for (auto last = entries_.end(); bytes_ > budget_ && last != entries_.begin();) {
        --last;
        if (!last->second->ready || last->second->bytes == 0) continue;
        last = drop(last);
      }
      if (direction == 1) ++derived_;
    }
    if (error) std::rethrow_exception(error);
    return result;
  }

  PairMapper::RegistrationCounts counts() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return {registered_, repeated_, derived_};
  }

 private:
  // RegistrationResult without its warp, the map node and the shared entry (approximate).
  static constexpr std::size_t kEntryOverhead = 384;

  struct Entry {
    std::mutex mutex;  // held while the registration is computed
    bool ready = false;
    int taken = 0;  // bit 0: a → b taken, bit 1: b → a taken
    std::size_t bytes = 0;
    RegistrationResult result;
    std::exception_ptr error;
  };
  using Map = std::map<std::pair<int, int>, std::shared_ptr<Entry>>;  // key (b, a)

  Map::iterator drop(Map::iterator it) {
    bytes_ -= it->second->bytes;
    it->second->bytes = 0;  // a thread still holding it no longer counts it
    return entries_.erase(it);
  }

  const int n_;
  const std::size_t budget_;
  mutable std::mutex mutex_;
  Map entries_;
  std::vector<bool> registered_once_;  // [a·n + b]: a → b was registered before (statistics)
  std::size_t bytes_ = 0;
  long registered_ = 0, repeated_ = 0, derived_ = 0;
};

PairMapper::PairMapper(const std::vector<Specimen>& specimens, const ResolvedPipeline& pipeline,
                       int n_samples, bool use_landmarks, int threads,
                       const PairRegistrationOptions& registration)
    : specimens_(specimens),
      pipeline_(pipeline),
      shapes_(specimens.size()),
      registration_options_(registration),
      cache_(std::make_unique<PairRegistrationCache>(static_cast<int>(specimens.size()),
                                                     registration.cache_bytes)) {
  // Every target is needed by every source, so every shape is prepared once.
  const auto start = std::chrono::steady_clock::now();
  parallel_for(static_cast<int>(specimens.size()), threads, [&](int k) {
    shapes_[static_cast<size_t>(k)] = prepare_shape(specimens[static_cast<size_t>(k)], n_samples,
                                                    *pipeline.mesher, use_landmarks);
  });
  prep_ms_ = ms_since(start);
}

PairMapper::~PairMapper() = default;

PairMapper::RegistrationCounts PairMapper::registration_counts() const {
  RegistrationCounts c = cache_->counts();
  c.folded_reverse = folded_reverse_.load();
  c.folded_reverse_kept = folded_reverse_kept_.load();
  return c;
}

RegistrationResult PairMapper::registration(int i, int j) const {
  const int a = std::min(i, j), b = std::max(i, j);
  // The only place the pairwise run registers a pair (both engines, every direction).
  auto compute = [&] {
    // Through the boundary landmarks when there are any: the inverse of a constrained
    // registration passes through the same landmark pairs, swapped.
    return register_prepared(shapes_.at(static_cast<size_t>(a)), shapes_.at(static_cast<size_t>(b)),
                             *pipeline_.registrar);
  };
  const RegistrationResult forward = cache_->get(a, b, i < j ? 0 : 1, compute);
  return i < j ? forward : invert_registration(forward);
}

void PairMapper::map_source(const SourceWork& work,
                            const std::function<void(const PairRecord&)>& emit,
                            const std::atomic<bool>* stop) const {
  const int i = work.source;
  const PreparedShape& source = shapes_.at(static_cast<size_t>(i));
  LbsSystems systems = make_lbs_systems(source, *pipeline_.beltrami_solver);
  for (const int j : work.targets) {
    if (stop && *stop) return;
    if (stop_requested()) return;  // SIGINT/SIGTERM: the pairs emitted so far are kept
    const PreparedShape& target = shapes_.at(static_cast<size_t>(j));
    PairRecord r;
    r.i = i;
    r.j = j;
    r.source = source.specimen->id;
    r.target = specimens_[static_cast<size_t>(j)].id;
    const auto start = std::chrono::steady_clock::now();
    try {
      PairMapping m = registration_options_.once_per_pair
                          ? map_registered_pair(source, target, registration(i, j),
                                                *pipeline_.overlap_corrector, systems)
                          : map_pair(source, target, *pipeline_.registrar,
                                     *pipeline_.overlap_corrector, systems);
      if (registration_options_.once_per_pair && registration_options_.register_folded_reverse &&
          i > j && m.map.flipped_faces > 0) {
        ++folded_reverse_;
        PairMapping direct = map_registered_pair(
            source, target, register_prepared(source, target, *pipeline_.registrar),
            *pipeline_.overlap_corrector, systems);
        if (direct.map.flipped_faces < m.map.flipped_faces) {
          ++folded_reverse_kept_;
          m = std::move(direct);
        }
      }
      const PairOutcome outcome{*source.specimen, *target.specimen, source.mesh.mesh,
                                m.registration, m.map};
      r.metrics = evaluate_metrics(pipeline_, outcome, r.error);
      r.flipped_faces = m.map.flipped_faces;
      r.iterations = m.map.iterations;
      r.landmark_residual_max =
          m.map.landmark_residuals.size() ? m.map.landmark_residuals.maxCoeff() : 0.0;
      r.status = to_string(m.map.status);
      r.branch = m.map.branch;
    } catch (const Error& e) {
      r.metrics = missing_metrics(pipeline_);
      r.status = "error";
      r.error = e.what();
    }
    r.ms = std::round(ms_since(start) * 1000.0) / 1000.0;
    emit(r);
  }
}

PairwiseResult run_pairwise(const std::vector<Specimen>& specimens,
                            const ResolvedPipeline& pipeline, const PairwiseOptions& options,
                            ProgressReporter* progress, RunFolder* folder) {
  const int n = static_cast<int>(specimens.size());
  if (n < 2)
    throw InputError("a pairwise run needs at least 2 specimens, got " + std::to_string(n));
  PairwiseResult result;
  for (const auto& s : specimens) result.ids.push_back(s.id);

  // Resume: pairs already in the journal are not computed again, if the journal's fingerprint
  // header matches this run (pipeline/fingerprint.h). A new run starts a new journal.
  std::set<std::pair<int, int>> done;
  std::vector<PairRecord> records;
  if (!options.journal.empty()) {
    std::string text = options.fingerprint ? journal_header_line(*options.fingerprint) + "\n" : "";
    if (options.resume) {
      if (!options.fingerprint)
        throw InputError("run_pairwise: resuming a journal needs the run's fingerprint");
      const JournalCheck check = check_journal(options.journal, *options.fingerprint);
      if (check.torn_line > 0) {
        const std::string warning = options.journal.string() + ":" +
                                    std::to_string(check.torn_line) +
                                    ": warning: dropped an incomplete last line (left by a killed "
                                    "run); its pair is computed again";
        std::cerr << "fdaqc: " << warning << "\n";
        if (folder) folder->log(warning);
      }
      if (check.exists)
        for (const auto& r : read_journal(options.journal, pipeline.metric_names())) {
          if (r.i < 0 || r.i >= n || r.j < 0 || r.j >= n)
            throw IOError(options.journal.string() + ": pair (" + std::to_string(r.i) + ", " +
                          std::to_string(r.j) + ") does not belong to this dataset");
          if (done.insert({r.i, r.j}).second) records.push_back(r);
        }
      for (const auto& r : records) text += journal_line(r) + "\n";
    }
    // Resume: rewritten without a torn tail line; new run: truncated to the header.
    write_file_atomic(options.journal, text);
  }
  std::vector<SourceWork> work;
  long todo = 0;
  for (int i = 0; i < n; ++i) {
    if (!options.shard.owns_source(i)) continue;
    SourceWork w;
    w.source = i;
    for (int j = 0; j < n; ++j)
      if (j != i && !done.count({i, j})) w.targets.push_back(j);
    todo += static_cast<long>(w.targets.size());
    if (!w.targets.empty()) work.push_back(std::move(w));
  }
  if (folder)
    folder->log("pairwise: " + std::to_string(n) + " specimens, " + std::to_string(todo) +
                " pairs to compute, " + std::to_string(done.size()) + " from the journal");

  const PairMapper mapper(specimens, pipeline, options.n_samples, options.use_landmarks,
                          options.threads, options.registration);
  result.shape_prep_ms = mapper.prep_ms();
  if (stop_requested()) throw_interrupted(0, todo, options, folder);
  // The rate (and ETA) counts only the pairs computed from here; kept pairs count as done.
  long kept = 0;
  for (const auto& [i, j] : done) kept += options.shard.owns_source(i) ? 1 : 0;
  if (progress) progress->begin(kept);
  long computed = 0;  // accept() is called one record at a time

  std::ofstream journal;
  if (!options.journal.empty()) {
    journal.open(options.journal, std::ios::app);
    if (!journal)
      throw IOError(options.journal.string() + ": cannot open the journal (" +
                    std::strerror(errno) + ")");
  }
  // Every record, wherever it was computed, is journalled here as it arrives (one call at a
  // time, PairEngine::run), so a killed run resumes from what it had received.
  auto accept = [&](const PairRecord& r) {
    if (journal.is_open()) {
      // Checked per record: a full disk stops the run here, naming the journal and why.
      errno = 0;
      journal << journal_line(r) << "\n";
      journal.flush();
      if (!journal) {
        const int err = errno;
        throw IOError(options.journal.string() + ": write failed (" +
                      (err ? std::strerror(err) : "stream error") + ")");
      }
    }
    records.push_back(r);
    if (!r.ok() && folder)
      folder->log("pair " + r.source + " -> " + r.target + " failed: " + r.error);
    ++computed;
    if (progress) progress->advance();
  };
  ThreadEngine threads;
  PairEngine& engine = options.engine ? *options.engine : threads;
  engine.run(work, mapper, options.threads, accept);
  result.pairs_per_process = engine.pairs_per_process();
  if (folder && options.registration.once_per_pair) {
    const PairMapper::RegistrationCounts c = mapper.registration_counts();
    folder->log("pairwise: one registration per pair: " + std::to_string(c.registered) +
                " registered here (" + std::to_string(c.repeated) +
                " again after the cache dropped them), " + std::to_string(c.derived) +
                " reverse directions derived; " + std::to_string(c.folded_reverse) +
                " derived maps kept flipped faces and were registered directly too, the direct "
                "map kept for " +
                std::to_string(c.folded_reverse_kept));
  }
  if (stop_requested()) {
    journal.close();  // every finished pair is in the journal (flushed per record)
    if (progress) progress->finish();
    throw_interrupted(computed, todo, options, folder);
  }
  std::sort(records.begin(), records.end(), [](const PairRecord& a, const PairRecord& b) {
    return std::tie(a.i, a.j) < std::tie(b.i, b.j);
  });
  for (const auto& r : records) result.failed += r.ok() ? 0 : 1;
  result.records = std::move(records);
  return result;
}

Eigen::MatrixXd directed_matrix(const std::vector<PairRecord>& records, int n,
                                const std::string& name, std::vector<std::pair<int, int>>* filled) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> have =
      Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(n, n, false);
  for (const auto& r : records) {
    if (!r.ok()) continue;
    const double value = r.metric(name);
    if (!std::isfinite(value)) continue;  // a metric recorded as missing
    m(r.i, r.j) = value;
    have(r.i, r.j) = true;
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j || have(i, j)) continue;
      if (!have(j, i))
        throw SolverError(name + ": pair " + std::to_string(i) + " <-> " + std::to_string(j) +
                          ": no value in either direction");
      m(i, j) = m(j, i);
      if (filled) filled->push_back({i, j});
    }
  return m;
}

}  // namespace fdaqc
