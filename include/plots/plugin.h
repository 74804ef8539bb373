// Plugins: a user's environments and agents in a shared library of their
// own, which the tools load at run time (`plots-run --plugin libtea.so --env
// tea`) without rebuilding plots. A plugin has one entry point, defined by
// the PLOTS_PLUGIN macro:
//
//   void register_tea(plots::Registry& registry, const plots::PluginContext& context) {
//     registry.add(plots::EnvironmentEntry{...});  // demo_file may be context.directory + "/tea.json"
//   }
//   PLOTS_PLUGIN(register_tea)
//
// The macro emits two C symbols: plots_plugin_abi_version(), which the loader
// compares with its own PLOTS_PLUGIN_ABI_VERSION before anything else, and
// plots_plugin_register(). The register function may add entries of any
// kind (continuous ones through plots/continuous/registry.h, linking
// plots::continuous). A plugin links the same shared plots library as the
// tool that loads it; docs/plugins.md walks through writing one.
#pragma once

#include <string>

#include "plots/export.h"
#include "plots/registry.h"

// Bumped whenever a change to the registry, its entries or the interfaces
// they hold would make a plugin built against older headers misbehave.
// 2: Environment gained apply_into() and snapshots, Agent repeated_steps().
// 3: continuous environment entries gained parameters and configure, and
//    RegistrySection gained learning_kind().
#define PLOTS_PLUGIN_ABI_VERSION 3

namespace plots {

// What a plugin's register function is told about itself.
struct PLOTS_API PluginContext {
  std::string path;       // the library file as loaded
  std::string directory;  // its folder: where a plugin may keep its demos
};

// The signature PLOTS_PLUGIN expects.
using PluginRegisterFunction = void (*)(Registry& registry, const PluginContext& context);

// Where the plugin `path_or_name` is. A name with a '/' is a path, used as
// it is. A bare name NAME is looked for in every folder of the
// colon-separated PLOTS_PLUGIN_PATH, as libNAME.so and then as NAME. Throws
// InputError naming what was searched when nothing is found.
PLOTS_API std::string find_plugin(const std::string& path_or_name);

// Loads the plugin and adds its entries to `registry`. Throws InputError
// naming the plugin's path when the file is missing, cannot be loaded, is
// not a plots plugin, was built for another plugin ABI version, or
// registers a name that is already taken (then `registry` is left as it
// was) or throws. A loaded plugin stays loaded for the life of the process:
// the registry holds its code.
PLOTS_API PluginContext load_plugin(Registry& registry, const std::string& path_or_name);

}  // namespace plots

#define PLOTS_PLUGIN(register_function)                                                                    \
  extern "C" __attribute__((visibility("default"))) int plots_plugin_abi_version() {                      \
    return PLOTS_PLUGIN_ABI_VERSION;                                                                       \
  }                                                                                                        \
  extern "C" __attribute__((visibility("default"))) void plots_plugin_register(                          \
      ::plots::Registry& plots_plugin_registry, const ::plots::PluginContext& plots_plugin_context) {      \
    ::plots::PluginRegisterFunction plots_plugin_function = (register_function);                           \
    plots_plugin_function(plots_plugin_registry, plots_plugin_context);                                    \
  }
