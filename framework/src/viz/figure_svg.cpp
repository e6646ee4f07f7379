// Text of the figure renderer: the Painter draws labels with Cairo (PNG, PDF: real text) or
// records them for the SVG writer, which adds them to Cairo's SVG document as <text> elements.
// Cairo's SVG surface turns all text into glyph outlines (<path>s in <defs>), so labels could not
// be edited in Inkscape or Illustrator; geometry still comes from Cairo, the same code as for PNG
// and PDF, and only the text is serialised here (docs/dependencies.md, docs/figures.md).
#include <cmath>
#include <cstdio>
#include <numbers>

#include "figure_internal.h"

namespace fdaqc::viz::detail {

void Painter::text(const std::string& s, double x, double y, double ha, double va, double size,
                   const RGBA& color, bool bold, double angle, const RGBA& halo,
                   double halo_width) const {
  if (s.empty()) return;
  font(size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, s.c_str(), &e);
  const double baseline = va <= 0.0 ? 0.74 * size : va >= 1.0 ? -0.22 * size : 0.36 * size;
  if (record_ != nullptr) {
    double px = x, py = y, ux = 1.0, uy = 0.0;
    cairo_user_to_device(cr_, &px, &py);
    cairo_user_to_device_distance(cr_, &ux, &uy);
    const double scale = std::hypot(ux, uy);
    TextRecord r;
    r.text = s;
    r.x = px, r.y = py;
    r.angle = angle + std::atan2(uy, ux);
    const bool named = ha == 0.0 || ha == 0.5 || ha == 1.0;
    r.ha = named ? ha : 0.0;
    r.dx = named ? 0.0 : -ha * e.x_advance * scale;
    r.baseline = baseline * scale;
    r.size = size * scale;
    r.bold = bold;
    r.color = color;
    r.halo = halo;
    r.halo_width = halo_width * scale;
    record_->push_back(std::move(r));
    return;
  }
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, angle);
  if (halo.a > 0.0 && halo_width > 0.0) {
    cairo_move_to(cr_, -ha * e.x_advance, baseline);
    cairo_text_path(cr_, s.c_str());
    set_color(cr_, halo);
    cairo_set_line_width(cr_, halo_width);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_stroke(cr_);
  }
  cairo_move_to(cr_, -ha * e.x_advance, baseline);
  set_color(cr_, color);
  cairo_show_text(cr_, s.c_str());  // real text in PDF (a path would not be editable)
  cairo_restore(cr_);
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

// "fill" / "stroke" colour attributes: rgb() plus an opacity when not opaque.
std::string paint(const char* what, const RGBA& c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, " %s=\"rgb(%d,%d,%d)\"", what,
                static_cast<int>(std::lround(255 * c.r)), static_cast<int>(std::lround(255 * c.g)),
                static_cast<int>(std::lround(255 * c.b)));
  std::string s = buf;
  if (c.a < 1.0) s += std::string(" ") + what + "-opacity=\"" + num(c.a) + "\"";
  return s;
}

}  // namespace

std::string add_svg_text(const std::string& svg, const std::vector<TextRecord>& texts,
                         const std::string& family) {
  std::string layer = "<g id=\"text\" font-family=\"" + xml_escape(family) + ", sans-serif\">\n";
  for (const TextRecord& t : texts) {
    std::string el = "<text xml:space=\"preserve\"";
    const double deg = t.angle * 180.0 / std::numbers::pi;
    if (std::abs(deg) < 1e-9) {
      el += " x=\"" + num(t.x + t.dx) + "\" y=\"" + num(t.y + t.baseline) + "\"";
    } else {
      el += " transform=\"translate(" + num(t.x) + " " + num(t.y) + ") rotate(" + num(deg) +
            ")\" x=\"" + num(t.dx) + "\" y=\"" + num(t.baseline) + "\"";
    }
    el += " font-size=\"" + num(t.size) + "\"";
    if (t.bold) el += " font-weight=\"bold\"";
    if (t.ha == 0.5) el += " text-anchor=\"middle\"";
    if (t.ha == 1.0) el += " text-anchor=\"end\"";
    el += paint("fill", t.color);
    if (t.halo.a > 0.0 && t.halo_width > 0.0)
      el += paint("stroke", t.halo) + " stroke-width=\"" + num(t.halo_width) +
            "\" stroke-linejoin=\"round\" paint-order=\"stroke\"";
    el += ">" + xml_escape(t.text) + "</text>\n";
    layer += el;
  }
  layer += "</g>\n";
  const std::size_t end = svg.rfind("</svg>");
  if (end == std::string::npos) return svg + layer;  // not reached for Cairo's output
  return svg.substr(0, end) + layer + svg.substr(end);
}

}  // namespace fdaqc::viz::detail
