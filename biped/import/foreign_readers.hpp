// The readers of other formats (biped/model/robot_import.hpp): URDF through urdfdom, MJCF through
// MuJoCo's own compiler. A separate library (biped_import) because only the programs that offer
// `biped import` and `--robot FILE.urdf|.xml` link those two: the biped program and the Python
// module call registerForeignModelReaders() once at start.
#pragma once

#include "biped/model/robot_import.hpp"

#include <string>

namespace biped {

ForeignModel readUrdf(const std::string& path);  // throws RobotFileError
ForeignModel readMjcf(const std::string& path);  // throws RobotFileError (MuJoCo's message)

// Registers both for ".urdf" and ".xml".
void registerForeignModelReaders();

}  // namespace biped
