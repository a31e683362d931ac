// Controller plugins: the example builds (by this build), loads, registers and runs; every way a
// load can fail is refused with a message naming the file and the reason, and adds nothing.
#include "controller_test_support.hpp"
#include "biped/support/text_file.hpp"
#include "controllers/plugin_api.hpp"
#include "controllers/plugin_loader.hpp"
#include "support/elf_patching.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

using namespace biped;

namespace {

ControllerRegistry builtins() {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  return registry;
}

std::string readFile(const std::string& path) { return readTextFile(path).value_or(""); }

void refused(const std::string& path, const std::string& why) {
  ControllerRegistry registry = builtins();
  const std::size_t before = registry.entries().size();
  INFO(path << ": " << why);
  CHECK_THROWS_AS(loadControllerPlugin(path, registry), PluginError);
  CHECK_THROWS_WITH(loadControllerPlugin(path, registry), Catch::Contains(path) && Catch::Contains(why));
  CHECK(registry.entries().size() == before);
}

}  // namespace

// The example's law, written out: u = q_d'' + omega^2 e + 2 zeta omega e' per actuated joint,
// through the shared eq. (37) step, then clipped.
VectorN examplePdTorque(const BipedDynamics& dynamics, const ControlInput& in, const ActuatedVector& omega,
                        const ActuatedVector& zeta, double max_torque) {
  DynamicsTerms t(dynamics.dof());
  dynamics.nominal(in.q, in.qdot, t);
  const JointReference& r = in.reference;
  const ActuatedVector u = actuatedPart(r.qddot) + omega.cwiseAbs2().cwiseProduct(actuatedPart(r.q) - actuatedPart(in.q)) +
                           (2.0 * zeta.cwiseProduct(omega)).cwiseProduct(actuatedPart(r.qdot) - actuatedPart(in.qdot));
  VectorN tau = torqueWithPassiveToe(t, u).tau;
  if (max_torque > 0)
    for (int l = 1; l < tau.size(); ++l) tau[l] = std::clamp(tau[l], -max_torque, max_torque);
  return tau;
}

TEST_CASE("The example plugin loads, registers pd_limited and computes its documented law on both robots") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int na = robot->dof() - 1;
    ControllerRegistry registry = test::builtinRegistry(*robot);
    const std::vector<std::string> added = loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry);
    REQUIRE(added == std::vector<std::string>{"pd_limited"});
    CHECK(registry.find("pd_limited").parameters.size() == 5);  // omega, zeta, max_torque, toe_kp, toe_kd
    std::string per_joint;
    ActuatedVector omega(na);
    for (int l = 1; l <= na; ++l) {
      omega[l - 1] = 20.0 * l;
      per_joint += (l > 1 ? "," : "") + std::to_string(20 * l);
    }
    std::mt19937 rng(12);
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dynamics = test::nominalDynamics(stance, *robot);
      for (const double limit : {0.0, 50.0}) {
        auto controller = registry.create("pd_limited", {{"omega", per_joint}, {"zeta", "0.7"}, {"max_torque", std::to_string(limit)}});
        controller->reset(dynamics.nominalModel(), true);
        std::vector<double> diagnostics;
        int clipped_somewhere = 0;
        for (int n = 0; n < 20; ++n) {
          const ControlInput in = test::randomInput(rng, n * 1e-4, 1e-4, *robot);
          const VectorN tau = test::torqueAt(*controller, dynamics.nominalModel(), in);
          const VectorN expected = examplePdTorque(dynamics, in, omega, ActuatedVector::Constant(na, 0.7), limit);
          INFO(robot->name << ", limit " << limit << ", sample " << n);
          REQUIRE(tau.size() == robot->dof());
          CHECK(tau[0] == 0.0);
          CHECK((tau - expected).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()));
          controller->diagnostics(diagnostics);
          REQUIRE(controller->diagnosticNames() == std::vector<std::string>{"clipped_joints"});
          const VectorN unclipped = examplePdTorque(dynamics, in, omega, ActuatedVector::Constant(na, 0.7), 0.0);
          int over = 0;
          for (int l = 1; l <= na; ++l) over += limit > 0 && std::abs(unclipped[l]) > limit;
          CHECK(diagnostics.at(0) == over);
          clipped_somewhere += over;
        }
        if (limit > 0) CHECK(clipped_somewhere > 0);  // the limit was exercised
      }
    }
    // Parameters are checked like a built-in's; list lengths against the robot at reset.
    CHECK_THROWS_WITH(registry.create("pd_limited", {{"zeta", "-1"}}), Catch::Contains("'zeta'") && Catch::Contains("out of range"));
    auto wrong = registry.create("pd_limited", {{"omega", "1,2"}});
    CHECK_THROWS_WITH(wrong->reset(test::nominalDynamics(Stance::Right, *robot).nominalModel(), true),
                      Catch::Contains("'pd_limited'") &&
                          Catch::Contains("one value or one per actuated joint (" + std::to_string(na) + " for robot '" +
                                          robot->name + "')"));
    CHECK_THROWS_WITH(registry.create("pd_limited", {{"omega", test::constantList(kMaxDof, "1")}}),
                      Catch::Contains("'pd_limited'") && Catch::Contains("'omega' has 16 values") &&
                          Catch::Contains("at most 15 actuated joints"));
    // Loading it again would register the name twice.
    CHECK_THROWS_WITH(loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry),
                      Catch::Contains("'pd_limited', which is already registered"));
  }
}

TEST_CASE("Plugin load errors say why, naming the file") {
  refused("/nonexistent/plugin.so", "no such file");
  refused(NOT_A_LIBRARY_PATH, "cannot be loaded as a shared library");
  refused(PLUGIN_MISSING_ABI_PATH, std::string("does not export '") + kControllerPluginAbiSymbol + "'");
  refused(PLUGIN_MISSING_REGISTER_PATH, std::string("does not export '") + kControllerPluginRegisterSymbol + "'");
  // Built with Eigen's static alignment at 32 bytes; this program has the default (16 without AVX).
  refused(PLUGIN_WRONG_ABI_PATH, "built with Eigen static alignment 32 bytes, this program with " +
                                     std::to_string(EIGEN_MAX_STATIC_ALIGN_BYTES) +
                                     " bytes; rebuild the plugin against this installation's headers");
  refused(PLUGIN_OLDER_ABI_PATH, "built for an older biped: it exports its plugin ABI version as a number (3, "
                                 "'biped_controller_plugin_abi_version'), this program expects an ABI tag "
                                 "('biped_controller_plugin_abi_tag'); rebuild the plugin against this installation's headers");
  refused(PLUGIN_THROWS_PATH, "registration failed: gains table not found");
  refused(PLUGIN_DUPLICATE_PATH, "registers controller 'ctc', which is already registered");
  refused(PLUGIN_REGISTERS_TWICE_PATH, "registration failed: controller 'twin' is registered twice");
  refused(PLUGIN_REGISTERS_NOTHING_PATH, "registered no controller");
}

// A plugin's load-time code runs first in a child process (issue 23): a crash, an abort, an exit
// or a hang there is refused, naming the signal or status, and the test process goes on.
TEST_CASE("A plugin that crashes, aborts, exits or hangs while loading is refused by its signal or status") {
  refused(PLUGIN_CRASHES_ON_LOAD_PATH, "crashed with signal 11 (SIGSEGV, Segmentation fault) while being loaded in a "
                                       "separate process, in its load-time code");
  refused(PLUGIN_ABORTS_PATH, "crashed with signal 6 (SIGABRT, Aborted)");
  refused(PLUGIN_EXITS_ON_LOAD_PATH, "ended the separate process loading it with exit status 3");
  ControllerRegistry registry = builtins();
  const auto started = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH(loadControllerPlugin(PLUGIN_HANGS_PATH, registry, std::chrono::milliseconds(300)),
                    Catch::Contains(PLUGIN_HANGS_PATH) && Catch::Contains("did not finish loading within 300 ms"));
  CHECK(std::chrono::steady_clock::now() - started < std::chrono::seconds(20));
  // The failures above left nothing behind: a good plugin loads after them.
  CHECK(loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry) == std::vector<std::string>{"pd_limited"});
}

TEST_CASE("The ABI tag names the project's interface version, the compiler, the standard library, its ABI, the C++ "
          "standard and Eigen") {
  constexpr ControllerPluginAbiTag tag = controllerPluginAbiTag();
  const std::string text = tag.text;
  CHECK(text.size() == tag.length);
  std::vector<std::string> fields;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ';');) fields.push_back(item.substr(0, item.find('=')));
  CHECK(fields == std::vector<std::string>{"biped plugin ABI", "compiler", "C++ standard library", "C++ standard library ABI",
                                           "C++ standard", "Eigen", "Eigen static alignment"});
  CHECK_THAT(text, Catch::StartsWith("biped plugin ABI=" + std::to_string(kControllerPluginAbiVersion) + ";compiler=GCC ") ||
                       Catch::StartsWith("biped plugin ABI=" + std::to_string(kControllerPluginAbiVersion) + ";compiler=Clang "));
  CHECK_THAT(text, Catch::Contains(";C++ standard=" + std::to_string(__cplusplus) + ";"));
  CHECK_THAT(text, Catch::Contains(";Eigen=" + std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                                   "." + std::to_string(EIGEN_MINOR_VERSION) + ";"));
}

TEST_CASE("ABI tags are compared field by field, each difference named with both values") {
  const std::string program = "biped plugin ABI=3;compiler=GCC 12.2;Eigen=3.4.0";
  CHECK(controllerPluginAbiMismatch(program, program).empty());
  CHECK(controllerPluginAbiMismatch("biped plugin ABI=3;compiler=GCC 12.2;Eigen=3.4.1", program) ==
        "built with Eigen 3.4.1, this program with 3.4.0");
  CHECK(controllerPluginAbiMismatch("biped plugin ABI=4;compiler=Clang 16.0;Eigen=3.4.0", program) ==
        "built with biped plugin ABI 4, this program with 3; built with compiler Clang 16.0, this program with GCC 12.2");
  CHECK(controllerPluginAbiMismatch("biped plugin ABI=3;Eigen=3.4.0;C++ standard=202002", program) ==
        "its ABI tag has no field 'compiler' (this program's: GCC 12.2); its ABI tag has a field this program does not "
        "know ('C++ standard' = 202002)");
  CHECK(controllerPluginAbiMismatch("", program) ==
        "its ABI tag has no field 'biped plugin ABI' (this program's: 3); its ABI tag has no field 'compiler' (this "
        "program's: GCC 12.2); its ABI tag has no field 'Eigen' (this program's: 3.4.0)");
}

TEST_CASE("A plugin's names are checked against the registry it loads into, all or nothing") {
  ControllerRegistry empty("controller");
  // In a registry without the built-ins, the duplicate plugin's own names are fine...
  CHECK(loadControllerPlugin(PLUGIN_DUPLICATE_PATH, empty) == std::vector<std::string>{"fresh_name", "ctc"});
  // ...and a second load of the same names is refused as a whole.
  CHECK_THROWS_WITH(loadControllerPlugin(PLUGIN_DUPLICATE_PATH, empty),
                    Catch::Contains("'fresh_name', which is already registered"));
  CHECK(empty.entries().size() == 2);
}

TEST_CASE("docs/controllers.md shows the example plugin's source as it is") {
  const std::string source = readFile(std::string(BIPED_SOURCE_DIR) + "/controllers/plugins/example_pd/example_pd.cpp");
  const std::string docs = readFile(std::string(BIPED_SOURCE_DIR) + "/docs/controllers.md");
  const auto code = source.find("#include");  // the source without its opening comment
  REQUIRE(code != std::string::npos);
  CHECK(docs.find(source.substr(code)) != std::string::npos);
}

// dlopen dies of SIGBUS on a truncated library instead of failing (issue 13): such files are
// refused by their size and ELF headers before dlopen, with a message saying what is wrong. Each
// defect of the headers the check finds: tests/biped/test_elf_check.cpp.
TEST_CASE("Truncated copies, text, empty files and directories named .so are refused before dlopen") {
  char pattern[] = "/tmp/biped_test_plugins_XXXXXX";
  REQUIRE(mkdtemp(pattern));
  const std::filesystem::path dir(pattern);
  std::ifstream in(EXAMPLE_PD_PLUGIN_PATH, std::ios::binary);
  const std::string library((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(library.size() > 30000);
  auto write = [&](const std::string& name, const std::string& bytes) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  };
  // Cut inside the ELF header, the program headers, the segments, the section headers, one byte short.
  for (const std::size_t length : {std::size_t(1), std::size_t(4), std::size_t(20), std::size_t(63), std::size_t(64),
                                   std::size_t(100), std::size_t(1000), std::size_t(4096), std::size_t(20000),
                                   library.size() / 2, library.size() - 64, library.size() - 1}) {
    const std::string path = write("truncated_" + std::to_string(length) + ".so", library.substr(0, length));
    refused(path, "cannot be loaded as a shared library");
    refused(path, length < 4 ? "not an ELF file" : "truncated");
  }
  refused(write("empty.so", ""), "the file is empty (0 bytes)");
  refused(write("text.so", "This is not a library.\n"), "not an ELF file");
  std::filesystem::create_directory(dir / "directory.so");
  refused((dir / "directory.so").string(), "not a regular file (a directory)");
  // The whole file still loads.
  ControllerRegistry registry("controller");
  CHECK(loadControllerPlugin(write("complete.so", library), registry) == std::vector<std::string>{"pd_limited"});
  std::filesystem::remove_all(dir);
}

// Copies of the example plugin with one dynamic-section address patched far outside the file, or
// its code segment cut to 16 bytes, died of SIGSEGV in dlopen (issue 23). Each is refused by the
// ELF check, naming the entry; the test process goes on.
TEST_CASE("Copies of a plugin with a damaged dynamic section or code segment are refused, naming the damage") {
  char pattern[] = "/tmp/biped_test_plugins_XXXXXX";
  REQUIRE(mkdtemp(pattern));
  const std::filesystem::path dir(pattern);
  const std::string library = test::fileBytes(EXAMPLE_PD_PLUGIN_PATH);
  const auto write = [&](const std::string& name, const std::string& bytes) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  };
  const std::uint64_t far = std::uint64_t(1) << 40;
  for (const test::DynamicAddressTag& entry : test::kDynamicAddressTags)
    refused(write(std::string(entry.name) + ".so", test::withDynamicEntry(library, entry.tag, far)),
            std::string("cannot be loaded as a shared library: a damaged dynamic section: ") + entry.name);
  refused(write("code_cut.so", test::withSegment(library, PT_LOAD, [](auto& s) { s.p_filesz = 16; },
                                                 [](const ElfW(Phdr)& s) { return (s.p_flags & PF_X) != 0; })),
          "a damaged executable segment");
  std::filesystem::remove_all(dir);
}
