// Result records (fdaqc/core/record.h): every declared field and every metric appears in every
// writer — journal line, pairs.csv cells, summary JSON, ablation columns — and reads back.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "fdaqc/core/record_io.h"
#include "fdaqc/pipeline/ablation.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/pairwise.h"

using namespace fdaqc;

namespace {

PairRecord sample_pair() {
  PairRecord r;
  r.i = 3;
  r.j = 7;
  r.source = "a";
  r.target = "b,c";  // a comma: pairs.csv must quote it
  r.metrics = {{"d_fda", 0.1}, {"d_qc", 0.2}, {"area_change", std::nan("")}};
  r.flipped_faces = 2;
  r.iterations = 12;
  r.landmark_residual_max = 0.5;
  r.status = "no_convergence";
  r.branch = "cap";
  r.ms = 1.25;
  r.error = "area_change: face 3";
  return r;
}

}  // namespace

TEST_CASE("every field of a pair record reaches every writer and reads back", "[records]") {
  const PairRecord r = sample_pair();
  const auto fields = record_fields(r);
  REQUIRE(fields.size() == 14);  // 11 declared fields + 3 metrics
  const nlohmann::json j = nlohmann::json::parse(journal_line(r));
  const auto cells = record_cells(r);
  REQUIRE(cells.size() == fields.size());
  for (size_t k = 0; k < fields.size(); ++k) {
    INFO(fields[k].name);
    CHECK(j.contains(fields[k].name));
    CHECK(cells[k].first == fields[k].name);
  }
  CHECK(j.at("area_change").is_null());  // a missing metric is null, never NaN text
  CHECK(cells[6].second.empty());

  const auto back = record_from_json<PairRecord>(j, {"d_fda", "d_qc", "area_change"});
  CHECK(journal_line(back) == journal_line(r));
  CHECK(back.metric("d_qc") == 0.2);
  CHECK(std::isnan(back.metric("area_change")));
  CHECK(back.ok());
  // A journal of another metric set does not read silently.
  CHECK_THROWS_WITH(record_from_json<PairRecord>(j, {"d_fda", "d_qc", "teichmuller_sup"}),
                    Catch::Matchers::Contains("teichmuller_sup"));
}

TEST_CASE("every field of a map summary is in its JSON and is an ablation column",
          "[records][ablate]") {
  MapTaskSummary s;
  s.source = "x";
  s.metrics = {{"d_fda", 0.3}, {"d_qc", 0.4}, {"teichmuller_sup", 0.5}};
  s.bijective = true;
  const auto fields = record_fields(s);
  const nlohmann::json j = record_to_json(s);
  const auto columns = ablation_metric_names("map", {"d_fda", "d_qc", "teichmuller_sup"});
  for (const auto& f : fields) {
    INFO(f.name);
    CHECK(j.contains(f.name));
    CHECK(std::find(columns.begin(), columns.end(), f.name) != columns.end());
    CHECK_NOTHROW(record_cell(s, f.name));
  }
  CHECK(record_cell(s, "teichmuller_sup") == "0.5");
  CHECK(record_cell(s, "bijective") == "true");
  CHECK_THROWS_WITH(record_cell(s, "nonexistent"), Catch::Matchers::Contains("valid names"));
  // An analyze base tabulates the mean of every metric of the run.
  const auto analyze = ablation_metric_names("analyze", {"d_fda", "d_qc", "area_change"});
  for (const char* name : {"mean_d_fda", "mean_d_qc", "mean_area_change", "ari"})
    CHECK(std::find(analyze.begin(), analyze.end(), name) != analyze.end());
}
