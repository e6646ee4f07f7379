#include "fdaqc/io/image_outline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"

namespace fdaqc::io {

namespace {

// Disk morphology. Small radii use an elliptic structuring element; large ones go through an
// exact Euclidean distance transform (disk = {d <= r}), whose cost does not grow with the
// radius: an 81x81 element costs ~6x more on a wing image.
constexpr int kMaxKernelRadius = 7;

cv::Mat disk(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

cv::Mat dilate_disk(const cv::Mat& mask, int r) {
  cv::Mat out;
  if (r <= kMaxKernelRadius) {
    cv::dilate(mask, out, disk(r));
    return out;
  }
  cv::Mat background, dist;
  cv::compare(mask, 0, background, cv::CMP_EQ);  // distance to the nearest object pixel
  cv::distanceTransform(background, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::compare(dist, r + 1e-3, out, cv::CMP_LE);
  return out;
}

cv::Mat erode_disk(const cv::Mat& mask, int r) {
  cv::Mat out;
  if (r <= kMaxKernelRadius) {
    cv::erode(mask, out, disk(r));
    return out;
  }
  cv::Mat dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::compare(dist, r + 1e-3, out, cv::CMP_GT);
  return out;
}

cv::Mat close_disk(const cv::Mat& mask, int r) { return erode_disk(dilate_disk(mask, r), r); }
cv::Mat open_disk(const cv::Mat& mask, int r) { return dilate_disk(erode_disk(mask, r), r); }

/// Mask of the largest 8-connected component (ties: lowest label, i.e. first in raster order,
/// which does not depend on where the object sits). Empty mask if there is none.
cv::Mat largest_component(const cv::Mat& mask, int* count = nullptr) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  if (count) *count = n - 1;
  int best = 0, best_area = 0;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area > best_area) best_area = area, best = i;
  }
  if (best == 0) return cv::Mat::zeros(mask.size(), CV_8UC1);
  cv::Mat out;
  cv::compare(labels, best, out, cv::CMP_EQ);
  return out;
}

/// Fills background regions not connected (4-connected) to the padded border; returns the
/// number of pixels filled. The mask must have a background frame (it is padded).
long fill_holes_in_place(cv::Mat& mask) {
  cv::Mat flood = mask.clone();
  cv::floodFill(flood, cv::Point(0, 0), cv::Scalar(255), nullptr, cv::Scalar(), cv::Scalar(), 4);
  cv::Mat holes;
  cv::compare(flood, 0, holes, cv::CMP_EQ);
  const long area = cv::countNonZero(holes);
  mask |= holes;
  return area;
}

/// Circular Gaussian smoothing of a closed chain of points (sigma in samples).
std::vector<cv::Point2d> smooth_closed(const std::vector<cv::Point>& chain, double sigma) {
  const int n = static_cast<int>(chain.size());
  std::vector<cv::Point2d> out(chain.begin(), chain.end());
  if (sigma <= 0.0 || n < 5) return out;
  // The kernel must fit in the chain so the wrap-around padding is well defined.
  sigma = std::min(sigma, (n - 1) / 6.0);
  if (sigma <= 0.0) return out;
  const int half = static_cast<int>(std::ceil(3.0 * sigma));
  cv::Mat pts(n, 1, CV_64FC2, out.data());
  cv::Mat padded, blurred;
  cv::copyMakeBorder(pts, padded, half, half, 0, 0, cv::BORDER_WRAP);
  const cv::Mat kernel = cv::getGaussianKernel(2 * half + 1, sigma, CV_64F);
  cv::sepFilter2D(padded, blurred, CV_64F, cv::Mat::ones(1, 1, CV_64F), kernel, cv::Point(-1, -1),
                  0, cv::BORDER_REPLICATE);
  std::vector<cv::Point2d> result(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) result[static_cast<size_t>(i)] = blurred.at<cv::Point2d>(i + half, 0);
  return result;
}

/// Moves each point of a closed chain by `distance` along its outward normal.
void offset_outward(std::vector<cv::Point2d>& p, double distance) {
  const size_t n = p.size();
  if (n < 3) return;
  double twice_area = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    twice_area += a.x * b.y - b.x * a.y;
  }
  // With positive shoelace area the interior lies to the algebraic left of the travel
  // direction, whatever the handedness of the frame; the outward normal is (t.y, -t.x).
  const double sign = twice_area >= 0.0 ? 1.0 : -1.0;
  std::vector<cv::Point2d> moved(n);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2d t = p[(i + 1) % n] - p[(i + n - 1) % n];
    const double len = std::hypot(t.x, t.y);
    moved[i] = p[i];
    if (len > 0.0) moved[i] += cv::Point2d(sign * t.y, -sign * t.x) * (distance / len);
  }
  p = std::move(moved);
}

template <class T>
void take_preset(T& field, const T& default_value, const T& preset_value) {
  if (field == default_value) field = preset_value;
}

}  // namespace

ImageOutlineOptions bee_wing_outline_options() {
  ImageOutlineOptions o;
  o.preset = "bee_wing";
  // Triangle: the background peak dominates and the membrane is a faint shoulder next to it;
  // Otsu would split veins from membrane instead.
  o.threshold = "triangle";
  // Transmitted light: the wing is darker than the background in every image.
  o.polarity = "dark";
  o.blur_sigma = 1.0;
  // Saturated (255) backgrounds put the triangle threshold at 250-252; keep 4 levels away.
  o.min_contrast = 4.0;
  o.close_radius = 2;
  // Detaches legs and debris touching the wing through a few pixels.
  o.open_radius = 5;
  // Keep the opened shape: dust and marginal hairs stuck to the margin would otherwise come
  // back and be bridged by the smoothing below.
  o.open_restore = false;
  // Bridges washed-out stretches of the hind margin.
  o.smooth_radius = 40;
  o.contour_sigma = 2.0;
  return o;
}

ImageOutlineOptions leaf_scan_outline_options() {
  ImageOutlineOptions o;
  o.preset = "leaf_scan";
  // Opening by 3 px removes thin petioles: at 200 samples their two sides would cross.
  o.open_radius = 3;
  return o;
}

ImageOutlineOptions ImageOutlineOptions::resolved() const {
  ImageOutlineOptions r = *this;
  if (preset == "none") return r;
  if (preset != "bee_wing" && preset != "leaf_scan")
    throw ConfigError("preset: unknown value '" + preset +
                      "'; valid choices: bee_wing, "
                      "leaf_scan, none");
  const ImageOutlineOptions d;
  const ImageOutlineOptions p =
      preset == "bee_wing" ? bee_wing_outline_options() : leaf_scan_outline_options();
  take_preset(r.threshold, d.threshold, p.threshold);
  take_preset(r.threshold_value, d.threshold_value, p.threshold_value);
  take_preset(r.polarity, d.polarity, p.polarity);
  take_preset(r.blur_sigma, d.blur_sigma, p.blur_sigma);
  take_preset(r.min_contrast, d.min_contrast, p.min_contrast);
  take_preset(r.close_radius, d.close_radius, p.close_radius);
  take_preset(r.fill_holes, d.fill_holes, p.fill_holes);
  take_preset(r.open_radius, d.open_radius, p.open_radius);
  take_preset(r.open_restore, d.open_restore, p.open_restore);
  take_preset(r.smooth_radius, d.smooth_radius, p.smooth_radius);
  take_preset(r.contour_sigma, d.contour_sigma, p.contour_sigma);
  take_preset(r.pixel_edge, d.pixel_edge, p.pixel_edge);
  return r;
}

std::string ImageOutlineReport::summary() const {
  std::ostringstream s;
  s << width << "x" << height << " px, threshold " << threshold
    << (threshold_capped ? " (capped)" : "") << " (" << polarity << " object, background "
    << background_level << "), " << components << (components == 1 ? " component" : " components")
    << ", holes filled " << filled_hole_area << " px, kept " << kept_area << " px"
    << (touches_border ? " (touches the border)" : "") << ", " << boundary_points
    << " boundary points";
  return s.str();
}

ImageOutline outline_from_image(const std::filesystem::path& path,
                                const ImageOutlineOptions& options) {
  const GreyImage image = read_grey_image(path);
  return outline_from_image(image, options, path.string());
}

ImageOutline outline_from_image(const GreyImage& image, const ImageOutlineOptions& options,
                                const std::string& what) {
  const ImageOutlineOptions o = options.resolved();
  config::validate_options(o, "image");
  if (image.empty() ||
      image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height))
    throw InputError(what + ": empty or inconsistent image buffer");
  const int w = image.width, h = image.height;
  ImageOutline result;
  ImageOutlineReport& rep = result.report;
  rep.width = w;
  rep.height = h;

  const cv::Mat grey(h, w, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat s = grey;
  if (o.blur_sigma > 0.0)
    cv::GaussianBlur(grey, s, cv::Size(0, 0), o.blur_sigma, o.blur_sigma, cv::BORDER_REPLICATE);

  // 1. Threshold: pixels > t are "light".
  cv::Mat scratch;
  double t = o.threshold_value;
  if (o.threshold == "otsu") {
    t = cv::threshold(s, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    // Otsu's optimum is a fixed point of t = (mean below + mean above) / 2. On near-binary
    // images (JPEG silhouettes) its criterion is flat between the two peaks and OpenCV returns
    // the first grey level (1), which counts JPEG ringing as object; one such step moves the
    // threshold to the middle of the plateau and leaves well-posed histograms alone.
    cv::Mat above;
    cv::compare(s, t, above, cv::CMP_GT);
    cv::Mat below;
    cv::bitwise_not(above, below);
    if (cv::countNonZero(above) > 0 && cv::countNonZero(below) > 0)
      t = std::floor(0.5 * (cv::mean(s, below)[0] + cv::mean(s, above)[0]));
  } else if (o.threshold == "triangle")
    t = cv::threshold(s, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_TRIANGLE);
  cv::Mat light;
  cv::threshold(s, light, t, 255, cv::THRESH_BINARY);

  // 2. Polarity: the object is the side that touches the border less (then the minority).
  bool dark = o.polarity == "dark";
  if (o.polarity == "auto") {
    long border_light = cv::countNonZero(light.row(0)) + cv::countNonZero(light.col(0));
    if (h > 1) border_light += cv::countNonZero(light.row(h - 1));
    if (w > 1) border_light += cv::countNonZero(light.col(w - 1));
    long border_total = 2L * w + 2L * h;
    const long border_dark = border_total - border_light;
    if (border_light != border_dark) {
      dark = border_light > border_dark;
    } else {
      const long total_light = cv::countNonZero(light);
      dark = total_light > static_cast<long>(w) * h - total_light;
    }
  }
  rep.polarity = dark ? "dark" : "light";

  // 3. Background level = mode of the background side; optional minimum contrast.
  auto background_mode = [&](const cv::Mat& object) {
    cv::Mat background_mask;
    cv::bitwise_not(object, background_mask);
    const int channels[] = {0};
    const int bins[] = {256};
    const float range[] = {0.f, 256.f};
    const float* ranges[] = {range};
    cv::Mat hist;
    cv::calcHist(&s, 1, channels, background_mask, hist, 1, bins, ranges);
    cv::Point peak;
    cv::minMaxLoc(hist, nullptr, nullptr, nullptr, &peak);
    return static_cast<double>(peak.y);
  };
  cv::Mat mask;
  if (dark)
    cv::bitwise_not(light, mask);
  else
    mask = light;
  rep.background_level = background_mode(mask);
  if (o.min_contrast > 0.0) {
    const double limit =
        dark ? rep.background_level - o.min_contrast : rep.background_level + o.min_contrast;
    if ((dark && t > limit) || (!dark && t < limit)) {
      t = limit;
      rep.threshold_capped = true;
      cv::threshold(s, light, t, 255, cv::THRESH_BINARY);
      if (dark)
        cv::bitwise_not(light, mask);
      else
        mask = light;
    }
  }
  rep.threshold = t;
  const long object_pixels = cv::countNonZero(mask);
  {
    std::ostringstream where;
    where << what << ": ";
    if (object_pixels == 0)
      throw InputError(where.str() + "empty mask: no " + rep.polarity + " pixel at threshold " +
                       std::to_string(t) + " (check threshold/polarity)");
    if (object_pixels == static_cast<long>(w) * h)
      throw InputError(where.str() + "the mask covers the whole image at threshold " +
                       std::to_string(t) + " (check threshold/polarity)");
  }

  // 4. Morphology on a zero-padded mask: the image lies on an infinite background, so results
  // do not depend on the distance of the object from the border.
  const int pad = std::max({o.close_radius, o.open_radius + 1, o.smooth_radius}) + 2;
  cv::Mat m;
  cv::copyMakeBorder(mask, m, pad, pad, pad, pad, cv::BORDER_CONSTANT, cv::Scalar(0));
  if (o.close_radius > 0) m = close_disk(m, o.close_radius);
  {
    cv::Mat labels;
    rep.components = cv::connectedComponents(m, labels, 8, CV_32S) - 1;
  }
  if (o.fill_holes) rep.filled_hole_area = fill_holes_in_place(m);

  // 5. The largest component, chosen on an opened mask if asked.
  cv::Mat keep;
  if (o.open_radius > 0) {
    const cv::Mat opened = open_disk(m, o.open_radius);
    // An object thinner than the opening disappears; then choose on the mask itself.
    keep = cv::countNonZero(opened) > 0 ? largest_component(opened) : largest_component(m);
    if (o.open_restore) {
      const cv::Mat grown = dilate_disk(keep, o.open_radius + 1);
      keep = largest_component(grown & m);
    }
  } else {
    keep = largest_component(m);
  }
  if (o.smooth_radius > 0) {
    keep = close_disk(keep, o.smooth_radius);
    if (o.fill_holes) fill_holes_in_place(keep);
    keep = largest_component(keep);
  }
  rep.kept_area = cv::countNonZero(keep);
  {
    const cv::Mat inner = keep(cv::Rect(pad, pad, w, h));
    rep.touches_border =
        cv::countNonZero(inner.row(0)) > 0 || cv::countNonZero(inner.row(h - 1)) > 0 ||
        cv::countNonZero(inner.col(0)) > 0 || cv::countNonZero(inner.col(w - 1)) > 0;
  }

  // 6. Outer boundary (pixel centres), smoothed, moved to the pixel edges.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(keep, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  size_t best = 0;
  double best_area = -1.0;
  for (size_t i = 0; i < contours.size(); ++i) {
    const double a = std::abs(cv::contourArea(contours[i]));
    if (a > best_area) best_area = a, best = i;
  }
  if (contours.empty() || contours[best].size() < 3)
    throw InputError(what + ": the object is too small to trace (" + std::to_string(rep.kept_area) +
                     " px)");
  std::vector<cv::Point2d> chain = smooth_closed(contours[best], o.contour_sigma);
  if (o.pixel_edge) offset_outward(chain, 0.5);
  rep.boundary_points = static_cast<int>(chain.size());

  // 7. Pixel -> y-up coordinates (docs/method.md §1), counter-clockwise.
  result.frame.width = w;
  result.frame.height = h;
  result.frame.scale = 1.0;
  result.frame.image_path = what;
  Points2 pts(static_cast<Eigen::Index>(chain.size()), 2);
  for (size_t i = 0; i < chain.size(); ++i) {
    const Vec2 q = pixel_to_specimen(result.frame, chain[i].x - pad, chain[i].y - pad);
    pts.row(static_cast<Eigen::Index>(i)) = q.transpose();
  }
  result.outline.points = std::move(pts);
  orient_counter_clockwise(result.outline);
  return result;
}

}  // namespace fdaqc::io
