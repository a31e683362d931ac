#include "experiments/report/svg_canvas.hpp"

#include <fstream>
#include <stdexcept>
#include <vector>

namespace biped {

namespace {
const char* kStance = "#1f4e79";
const char* kSwing = "#d9822b";
const char* kTorso = "#555555";
}  // namespace

SvgCanvas::SvgCanvas(double x_min, double x_max, double y_min, double y_max, double pixels_per_m)
    : x_min_(x_min), y_max_(y_max), scale_(pixels_per_m), width_px_((x_max - x_min) * pixels_per_m),
      height_px_((y_max - y_min) * pixels_per_m) {
  body_.precision(5);
}

Point2 SvgCanvas::toPixels(Point2 w) const { return {(w.x() - x_min_) * scale_, (y_max_ - w.y()) * scale_}; }

void SvgCanvas::line(Point2 a, Point2 b, const std::string& colour, double width_px, double opacity) {
  const Point2 pa = toPixels(a), pb = toPixels(b);
  body_ << "<line x1='" << pa.x() << "' y1='" << pa.y() << "' x2='" << pb.x() << "' y2='" << pb.y() << "' stroke='"
        << colour << "' stroke-width='" << width_px << "' stroke-linecap='round' stroke-opacity='" << opacity << "'/>\n";
}

void SvgCanvas::circle(Point2 c, double radius_px, const std::string& fill, const std::string& stroke) {
  const Point2 p = toPixels(c);
  body_ << "<circle cx='" << p.x() << "' cy='" << p.y() << "' r='" << radius_px << "' fill='" << fill << "' stroke='"
        << stroke << "'/>\n";
}

void SvgCanvas::text(Point2 at, const std::string& s, double size_px, const std::string& colour) {
  const Point2 p = toPixels(at);
  body_ << "<text x='" << p.x() << "' y='" << p.y() << "' font-family='sans-serif' font-size='" << size_px
        << "' fill='" << colour << "'>" << s << "</text>\n";
}

void SvgCanvas::ground(double y) {
  const double x_max = x_min_ + width_px_ / scale_;
  line({x_min_, y}, {x_max, y}, "#7a6a53", 2.0);
  for (double x = x_min_; x < x_max; x += 0.05) line({x, y}, {x - 0.03, y - 0.03}, "#b5a58c", 1.0);
}

void SvgCanvas::stickFigure(const Posture& p, Point2 offset, double opacity, bool show_com, bool label_joints,
                            bool swap_leg_colours) {
  const char* stance = swap_leg_colours ? kSwing : kStance;
  const char* swing = swap_leg_colours ? kStance : kSwing;
  const auto colour = [&](int i) { return p.part[i] == 's' ? stance : p.part[i] == 'w' ? swing : kTorso; };
  // Thinner swing links than stance links so that coinciding legs (an upright posture) both show.
  for (int i = 0; i < p.n; ++i)
    line(p.joint[i] + offset, p.end[i] + offset, colour(i), p.part[i] == 's' ? 4 : p.part[i] == 'w' ? 2 : 6, opacity);
  for (int i = 0; i < p.n; ++i) circle(p.joint[i] + offset, 3, "white", colour(i));
  circle(p.swing_contact + offset, 3, "white", swing);
  if (show_com) {
    for (int i = 0; i < p.n; ++i) {
      const Point2 w = p.com[i] + offset;
      const double d = 4.0 / scale_;
      line({w.x() - d, w.y()}, {w.x() + d, w.y()}, "#c00000", 1.5, opacity);
      line({w.x(), w.y() - d}, {w.x(), w.y() + d}, "#c00000", 1.5, opacity);
    }
  }
  if (label_joints) {
    // Joints at one point (the hip) share a label: "4,5".
    std::vector<bool> done(p.n, false);
    for (int j = 0; j < p.n; ++j) {
      if (done[j]) continue;
      std::string name = std::to_string(j);
      for (int k = j + 1; k < p.n; ++k)
        if ((p.joint[k] - p.joint[j]).norm() < 1e-9) {
          name += "," + std::to_string(k);
          done[k] = true;
        }
      const double side = p.part[j] == 's' ? -0.06 : 0.02;
      text(p.joint[j] + offset + Point2(side, 0.01), name, 11);
    }
    text(p.swing_contact + offset + Point2(0.02, 0.01), "c", 11);
  }
}

std::string SvgCanvas::str() const {
  std::ostringstream os;
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width_px_ << "' height='" << height_px_
     << "' viewBox='0 0 " << width_px_ << " " << height_px_ << "'>\n<rect width='100%' height='100%' fill='white'/>\n"
     << body_.str() << "</svg>\n";
  return os.str();
}

void SvgCanvas::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write SVG file");
  out << str();
}

}  // namespace biped
