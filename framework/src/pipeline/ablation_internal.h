#pragma once
// Helpers shared by the ablation sources (ablation_config.cpp, ablation_columns.cpp,
// ablation_run.cpp, ablation_report.cpp); not part of the public API (fdaqc/pipeline/ablation.h).
#include <filesystem>
#include <string>
#include <vector>

#include "fdaqc/core/record.h"
#include "fdaqc/pipeline/map_task.h"

namespace fdaqc::ablation_detail {

/// Every column a base of `task` (map | analyze) can tabulate, with its kind, given the metric
/// names of the base run. Throws ConfigError for another task.
std::vector<FieldInfo> ablation_columns(const std::string& task,
                                        const std::vector<std::string>& metric_names);

/// Shortest text that reads back as the same double (the CSV keeps every digit).
std::string num(double x);

/// The cells `names` (ablation columns of a map base) of a finished map task.
std::vector<std::string> map_metrics(const MapTaskSummary& s,
                                     const std::vector<std::string>& names);

/// The cells `names` (ablation columns of an analyze base), read back from the tables the
/// analysis wrote in `dir`; an absent value is an empty cell. Throws IOError for a missing or
/// malformed table.
std::vector<std::string> analyze_metrics(const std::filesystem::path& dir,
                                         const std::vector<std::string>& names);

}  // namespace fdaqc::ablation_detail
