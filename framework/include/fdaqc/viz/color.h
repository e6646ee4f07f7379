#pragma once
// Colours, colour maps and colour scales for figures. Colour maps are lookup tables
// (matplotlib's viridis, ColorBrewer's RdBu) interpolated linearly in sRGB, so a figure made
// here matches the same figure made with matplotlib.
#include <cstdint>
#include <string>
#include <vector>

namespace fdaqc::viz {

/// An sRGB colour with alpha, each channel in [0, 1].
struct RGBA {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
  double a = 1.0;

  /// From 0xRRGGBB (alpha separately), e.g. RGBA::hex(0x4E79A7).
  static constexpr RGBA hex(std::uint32_t rgb, double alpha = 1.0) {
    return {((rgb >> 16) & 0xFF) / 255.0, ((rgb >> 8) & 0xFF) / 255.0, (rgb & 0xFF) / 255.0, alpha};
  }
  /// The same colour with another alpha.
  constexpr RGBA with_alpha(double alpha) const { return {r, g, b, alpha}; }
  friend constexpr bool operator==(const RGBA&, const RGBA&) = default;
};

namespace colors {
inline constexpr RGBA black{0, 0, 0, 1};
inline constexpr RGBA white{1, 1, 1, 1};
inline constexpr RGBA transparent{0, 0, 0, 0};
inline constexpr RGBA dark_grey = RGBA::hex(0x333333);
inline constexpr RGBA grey = RGBA::hex(0x888888);
inline constexpr RGBA light_grey = RGBA::hex(0xDDDDDD);
inline constexpr RGBA red = RGBA::hex(0xE15759);
inline constexpr RGBA blue = RGBA::hex(0x4E79A7);
inline constexpr RGBA orange = RGBA::hex(0xF28E2B);
inline constexpr RGBA green = RGBA::hex(0x59A14F);
}  // namespace colors

/// The i-th colour of the categorical palette: Tableau 10 (distinguishable, print-safe, the
/// matplotlib default family) for i < 10, then ten further colours of the Tableau 20 family, so
/// that up to 20 clusters get distinct colours. Cycles for i >= 20; negative i gives grey (e.g.
/// "unassigned").
RGBA category_color(int i);

/// Relative luminance (WCAG 2, linearised sRGB), in [0, 1]. Used to pick readable text colours.
double relative_luminance(const RGBA& c);

/// Colour maps available as lookup tables.
enum class Colormap {
  Viridis,       ///< perceptually uniform, monotone luminance: magnitudes such as |mu|, d_QC
  BlueWhiteRed,  ///< diverging (ColorBrewer RdBu reversed: low = blue, centre = white, high = red)
                 ///< for signed fields such as log area change or rotation
  Greys,         ///< black to white, for image underlays
  Magma,         ///< perceptually uniform, black → purple → yellow (matplotlib's magma)
  Cividis,       ///< perceptually uniform and colour-vision-deficiency safe, blue → yellow
};

/// The colour map called `name`: "viridis", "magma", "cividis", "greys" or "RdBu_r" (the
/// diverging map, low = blue; matplotlib's names). Throws InputError naming the known maps.
Colormap colormap_by_name(const std::string& name);
/// The name colormap_by_name accepts for `map`.
std::string colormap_name(Colormap map);
/// Every name colormap_by_name accepts.
std::vector<std::string> colormap_names();

/// Colour of map `map` at t in [0, 1] (clamped). NaN gives mid grey, so a missing value is
/// visible instead of silently taking an end colour.
RGBA colormap(Colormap map, double t);

/// Which ends of a colour bar get an extend triangle (values beyond the scale's range exist and
/// take the end colour), as matplotlib's `extend`.
enum class Extend { Neither, Min, Max, Both };

/// The Extend that says which of `values` fall below `lo` or above `hi` (NaN ignored).
template <class Values>
Extend extend_for(const Values& values, double lo, double hi) {
  bool below = false, above = false;
  for (const double v : values) below = below || v < lo, above = above || v > hi;
  return below && above ? Extend::Both
         : below        ? Extend::Min
         : above        ? Extend::Max
                        : Extend::Neither;
}

/// A colour map with a value range: value vmin maps to t = 0 and vmax to t = 1.
struct ColorScale {
  Colormap map = Colormap::Viridis;
  double vmin = 0.0;
  double vmax = 1.0;

  /// The colour of `value` (clamped to [vmin, vmax]; NaN → grey).
  RGBA operator()(double value) const;
  /// A diverging scale centred on `center` reaching ±half_range (e.g. Δ_A around 1).
  static ColorScale centered(double center, double half_range,
                             Colormap map = Colormap::BlueWhiteRed);
};

}  // namespace fdaqc::viz
