// A minimal SVG writer for pictures of the robot: a world-to-pixel map (x forward, y up, metres)
// and the stick figure of one posture. Used by `biped model --svg`, `biped gait --svg` and the
// reproduction report, so every picture of the robot looks the same.
#pragma once

#include "biped/model/chain_geometry.hpp"

#include <sstream>
#include <string>

namespace biped {

class SvgCanvas {
 public:
  // World window [x_min, x_max] x [y_min, y_max] in metres, drawn `pixels_per_m` to the metre.
  SvgCanvas(double x_min, double x_max, double y_min, double y_max, double pixels_per_m);

  void line(Point2 a, Point2 b, const std::string& colour, double width_px, double opacity = 1.0);
  void circle(Point2 c, double radius_px, const std::string& fill, const std::string& stroke = "none");
  void text(Point2 at, const std::string& s, double size_px, const std::string& colour = "#333");
  void ground(double y = 0.0);
  // Links as lines (stance leg dark, swing leg light, torso in between), joints as circles,
  // centres of mass as small crosses when `show_com`. `offset` shifts the whole figure (world
  // position of the stance pivot). `swap_leg_colours` gives the stance leg the swing leg's colour
  // and vice versa (still thick and thin), so that a picture over several steps can colour each
  // physical leg the same across stance exchanges.
  void stickFigure(const Posture& p, Point2 offset, double opacity, bool show_com, bool label_joints,
                   bool swap_leg_colours = false);

  std::string str() const;
  void save(const std::string& path) const;  // throws std::runtime_error naming the path

 private:
  Point2 toPixels(Point2 w) const;
  double x_min_, y_max_, scale_, width_px_, height_px_;
  std::ostringstream body_;
};

}  // namespace biped
