// One registration per unordered pair (config registration.once_per_pair, docs/registration.md):
// the pairwise run derives j → i from i → j. With it on, d_FDA is symmetric before the matrices
// are symmetrised and i → j is exactly the old pair; with it off every pair is the old map_pair();
// threads and the cache budget change nothing; the option is part of the run's fingerprint.
// With registration.register_folded_reverse (the default) a derived j → i that keeps flipped
// faces is replaced by the direct map when that has fewer.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "fdaqc/curve/registration_inverse.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/fingerprint.h"
#include "fdaqc/pipeline/pairwise.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

namespace {

std::vector<fdaqc::Specimen> shapes() {
  std::vector<fdaqc::Specimen> out;
  for (const char* id : {"Bone-1", "Heart-1", "apple-1", "bell-1", "fish-1"})
    out.push_back(fdaqc::io::load_specimen(
        fdaqc::test::source_path("data/mpeg7/manifest.csv").string() + "#" + id));
  return out;
}

fdaqc::LoadedConfig config(const std::vector<std::string>& overrides) {
  return fdaqc::parse_run_config(
      "task: analyze\ndataset: {n_samples: 64}\nmesher: {type: distmesh, params: {}}\n", "<test>",
      ".", overrides);
}

std::vector<fdaqc::PairRecord> run(const std::vector<fdaqc::Specimen>& specimens,
                                   const fdaqc::ResolvedPipeline& pipeline, bool once, int threads,
                                   std::size_t cache_bytes, bool register_folded_reverse = false) {
  fdaqc::PairwiseOptions options;
  options.n_samples = 64;
  options.threads = threads;
  options.registration.once_per_pair = once;
  options.registration.register_folded_reverse = register_folded_reverse;
  options.registration.cache_bytes = cache_bytes;
  return fdaqc::run_pairwise(specimens, pipeline, options, nullptr, nullptr).records;
}

void check_same(const std::vector<fdaqc::PairRecord>& a, const std::vector<fdaqc::PairRecord>& b) {
  REQUIRE(a.size() == b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    INFO("pair " << a[k].i << " -> " << a[k].j);
    CHECK(a[k].i == b[k].i);
    CHECK(a[k].j == b[k].j);
    CHECK(a[k].status == b[k].status);
    CHECK(a[k].iterations == b[k].iterations);
    CHECK(a[k].flipped_faces == b[k].flipped_faces);
    CHECK(a[k].metric("d_fda") == b[k].metric("d_fda"));
    CHECK(a[k].metric("d_qc") == b[k].metric("d_qc"));
  }
}

}  // namespace

TEST_CASE("once_per_pair: symmetric d_FDA, forward pairs unchanged, off = the paper's pairs",
          "[pipeline][once_per_pair]") {
  const auto specimens = shapes();
  const int n = static_cast<int>(specimens.size());
  const auto loaded = config({});
  CHECK(loaded.config.registration.once_per_pair);  // the default
  const auto pipeline = fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());

  const auto on = run(specimens, pipeline, true, 1, std::size_t{256} << 20);
  const auto off = run(specimens, pipeline, false, 1, std::size_t{256} << 20);
  REQUIRE(on.size() == static_cast<size_t>(n * (n - 1)));
  REQUIRE(off.size() == on.size());

  // On: d_FDA symmetric before any symmetrisation (the directed matrix).
  const Eigen::MatrixXd d_on = fdaqc::directed_matrix(on, n, "d_fda");
  CHECK((d_on - d_on.transpose()).cwiseAbs().maxCoeff() == 0.0);
  // Off: both directions registered, so the two directions differ somewhere.
  const Eigen::MatrixXd d_off = fdaqc::directed_matrix(off, n, "d_fda");
  CHECK((d_off - d_off.transpose()).cwiseAbs().maxCoeff() > 1e-6);
  // i → j (i < j) is the same computation either way.
  for (size_t k = 0; k < on.size(); ++k)
    if (on[k].i < on[k].j) {
      INFO("pair " << on[k].i << " -> " << on[k].j);
      CHECK(on[k].metric("d_fda") == off[k].metric("d_fda"));
      CHECK(on[k].metric("d_qc") == off[k].metric("d_qc"));
    }

  // Off is exactly the old pipeline: map_pair() of every ordered pair.
  std::vector<fdaqc::PreparedShape> prepared;
  for (const auto& s : specimens)
    prepared.push_back(fdaqc::prepare_shape(s, 64, *pipeline.mesher, true));
  for (const auto& r : off) {
    auto systems =
        fdaqc::make_lbs_systems(prepared[static_cast<size_t>(r.i)], *pipeline.beltrami_solver);
    const fdaqc::PairMapping m =
        fdaqc::map_pair(prepared[static_cast<size_t>(r.i)], prepared[static_cast<size_t>(r.j)],
                        *pipeline.registrar, *pipeline.overlap_corrector, systems);
    INFO("pair " << r.i << " -> " << r.j);
    CHECK(r.metric("d_fda") == m.registration.distance);
    // On: j → i is mapped with the inverse of i → j.
    if (r.i > r.j) {
      const fdaqc::RegistrationResult forward = pipeline.registrar->register_pair(
          prepared[static_cast<size_t>(r.j)].curve, prepared[static_cast<size_t>(r.i)].curve);
      auto systems_ji =
          fdaqc::make_lbs_systems(prepared[static_cast<size_t>(r.i)], *pipeline.beltrami_solver);
      const fdaqc::PairMapping derived = fdaqc::map_registered_pair(
          prepared[static_cast<size_t>(r.i)], prepared[static_cast<size_t>(r.j)],
          fdaqc::invert_registration(forward), *pipeline.overlap_corrector, systems_ji);
      const auto& rec = on[static_cast<size_t>(&r - off.data())];
      CHECK(rec.metric("d_fda") == forward.distance);
      CHECK(rec.iterations == derived.map.iterations);
      CHECK(rec.flipped_faces == derived.map.flipped_faces);
    }
  }

  // Threads and a cache too small to keep anything (every reverse direction registers its
  // forward again) give the same records.
  check_same(on, run(specimens, pipeline, true, 2, std::size_t{256} << 20));
  check_same(on, run(specimens, pipeline, true, 2, 0));

  // register_folded_reverse: each derived j → i that keeps flipped faces is the direct map
  // (the `off` record of that pair) if that has fewer flipped faces; every other record is the
  // plain once_per_pair one.
  CHECK(loaded.config.registration.register_folded_reverse);  // the default
  const auto refold = run(specimens, pipeline, true, 1, std::size_t{256} << 20, true);
  REQUIRE(refold.size() == on.size());
  int replaced = 0, folded = 0;
  for (size_t k = 0; k < on.size(); ++k) {
    INFO("pair " << on[k].i << " -> " << on[k].j);
    const bool direct =
        on[k].i > on[k].j && on[k].flipped_faces > 0 && off[k].flipped_faces < on[k].flipped_faces;
    folded += on[k].i > on[k].j && on[k].flipped_faces > 0 ? 1 : 0;
    replaced += direct ? 1 : 0;
    const auto& expected = direct ? off[k] : on[k];
    CHECK(refold[k].flipped_faces == expected.flipped_faces);
    CHECK(refold[k].iterations == expected.iterations);
    CHECK(refold[k].metric("d_fda") == expected.metric("d_fda"));
    CHECK(refold[k].metric("d_qc") == expected.metric("d_qc"));
  }
  CHECK(folded > 0);    // these shapes exercise the rule (a derived map with flipped faces),
  CHECK(replaced > 0);  // and a direct map that folds less
  check_same(refold, run(specimens, pipeline, true, 2, 0, true));
}

TEST_CASE("once_per_pair is part of the run fingerprint, the cache size is not",
          "[pipeline][once_per_pair]") {
  const auto specimens = shapes();
  auto fingerprint = [&](const std::vector<std::string>& overrides) {
    const auto pipeline = fdaqc::resolve_pipeline(config(overrides), fdaqc::builtin_registries());
    return fdaqc::make_run_fingerprint(pipeline.resolved, specimens);
  };
  const auto base = fingerprint({});
  const auto off = fingerprint({"registration.once_per_pair=false"});
  const auto bigger = fingerprint({"registration.pair_cache_mb=4096"});
  const auto diff = fdaqc::fingerprint_differences(base, off);
  REQUIRE(diff.size() == 1);
  CHECK(diff[0].find("registration.once_per_pair") != std::string::npos);
  CHECK(base.digest() != off.digest());
  CHECK(fdaqc::fingerprint_differences(base, bigger).empty());
  CHECK(base.digest() == bigger.digest());
}
