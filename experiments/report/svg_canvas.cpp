#include "experiments/report/svg_canvas.hpp"
#include "biped/support/atomic_file.hpp"
#include "biped/support/xml_text.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace biped {

namespace {
const char* kStance = "#1f4e79";
const char* kSwing = "#d9822b";
const char* kTorso = "#555555";
const char* kCom = "#c00000";

// A tick value without trailing zeros: 0.5, 1, 1.25, -0.2.
std::string tickLabel(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}
}  // namespace

const char* SvgCanvas::stanceColour() { return kStance; }
const char* SvgCanvas::swingColour() { return kSwing; }
const char* SvgCanvas::torsoColour() { return kTorso; }
const char* SvgCanvas::comColour() { return kCom; }

SvgCanvas::SvgCanvas(double x_min, double x_max, double y_min, double y_max, double pixels_per_m, SvgMargins margins)
    : x_min_(x_min), x_max_(x_max), y_min_(y_min), y_max_(y_max), scale_(pixels_per_m), margins_(margins),
      width_px_((x_max - x_min) * pixels_per_m + margins.left + margins.right),
      height_px_((y_max - y_min) * pixels_per_m + margins.top + margins.bottom) {
  body_.precision(5);
}

Point2 SvgCanvas::toPixels(Point2 w) const {
  return {margins_.left + (w.x() - x_min_) * scale_, margins_.top + (y_max_ - w.y()) * scale_};
}

void SvgCanvas::pixelLine(double x1, double y1, double x2, double y2, const std::string& colour, double width_px,
                          double opacity, const std::string& dash) {
  body_ << "<line x1='" << x1 << "' y1='" << y1 << "' x2='" << x2 << "' y2='" << y2 << "' stroke='" << colour
        << "' stroke-width='" << width_px << "' stroke-linecap='" << (dash.empty() ? "round" : "butt")
        << "' stroke-opacity='" << opacity << "'";
  if (!dash.empty()) body_ << " stroke-dasharray='" << dash << "'";
  body_ << "/>\n";
}

void SvgCanvas::line(Point2 a, Point2 b, const std::string& colour, double width_px, double opacity,
                     const std::string& dash) {
  const Point2 pa = toPixels(a), pb = toPixels(b);
  pixelLine(pa.x(), pa.y(), pb.x(), pb.y(), colour, width_px, opacity, dash);
}

void SvgCanvas::circle(Point2 c, double radius_px, const std::string& fill, const std::string& stroke) {
  const Point2 p = toPixels(c);
  body_ << "<circle cx='" << p.x() << "' cy='" << p.y() << "' r='" << radius_px << "' fill='" << fill << "' stroke='"
        << stroke << "'/>\n";
}

void SvgCanvas::text(Point2 at, const std::string& s, double size_px, const std::string& colour,
                     const std::string& anchor) {
  const Point2 p = toPixels(at);
  textAtPixels(p.x(), p.y(), s, size_px, colour, anchor);
}

void SvgCanvas::textAtPixels(double x_px, double y_px, const std::string& s, double size_px, const std::string& colour,
                             const std::string& anchor) {
  body_ << "<text x='" << x_px << "' y='" << y_px << "' font-family='sans-serif' font-size='" << size_px
        << "' fill='" << colour << "'";
  if (anchor != "start") body_ << " text-anchor='" << anchor << "'";
  body_ << ">" << xmlEscaped(s) << "</text>\n";
}

void SvgCanvas::ground(double y) {
  line({x_min_, y}, {x_max_, y}, "#7a6a53", 2.0);
  for (double x = x_min_ + 0.03; x < x_max_; x += 0.05) line({x, y}, {x - 0.03, y - 0.03}, "#b5a58c", 1.0);
}

void SvgCanvas::axes(double tick_m) {
  if (tick_m <= 0) {
    const double span = std::max(x_max_ - x_min_, y_max_ - y_min_);
    tick_m = 1.0;
    for (double t : {0.1, 0.2, 0.25, 0.5, 1.0})
      if (span / t <= 12) {
        tick_m = t;
        break;
      }
  }
  const Point2 lo = toPixels({x_min_, y_min_}), hi = toPixels({x_max_, y_max_});
  const double tick_px = 5, font = 11;
  // Ticks at the multiples of tick_m inside the window, faint grid lines through them.
  for (double x = std::ceil(x_min_ / tick_m - 1e-9) * tick_m; x <= x_max_ + 1e-9; x += tick_m) {
    const double px = toPixels({x, 0}).x();
    pixelLine(px, hi.y(), px, lo.y(), "#e4e4e4", 0.8);
    pixelLine(px, lo.y(), px, lo.y() + tick_px, "#333", 1.0);
    textAtPixels(px, lo.y() + tick_px + font, tickLabel(x), font, "#333", "middle");
  }
  for (double y = std::ceil(y_min_ / tick_m - 1e-9) * tick_m; y <= y_max_ + 1e-9; y += tick_m) {
    const double py = toPixels({0, y}).y();
    pixelLine(lo.x(), py, hi.x(), py, "#e4e4e4", 0.8);
    pixelLine(lo.x() - tick_px, py, lo.x(), py, "#333", 1.0);
    textAtPixels(lo.x() - tick_px - 3, py + font / 3, tickLabel(y), font, "#333", "end");
  }
  body_ << "<rect x='" << lo.x() << "' y='" << hi.y() << "' width='" << hi.x() - lo.x() << "' height='" << lo.y() - hi.y()
        << "' fill='none' stroke='#333' stroke-width='1'/>\n";
  textAtPixels((lo.x() + hi.x()) / 2, lo.y() + tick_px + 2.4 * font, "x (m)", 12, "#333", "middle");
  body_ << "<text x='0' y='0' font-family='sans-serif' font-size='12' fill='#333' text-anchor='middle' transform='translate("
        << std::max(12.0, lo.x() - 42) << "," << (lo.y() + hi.y()) / 2 << ") rotate(-90)'>y (m)</text>\n";
}

void SvgCanvas::scaleBar(Point2 at, double length_m) {
  const Point2 a = toPixels(at), b = toPixels(at + Point2(length_m, 0));
  pixelLine(a.x(), a.y(), b.x(), b.y(), "#000", 2.0);
  pixelLine(a.x(), a.y() - 4, a.x(), a.y() + 4, "#000", 1.5);
  pixelLine(b.x(), b.y() - 4, b.x(), b.y() + 4, "#000", 1.5);
  textAtPixels((a.x() + b.x()) / 2, a.y() - 7, tickLabel(length_m) + " m", 11, "#000", "middle");
}

void SvgCanvas::legend(const std::vector<SvgLegendEntry>& entries, double x_px, double y_px, int columns,
                       double column_px) {
  if (entries.empty()) return;
  columns = std::max(1, columns);
  const int rows = static_cast<int>((entries.size() + columns - 1) / columns);
  const double row_px = 17, sample_px = 34, pad = 6;
  body_ << "<rect x='" << x_px << "' y='" << y_px << "' width='" << columns * column_px + 2 * pad << "' height='"
        << rows * row_px + 2 * pad << "' fill='white' fill-opacity='0.9' stroke='#999' stroke-width='0.8'/>\n";
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const SvgLegendEntry& e = entries[k];
    const double x = x_px + pad + static_cast<double>(k / rows) * column_px;
    const double y = y_px + pad + (static_cast<double>(k % rows) + 0.5) * row_px;
    if (e.width_px > 0) pixelLine(x + 2, y, x + sample_px - 2, y, e.colour, e.width_px, e.opacity, e.dash);
    if (e.marker_px > 0)
      body_ << "<circle cx='" << x + sample_px / 2 << "' cy='" << y << "' r='" << e.marker_px << "' fill='" << e.marker_fill
            << "' stroke='" << e.colour << "'/>\n";
    textAtPixels(x + sample_px + 6, y + 4, e.label, 11);
  }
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
      line({w.x() - d, w.y()}, {w.x() + d, w.y()}, kCom, 1.5, opacity);
      line({w.x(), w.y() - d}, {w.x(), w.y() + d}, kCom, 1.5, opacity);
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

void SvgCanvas::save(const std::string& path) const { writeFileAtomically(path, str()); }

}  // namespace biped
