// Categorical scatter plots: one marker shape per shape category, one colour per colour
// category, and the legend that names both.
#include <iterator>

#include "fdaqc/core/errors.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc::viz {

void scatter_by_category(Panel& panel, const Points2& xy, const std::vector<int>& shape_category,
                         const std::vector<int>& color_category,
                         const std::vector<std::string>& shape_names,
                         const std::vector<std::string>& color_names,
                         const std::string& shape_title, const std::string& color_title,
                         double marker_size, const std::vector<RGBA>& palette) {
  const auto n = static_cast<std::size_t>(xy.rows());
  if (shape_category.size() != n || color_category.size() != n)
    throw InputError("viz: scatter_by_category: " + std::to_string(n) + " points but " +
                     std::to_string(shape_category.size()) + " shape and " +
                     std::to_string(color_category.size()) + " colour categories");
  int n_shape = 0, n_color = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (shape_category[i] < 0 || color_category[i] < 0)
      throw InputError("viz: scatter_by_category: negative category at point " + std::to_string(i));
    n_shape = std::max(n_shape, shape_category[i] + 1);
    n_color = std::max(n_color, color_category[i] + 1);
  }
  auto color_of = [&](int c) {
    return static_cast<std::size_t>(c) < palette.size() ? palette[static_cast<std::size_t>(c)]
                                                        : category_color(c);
  };
  auto name = [](const std::vector<std::string>& names, int k) {
    return static_cast<std::size_t>(k) < names.size() ? names[k] : std::to_string(k);
  };
  // One points() call per (shape, colour) pair keeps the SVG grouped and the order stable.
  for (int s = 0; s < n_shape; ++s)
    for (int c = 0; c < n_color; ++c) {
      std::vector<Eigen::Index> rows;
      for (std::size_t i = 0; i < n; ++i)
        if (shape_category[i] == s && color_category[i] == c) rows.push_back(i);
      if (rows.empty()) continue;
      Points2 p(rows.size(), 2);
      for (std::size_t k = 0; k < rows.size(); ++k) p.row(k) = xy.row(rows[k]);
      panel.points(p, category_marker_style(s, color_of(c), marker_size));
    }
  panel.add_legend_entry({shape_title, std::nullopt, std::nullopt, true});
  for (int s = 0; s < n_shape; ++s)
    panel.add_legend_entry({name(shape_names, s), std::nullopt,
                            category_marker_style(s, colors::grey, marker_size), false});
  panel.add_legend_entry({color_title, std::nullopt, std::nullopt, true});
  for (int c = 0; c < n_color; ++c)
    panel.add_legend_entry(
        {name(color_names, c), std::nullopt,
         MarkerStyle{Marker::Circle, marker_size, color_of(c), colors::white, 0.8}, false});
  panel.set_legend(LegendPosition::OutsideRight);
}

MarkerStyle category_marker_style(int i, const RGBA& color, double size) {
  // The first cycle of shapes is filled with a white rim; the second is hollow (a ring in the
  // colour), so 14 categories stay distinct; the line shapes (plus, cross) have no hollow form
  // and repeat.
  const int n = kCategoryMarkers;
  const bool hollow = ((i % (2 * n)) + 2 * n) % (2 * n) >= n;
  if (hollow) return MarkerStyle{category_marker(i), size, colors::transparent, color, 1.8};
  return MarkerStyle{category_marker(i), size, color, colors::white, 0.8};
}

Marker category_marker(int i) {
  static constexpr Marker kOrder[] = {Marker::Circle,  Marker::Square,       Marker::TriangleUp,
                                      Marker::Diamond, Marker::TriangleDown, Marker::Plus,
                                      Marker::Cross};
  static_assert(std::size(kOrder) == kCategoryMarkers);
  const int n = static_cast<int>(std::size(kOrder));
  return kOrder[((i % n) + n) % n];
}

}  // namespace fdaqc::viz
