#pragma once
// The run's `figures:` config applied to fdaqc/viz figures (private to the pipeline module).
#include <filesystem>
#include <string>

#include "fdaqc/config/run_config.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc {

/// `defaults` (a figure's own size in px and font) resized to the page of `figures`
/// (width/height in mm, in or px, dpi, font size). Throws InputError for an invalid page.
viz::FigureOptions figure_options(const FiguresConfig& figures, viz::FigureOptions defaults);

/// Saves `fig` as `stem`.<format> for each of figures.formats.
void save_figure(const viz::Figure& fig, const std::filesystem::path& stem,
                 const FiguresConfig& figures);

/// The sequential (magnitudes) and diverging (signed fields) colour maps of `figures`.
viz::Colormap sequential_map(const FiguresConfig& figures);
viz::Colormap diverging_map(const FiguresConfig& figures);

/// `value` with `decimals` decimals and never a negative zero ("-0.0" → "0.0").
std::string format_fixed(double value, int decimals);

}  // namespace fdaqc
