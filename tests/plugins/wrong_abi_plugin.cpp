// A plugin built for another plugin ABI: its version is not the loader's.
#include <plots/plugin.h>

extern "C" __attribute__((visibility("default"))) int plots_plugin_abi_version() { return PLOTS_PLUGIN_ABI_VERSION + 1000; }
extern "C" __attribute__((visibility("default"))) void plots_plugin_register(plots::Registry&, const plots::PluginContext&) {}
