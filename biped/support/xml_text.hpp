// Text inside XML, SVG and HTML (exported URDF/MJCF, the SVG canvas, the walk page): the five characters XML reserves replaced by their entities, so a
// title or label with '<' or '&' (a file name, "alpha < 1") cannot break the document.
#pragma once

#include <string>

namespace biped {

inline std::string xmlEscaped(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '\'': out += "&apos;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace biped
