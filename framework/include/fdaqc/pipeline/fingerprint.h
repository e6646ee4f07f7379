#pragma once
// What a run folder holds (docs/reliability.md): the journal of a pairwise run starts with a
// header line that records a fingerprint of everything that determines a pair's result — the
// resolved config without the keys that only change speed or the analysis after the pairs
// (threads, task, analysis, clusterer, the other tasks' options, the manifest's path), the
// dataset's specimen ids in order with a hash of each loaded specimen (outline points,
// landmarks, outline landmark indices, scale), and the fdaqc version. `--resume` and
// `fdaqc merge` compare it with the current run and refuse a mismatch, naming what changed, so
// a reused pair can never come from another config or another dataset.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "fdaqc/core/specimen.h"

namespace fdaqc {

struct RunFingerprint {
  std::string version;    ///< fdaqc version that computed the pairs
  nlohmann::json config;  ///< comparable part of the resolved config (scalars as text)
  std::vector<std::pair<std::string, std::string>> specimens;  ///< (id, content hash), in order

  /// 16 hex digits: a hash of version, config and specimens (FNV-1a 64, not cryptographic; it
  /// detects accidental change, not tampering).
  std::string digest() const;
};

/// The fingerprint of a run about to compute pairs of `specimens` with the resolved config
/// `resolved` (ResolvedPipeline::resolved). Never throws for a valid YAML tree.
RunFingerprint make_run_fingerprint(const YAML::Node& resolved,
                                    const std::vector<Specimen>& specimens);

/// 16 hex digits identifying what a specimen contributes to a pair: its id, outline points,
/// landmarks (and which are missing), outline landmark indices, scale and reversal flag. The
/// label is left out (it is used only for scoring, after the pairs).
std::string specimen_content_hash(const Specimen& specimen);

/// The journal's first line (JSON, no newline).
std::string journal_header_line(const RunFingerprint& fingerprint);
/// True if `line` is a journal header line (any version of it).
bool is_journal_header(const std::string& line);

/// What a journal file looks like before its records are read.
struct JournalCheck {
  bool exists = false;
  int records = 0;    ///< complete record lines
  int torn_line = 0;  ///< 1-based line number of an incomplete last line (0 = none)
};

/// Reads the journal `journal` and checks its header against `expected`. Throws InputError
/// naming the journal and every difference (up to a few of each kind) when the header is
/// missing, unreadable or records another fingerprint: its pairs cannot be reused. A missing
/// file is not an error (exists = false).
/// `advice` ends the message (what the user can do instead).
JournalCheck check_journal(const std::filesystem::path& journal, const RunFingerprint& expected,
                           const std::string& advice =
                               "start a new run in another folder, or resume with the config "
                               "and dataset it was computed with");

/// Human-readable differences between the fingerprint a journal recorded and the current one,
/// e.g. "registrar.type: 'shift_sparse_dp' in the journal, 'full_dp' now". Empty when equal.
std::vector<std::string> fingerprint_differences(const RunFingerprint& recorded,
                                                 const RunFingerprint& current);

}  // namespace fdaqc
