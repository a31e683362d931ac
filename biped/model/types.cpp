#include "biped/model/types.hpp"

namespace biped {

Stance otherStance(Stance s) { return s == Stance::Right ? Stance::Left : Stance::Right; }

std::string toString(Stance s) { return enumName(kStanceNames, s); }

Stance stanceFromString(const std::string& text) { return parseEnum(kStanceNames, text, "stance"); }

}  // namespace biped
