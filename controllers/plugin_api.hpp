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
// exports two C symbols: the ABI version it was compiled against (checked before anything else
// is called) and the registration function. A plugin passes C++ objects (Registry, Controller,
// ParameterSet, Eigen vectors) across the boundary, so it must be built with the same compiler
// and headers as the program; kControllerPluginAbiVersion is raised whenever controller.hpp,
// registry.hpp, parameters.hpp or this file change in a way that breaks built plugins.
//
// A plugin is not linked against the project's libraries: the functions it uses from them
// (ParameterSet accessors, the parameter helpers, RobotModel::nominalTerms through NominalModel,
// the stance-toe helpers of controllers/underactuation.hpp)
// resolve against the program, which exports its symbols for that (biped_controllers carries
// -rdynamic to every executable linking it).
#pragma once

#include "controllers/controller_registry.hpp"
#include "controllers/underactuation.hpp"

namespace biped {

// 2: NominalModel carries the stance-toe law (stanceToe()); a law must honour it (tau_0 = 0
//    only with a passive toe); controllers/underactuation.hpp is part of the API.
// 3: sizes are the robot's (n joints at run time): computeTorque returns a VectorN, ControlInput,
//    JointReference and ActuatedVector are VectorN, NominalModel has dof() and robot().
// 4: Controller::computeControl fills a typed ControlOutput (torque, toe moment, observer estimate)
//    and declares outputs(); ControlInput carries the nominal terms at the measured state;
//    NominalModel lives in biped/dynamics/nominal_model.hpp over a shared RobotModel.
inline constexpr int kControllerPluginAbiVersion = 4;
inline constexpr const char* kControllerPluginAbiSymbol = "biped_controller_plugin_abi_version";
inline constexpr const char* kControllerPluginRegisterSymbol = "biped_register_controllers";

using ControllerPluginAbiFunction = int (*)();
using ControllerPluginRegisterFunction = void (*)(ControllerRegistry&);

}  // namespace biped

#define BIPED_CONTROLLER_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

// Expand once in the plugin: exports the ABI version of the headers the plugin was built with.
#define BIPED_CONTROLLER_PLUGIN_ABI \
  BIPED_CONTROLLER_PLUGIN_EXPORT int biped_controller_plugin_abi_version() { return biped::kControllerPluginAbiVersion; }

// The entry point every plugin defines: add its controllers to `registry` (throwing is allowed;
// the load then fails and nothing is registered).
BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry);
