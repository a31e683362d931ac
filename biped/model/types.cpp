#include "biped/model/types.hpp"

#include <stdexcept>

namespace biped {

Stance otherStance(Stance s) { return s == Stance::Right ? Stance::Left : Stance::Right; }

std::string toString(Stance s) { return s == Stance::Right ? "right" : "left"; }

Stance stanceFromString(const std::string& text) {
  if (text == "right") return Stance::Right;
  if (text == "left") return Stance::Left;
  throw std::invalid_argument("stance '" + text + "' is not valid; valid: right, left");
}

}  // namespace biped
