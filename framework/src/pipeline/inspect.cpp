#include "fdaqc/pipeline/inspect.h"

#include <sstream>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/file_names.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/figures.h"
#include "fdaqc/pipeline/progress.h"

namespace fdaqc {

void run_inspect(const LoadedConfig& loaded, RunFolder& folder) {
  const RunConfig& c = loaded.config;
  const std::string manifest = resolve_path(loaded, c.dataset.manifest);
  if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
  io::DatasetReport report;
  const std::vector<Specimen> specimens = io::load_dataset(manifest, c.dataset.loading, &report);
  for (const auto& line : report.lines()) folder.log(line);
  std::ostringstream csv;
  csv.precision(10);
  csv << "index,id,label,source,outline_points,landmarks,area,perimeter,reversed,scale";
  // The manifest's covariates (sex, side, site, ...) follow, by name.
  if (!specimens.empty())
    for (const auto& [name, value] : specimens.front().covariates)
      csv << "," << io::csv_field(name);
  csv << "\n";
  std::vector<std::string> ids;
  for (const auto& s : specimens) ids.push_back(s.id);
  const std::vector<std::string> names = safe_file_names(ids, manifest);
  ProgressReporter progress("inspect", static_cast<long>(specimens.size()));
  for (size_t k = 0; k < specimens.size(); ++k) {
    const Specimen& s = specimens[k];
    const ClosedCurve resampled = resample_arc_length(s.outline, c.dataset.n_samples);
    if (c.inspect.figures)
      write_specimen_figure(s, resampled, folder.file("figures/" + names[k]), c.figures);
    csv << k << "," << io::csv_field(s.id) << "," << io::csv_field(s.label) << ","
        << io::csv_field(s.source) << "," << s.outline.size() << "," << s.landmarks.size() << ","
        << signed_area(s.outline) << "," << perimeter(s.outline) << ","
        << (s.outline_reversed ? "true" : "false") << "," << s.scale;
    for (const auto& [name, value] : s.covariates) csv << "," << io::csv_field(value);
    csv << "\n";
    progress.advance();
  }
  progress.finish();
  write_file_atomic(folder.file("specimens.csv"), csv.str());
  folder.log("inspect: " + std::to_string(specimens.size()) + " specimens written");
}

}  // namespace fdaqc
