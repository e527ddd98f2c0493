#pragma once
// A small SVG canvas in world coordinates (metres, y up).
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace taws {

class Svg {
 public:
  // World window [min, max] drawn at `pixels_per_metre`.
  Svg(double min_x, double min_y, double max_x, double max_y, double pixels_per_metre);

  void polygon(const std::vector<std::pair<double, double>>& points, const std::string& fill, double opacity = 1.0);
  void rect(double x0, double y0, double x1, double y1, const std::string& fill, double opacity = 1.0);
  void line(double x0, double y0, double x1, double y1, const std::string& stroke, double width_px,
            double opacity = 1.0);
  void polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke, double width_px,
                double opacity = 1.0);
  void circle(double x, double y, double radius_px, const std::string& fill, const std::string& stroke = "none",
              double stroke_px = 0.0, double opacity = 1.0);
  void text(double x, double y, const std::string& text, double size_px, const std::string& fill);
  void begin_group(const std::string& id);
  void end_group();
  std::string str() const;
  double width_px() const { return width_; }
  double height_px() const { return height_; }

 private:
  double px(double x) const { return (x - min_x_) * scale_; }
  double py(double y) const { return (max_y_ - y) * scale_; }
  double min_x_, max_y_, scale_, width_, height_;
  std::ostringstream body_;
};

std::string xml_escape(const std::string& text);

}  // namespace taws
