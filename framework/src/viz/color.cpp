// Colour maps as lookup tables. Viridis: matplotlib's _viridis_data (van der Walt & Smith,
// CC0), every 8th of its 256 entries plus the last; linear interpolation between these nodes
// differs from the full table by < 0.002 per channel. BlueWhiteRed: ColorBrewer RdBu (11
// classes, Brewer 2002), reversed so that low values are blue.
#include "fdaqc/viz/color.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace fdaqc::viz {
namespace {

struct Node {
  double t;  // position in [0, 1]
  double r, g, b;
};

// Index in the 256-entry table / 255 gives t.
constexpr std::array<Node, 33> kViridis = {{
    {0 / 255.0, 0.267004, 0.004874, 0.329415},   {8 / 255.0, 0.277018, 0.050344, 0.375715},
    {16 / 255.0, 0.282327, 0.094955, 0.417331},  {24 / 255.0, 0.282884, 0.135920, 0.453427},
    {32 / 255.0, 0.278826, 0.175490, 0.483397},  {40 / 255.0, 0.270595, 0.214069, 0.507052},
    {48 / 255.0, 0.258965, 0.251537, 0.524736},  {56 / 255.0, 0.244972, 0.287675, 0.537260},
    {64 / 255.0, 0.229739, 0.322361, 0.545706},  {72 / 255.0, 0.214298, 0.355619, 0.551184},
    {80 / 255.0, 0.199430, 0.387607, 0.554642},  {88 / 255.0, 0.185556, 0.418570, 0.556753},
    {96 / 255.0, 0.172719, 0.448791, 0.557885},  {104 / 255.0, 0.160665, 0.478540, 0.558115},
    {112 / 255.0, 0.149039, 0.508051, 0.557250}, {120 / 255.0, 0.137770, 0.537492, 0.554906},
    {128 / 255.0, 0.127568, 0.566949, 0.550556}, {136 / 255.0, 0.120565, 0.596422, 0.543611},
    {144 / 255.0, 0.120638, 0.625828, 0.533488}, {152 / 255.0, 0.132268, 0.655014, 0.519661},
    {160 / 255.0, 0.157851, 0.683765, 0.501686}, {168 / 255.0, 0.196571, 0.711827, 0.479221},
    {176 / 255.0, 0.246070, 0.738910, 0.452024}, {184 / 255.0, 0.304148, 0.764704, 0.419943},
    {192 / 255.0, 0.369214, 0.788888, 0.382914}, {200 / 255.0, 0.440137, 0.811138, 0.340967},
    {208 / 255.0, 0.515992, 0.831158, 0.294279}, {216 / 255.0, 0.595839, 0.848717, 0.243329},
    {224 / 255.0, 0.678489, 0.863742, 0.189503}, {232 / 255.0, 0.762373, 0.876424, 0.137064},
    {240 / 255.0, 0.845561, 0.887322, 0.099702}, {248 / 255.0, 0.926106, 0.897330, 0.104071},
    {255 / 255.0, 0.993248, 0.906157, 0.143936},
}};

constexpr RGBA h(std::uint32_t v) { return RGBA::hex(v); }

// RdBu reversed: 053061 (dark blue) ... f7f7f7 (centre) ... 67001f (dark red).
constexpr std::array<RGBA, 11> kBlueWhiteRed = {h(0x053061), h(0x2166AC), h(0x4393C3), h(0x92C5DE),
                                                h(0xD1E5F0), h(0xF7F7F7), h(0xFDDBC7), h(0xF4A582),
                                                h(0xD6604D), h(0xB2182B), h(0x67001F)};

// Tableau 10, then ten Tableau 20 colours that are not near one of the first ten.
constexpr std::array<RGBA, 20> kCategorical = {
    h(0x4E79A7), h(0xF28E2B), h(0xE15759), h(0x76B7B2), h(0x59A14F), h(0xEDC948), h(0xB07AA1),
    h(0xFF9DA7), h(0x9C755F), h(0xBAB0AC), h(0xA0CBE8), h(0xFFBE7D), h(0x8CD17D), h(0xB6992D),
    h(0x499894), h(0x86BCB6), h(0xD37295), h(0xD4A6C8), h(0x79706E), h(0xD7B5A6)};

RGBA lerp(const RGBA& a, const RGBA& b, double u) {
  return {a.r + u * (b.r - a.r), a.g + u * (b.g - a.g), a.b + u * (b.b - a.b), 1.0};
}

double linearise(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

}  // namespace

RGBA category_color(int i) {
  if (i < 0) return colors::grey;
  return kCategorical[static_cast<std::size_t>(i) % kCategorical.size()];
}

double relative_luminance(const RGBA& c) {
  return 0.2126 * linearise(c.r) + 0.7152 * linearise(c.g) + 0.0722 * linearise(c.b);
}

RGBA colormap(Colormap map, double t) {
  if (std::isnan(t)) return RGBA::hex(0xA0A0A0);
  t = std::clamp(t, 0.0, 1.0);
  switch (map) {
    case Colormap::Viridis: {
      // Nodes are not evenly spaced (the last step is 7/255): find the bracket.
      std::size_t k = 1;
      while (k + 1 < kViridis.size() && kViridis[k].t < t) ++k;
      const Node& a = kViridis[k - 1];
      const Node& b = kViridis[k];
      const double u = (t - a.t) / (b.t - a.t);
      return lerp({a.r, a.g, a.b}, {b.r, b.g, b.b}, std::clamp(u, 0.0, 1.0));
    }
    case Colormap::BlueWhiteRed: {
      const double x = t * (kBlueWhiteRed.size() - 1);
      const std::size_t k =
          std::min<std::size_t>(static_cast<std::size_t>(x), kBlueWhiteRed.size() - 2);
      return lerp(kBlueWhiteRed[k], kBlueWhiteRed[k + 1], x - k);
    }
    case Colormap::Greys:
      return {t, t, t, 1.0};
  }
  return colors::grey;
}

RGBA ColorScale::operator()(double value) const {
  if (std::isnan(value)) return colormap(map, value);
  const double span = vmax - vmin;
  const double t = span > 0.0 ? (value - vmin) / span : 0.5;
  return colormap(map, t);
}

ColorScale ColorScale::centered(double center, double half_range, Colormap map) {
  return {map, center - half_range, center + half_range};
}

}  // namespace fdaqc::viz
