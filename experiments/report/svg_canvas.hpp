// A minimal SVG writer for pictures of the robot: a world-to-pixel map (x forward, y up, metres)
// and the stick figure of one posture. Used by `biped model --svg`, `biped gait --svg` and the
// reproduction report, so every picture of the robot looks the same. Optional margins around the
// world window hold axes in metres (ticks, labels), a scale bar and a legend.
#pragma once

#include "biped/model/chain_geometry.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace biped {

// Pixels of free space around the world window (for axes, title and legend).
struct SvgMargins {
  double left = 0, right = 0, top = 0, bottom = 0;
};

// One row of SvgCanvas::legend: a line sample (`width_px` > 0; `dash` an SVG stroke-dasharray or
// empty) and/or a circle marker (`marker_px` > 0), then the label.
struct SvgLegendEntry {
  std::string label;
  std::string colour;
  double width_px = 0, opacity = 1.0, marker_px = 0;
  std::string dash;
  std::string marker_fill = "white";
};

class SvgCanvas {
 public:
  // World window [x_min, x_max] x [y_min, y_max] in metres, drawn `pixels_per_m` to the metre,
  // with `margins` pixels around it.
  SvgCanvas(double x_min, double x_max, double y_min, double y_max, double pixels_per_m, SvgMargins margins = {});

  // `dash`: an SVG stroke-dasharray ("6 3"), empty for a solid line.
  void line(Point2 a, Point2 b, const std::string& colour, double width_px, double opacity = 1.0,
            const std::string& dash = "");
  void circle(Point2 c, double radius_px, const std::string& fill, const std::string& stroke = "none");
  // `anchor`: SVG text-anchor (start, middle, end). The text is XML-escaped.
  void text(Point2 at, const std::string& s, double size_px, const std::string& colour = "#333",
            const std::string& anchor = "start");
  void ground(double y = 0.0);
  // Axes in metres along the left and bottom edges of the world window: a frame, ticks every
  // `tick_m` with their values, faint grid lines, and the labels "x (m)" and "y (m)" in the margins.
  // Draw it first: it lies under what follows. tick_m <= 0 chooses 0.1, 0.2, 0.25, 0.5 or 1 m.
  void axes(double tick_m = 0.0);
  // A scale bar of `length_m` metres whose left end is at `at` (world), labelled e.g. "0.1 m".
  void scaleBar(Point2 at, double length_m);
  // A framed legend, top left corner at pixel (x_px, y_px) of the picture, `columns` columns.
  void legend(const std::vector<SvgLegendEntry>& entries, double x_px, double y_px, int columns = 1,
              double column_px = 230);
  // Text at a pixel position of the picture (e.g. a title in the top margin).
  void textAtPixels(double x_px, double y_px, const std::string& s, double size_px, const std::string& colour = "#333",
                    const std::string& anchor = "start");
  // Links as lines (stance leg dark, swing leg light, torso in between), joints as circles,
  // centres of mass as small crosses when `show_com`. `offset` shifts the whole figure (world
  // position of the stance pivot). `swap_leg_colours` gives the stance leg the swing leg's colour
  // and vice versa (still thick and thin), so that a picture over several steps can colour each
  // physical leg the same across stance exchanges.
  void stickFigure(const Posture& p, Point2 offset, double opacity, bool show_com, bool label_joints,
                   bool swap_leg_colours = false);

  double widthPixels() const { return width_px_; }
  double heightPixels() const { return height_px_; }
  std::string str() const;
  void save(const std::string& path) const;  // throws std::runtime_error naming the path

  // The colours of stickFigure, for legends.
  static const char* stanceColour();
  static const char* swingColour();
  static const char* torsoColour();
  static const char* comColour();

 private:
  Point2 toPixels(Point2 w) const;
  void pixelLine(double x1, double y1, double x2, double y2, const std::string& colour, double width_px,
                 double opacity = 1.0, const std::string& dash = "");
  double x_min_, x_max_, y_min_, y_max_, scale_;
  SvgMargins margins_;
  double width_px_, height_px_;
  std::ostringstream body_;
};

}  // namespace biped
