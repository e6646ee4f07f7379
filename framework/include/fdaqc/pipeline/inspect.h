#pragma once
// The `inspect` task: load and validate a collection, write one figure per specimen (outline,
// resampled points, numbered landmarks, over the source image when there is one) and a summary
// CSV, so a user can check the input before any registration runs.
#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

/// Runs the inspect task of `loaded` into `folder`: figures/<id>.png|svg and specimens.csv.
/// Throws IOError / InputError (naming manifest, line and specimen) for bad input.
void run_inspect(const LoadedConfig& loaded, RunFolder& folder);

}  // namespace fdaqc
