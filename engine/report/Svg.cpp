#include "taws/report/Svg.h"

#include <cstdio>

namespace taws {

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}
}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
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

Svg::Svg(double min_x, double min_y, double max_x, double max_y, double pixels_per_metre)
    : min_x_(min_x), max_y_(max_y), scale_(pixels_per_metre) {
  width_ = (max_x - min_x) * scale_;
  height_ = (max_y - min_y) * scale_;
}

void Svg::polygon(const std::vector<std::pair<double, double>>& points, const std::string& fill, double opacity) {
  body_ << "<polygon points=\"";
  for (const auto& [x, y] : points) body_ << num(px(x)) << ',' << num(py(y)) << ' ';
  body_ << "\" fill=\"" << fill << "\"";
  if (opacity < 1.0) body_ << " fill-opacity=\"" << num(opacity) << "\"";
  body_ << "/>\n";
}

void Svg::rect(double x0, double y0, double x1, double y1, const std::string& fill, double opacity) {
  body_ << "<rect x=\"" << num(px(x0)) << "\" y=\"" << num(py(y1)) << "\" width=\"" << num((x1 - x0) * scale_)
        << "\" height=\"" << num((y1 - y0) * scale_) << "\" fill=\"" << fill << "\"";
  if (opacity < 1.0) body_ << " fill-opacity=\"" << num(opacity) << "\"";
  body_ << "/>\n";
}

void Svg::line(double x0, double y0, double x1, double y1, const std::string& stroke, double width_px, double opacity) {
  body_ << "<line x1=\"" << num(px(x0)) << "\" y1=\"" << num(py(y0)) << "\" x2=\"" << num(px(x1)) << "\" y2=\""
        << num(py(y1)) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << num(width_px) << "\"";
  if (opacity < 1.0) body_ << " stroke-opacity=\"" << num(opacity) << "\"";
  body_ << "/>\n";
}

void Svg::polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke, double width_px,
                   double opacity) {
  body_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << num(width_px)
        << "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (opacity < 1.0) body_ << " stroke-opacity=\"" << num(opacity) << "\"";
  body_ << " points=\"";
  for (const auto& [x, y] : points) body_ << num(px(x)) << ',' << num(py(y)) << ' ';
  body_ << "\"/>\n";
}

void Svg::circle(double x, double y, double radius_px, const std::string& fill, const std::string& stroke,
                 double stroke_px, double opacity) {
  body_ << "<circle cx=\"" << num(px(x)) << "\" cy=\"" << num(py(y)) << "\" r=\"" << num(radius_px) << "\" fill=\""
        << fill << "\"";
  if (stroke != "none") body_ << " stroke=\"" << stroke << "\" stroke-width=\"" << num(stroke_px) << "\"";
  if (opacity < 1.0) body_ << " opacity=\"" << num(opacity) << "\"";
  body_ << "/>\n";
}

void Svg::text(double x, double y, const std::string& t, double size_px, const std::string& fill) {
  body_ << "<text x=\"" << num(px(x)) << "\" y=\"" << num(py(y)) << "\" font-family=\"sans-serif\" font-size=\""
        << num(size_px) << "\" fill=\"" << fill << "\">" << xml_escape(t) << "</text>\n";
}

void Svg::begin_group(const std::string& id) {
  body_ << "<g id=\"" << xml_escape(id) << "\">\n";
}
void Svg::end_group() {
  body_ << "</g>\n";
}

std::string Svg::str() const {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width_)
      << "\" height=\"" << num(height_) << "\" viewBox=\"0 0 " << num(width_) << ' ' << num(height_)
      << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

}  // namespace taws
