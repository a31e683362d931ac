// The contract between the program and a controller plugin: a shared library, built outside
// the project against its headers, that adds controllers to the registry at run time
// (`biped simulate --plugin FILE.so`). A plugin source
//
//   #include "controllers/plugin_api.hpp"
//   BIPED_CONTROLLER_PLUGIN_ABI
//   BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
//     registry.add({"my_law", "one line", {parameters...}, factory});
//   }
//
// exports two C symbols: the ABI tag of its own compilation (checked before anything else is
// called; below) and the registration function. A plugin passes C++ objects (Registry,
// Controller, ParameterSet, Eigen vectors) across the boundary, so it must be built with the same
// compiler, standard library and headers as the program; kControllerPluginAbiVersion, the tag's
// field for the project's headers, is raised whenever controller.hpp, registry.hpp,
// parameters.hpp or this file change in a way that breaks built plugins.
//
// A plugin is not linked against the project's libraries: the functions it uses from them
// (ParameterSet accessors, the parameter helpers, RobotModel::nominalTerms through NominalModel,
// the stance-toe helpers of controllers/underactuation.hpp)
// resolve against the program, which exports its symbols for that (biped_controllers carries
// -rdynamic to every executable linking it).
#pragma once

#include "controllers/controller_registry.hpp"
#include "controllers/underactuation.hpp"

#include <Eigen/Core>

#include <cstddef>

namespace biped {

// 2: NominalModel carries the stance-toe law (stanceToe()); a law must honour it (tau_0 = 0
//    only with a passive toe); controllers/underactuation.hpp is part of the API.
// 3: sizes are the robot's (n joints at run time): computeTorque returns a VectorN, ControlInput,
//    JointReference and ActuatedVector are VectorN, NominalModel has dof() and robot().
// 4: Controller::computeControl fills a typed ControlOutput (torque, toe moment, observer estimate)
//    and declares outputs(); ControlInput carries the nominal terms at the measured state;
//    NominalModel lives in biped/dynamics/nominal_model.hpp over a shared RobotModel.
inline constexpr int kControllerPluginAbiVersion = 4;
inline constexpr const char* kControllerPluginAbiSymbol = "biped_controller_plugin_abi_tag";
inline constexpr const char* kControllerPluginRegisterSymbol = "biped_register_controllers";

using ControllerPluginAbiFunction = const char* (*)();
using ControllerPluginRegisterFunction = void (*)(ControllerRegistry&);

// The ABI tag: what a plugin's compilation must share with the program's, read from the
// compiler's own macros, as "field=value" pairs separated by ';':
//   biped plugin ABI          kControllerPluginAbiVersion (the project's headers)
//   compiler                  GCC or Clang, major.minor (__GNUC__, __GNUC_MINOR__; __clang_major__, ...)
//   C++ standard library      libstdc++ and its release date (__GLIBCXX__), or libc++ (_LIBCPP_VERSION)
//   C++ standard library ABI  _GLIBCXX_USE_CXX11_ABI (the std::string and std::list layouts), or
//                             _LIBCPP_ABI_VERSION
//   C++ standard              __cplusplus
//   Eigen                     EIGEN_WORLD_VERSION.EIGEN_MAJOR_VERSION.EIGEN_MINOR_VERSION
//   Eigen static alignment    EIGEN_MAX_STATIC_ALIGN_BYTES (VectorN's layout: -mavx makes it 32)
// The plugin exports the tag its own compilation produced; the loader compares it field by field
// with the program's and refuses a difference by name ("built with Eigen 3.4.1, this program with
// 3.4.0; rebuild the plugin against this installation's headers"). What no macro shows passes
// unseen: a flag such as -fshort-enums, a locally patched header of the same version.
//
// Why a tag and not a C-compatible plugin struct (MuJoCo's mjpPlugin: C function pointers and
// plain arrays, callable from any compiler): the plugin interface is the C++ one the built-in
// laws use (a Controller subclass, ParameterSet, NominalModel, the helpers of underactuation.hpp),
// and a plugin is built against this installation's headers anyway (the example, the installed
// CMake package). A C struct would be a second interface beside that one (flattened vectors,
// parameters and diagnostics through callbacks, no exceptions across the boundary), for every
// plugin to be rewritten against, to lift a restriction plugin authors do not hit; the tag keeps
// the one interface and turns the restriction into a check with a message.
struct ControllerPluginAbiTag {
  char text[256] = {};  // C++17 has no constexpr std::string
  std::size_t length = 0;

  constexpr ControllerPluginAbiTag& append(const char* part) {
    while (*part) text[length++] = *part++;
    return *this;
  }
  constexpr ControllerPluginAbiTag& appendDecimal(long number) {  // number >= 0
    char digits[20] = {};
    int count = 0;
    do {
      digits[count++] = static_cast<char>('0' + number % 10);
      number /= 10;
    } while (number > 0);
    while (count > 0) text[length++] = digits[--count];
    return *this;
  }
  constexpr ControllerPluginAbiTag& field(const char* label) {
    if (length > 0) append(";");
    return append(label).append("=");
  }
};

// The ABI tag of the code that includes this header.
constexpr ControllerPluginAbiTag controllerPluginAbiTag() {
  ControllerPluginAbiTag tag;
  tag.field("biped plugin ABI").appendDecimal(kControllerPluginAbiVersion);
#if defined(__clang__)
  tag.field("compiler").append("Clang ").appendDecimal(__clang_major__).append(".").appendDecimal(__clang_minor__);
#elif defined(__GNUC__)
  tag.field("compiler").append("GCC ").appendDecimal(__GNUC__).append(".").appendDecimal(__GNUC_MINOR__);
#else
  tag.field("compiler").append("unknown");
#endif
#if defined(_LIBCPP_VERSION)
  tag.field("C++ standard library").append("libc++ ").appendDecimal(_LIBCPP_VERSION);
  tag.field("C++ standard library ABI").append("_LIBCPP_ABI_VERSION ").appendDecimal(_LIBCPP_ABI_VERSION);
#elif defined(__GLIBCXX__)
  tag.field("C++ standard library").append("libstdc++ ").appendDecimal(__GLIBCXX__);
  tag.field("C++ standard library ABI").append("_GLIBCXX_USE_CXX11_ABI ").appendDecimal(_GLIBCXX_USE_CXX11_ABI);
#else
  tag.field("C++ standard library").append("unknown");
#endif
  tag.field("C++ standard").appendDecimal(__cplusplus);
  tag.field("Eigen").appendDecimal(EIGEN_WORLD_VERSION).append(".").appendDecimal(EIGEN_MAJOR_VERSION).append(".")
      .appendDecimal(EIGEN_MINOR_VERSION);
  tag.field("Eigen static alignment").appendDecimal(EIGEN_MAX_STATIC_ALIGN_BYTES).append(" bytes");
  return tag;
}

}  // namespace biped

#define BIPED_CONTROLLER_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Expand once in the plugin: exports the ABI tag of the plugin's own compilation. The tag is a
// constant the compiler puts into this function: an inline function or variable of the project's
// would, in a plugin, resolve to the program's copy (above), and the plugin would report the
// program's tag.
#define BIPED_CONTROLLER_PLUGIN_ABI                                                       \
  BIPED_CONTROLLER_PLUGIN_EXPORT const char* biped_controller_plugin_abi_tag() {          \
    static constexpr biped::ControllerPluginAbiTag tag = biped::controllerPluginAbiTag(); \
    return tag.text;                                                                      \
  }

// The entry point every plugin defines: add its controllers to `registry` (throwing is allowed;
// the load then fails and nothing is registered).
BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry);
