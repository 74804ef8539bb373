#include "plots/plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#include "detail/registry_support.h"

namespace plots {

namespace {

namespace fs = std::filesystem;

std::string loader_error() {
  const char* message = dlerror();
  return message ? message : "unknown dlopen error";
}

}  // namespace

std::string find_plugin(const std::string& path_or_name) {
  if (path_or_name.empty()) throw InputError("--plugin: empty plugin name");
  if (path_or_name.find('/') != std::string::npos) {
    if (!fs::exists(path_or_name)) throw InputError("plugin '" + path_or_name + "': no such file");
    return path_or_name;
  }
  const char* search_path = std::getenv("PLOTS_PLUGIN_PATH");
  if (!search_path || !*search_path) {
    throw InputError("plugin '" + path_or_name + "': a bare name is looked for in PLOTS_PLUGIN_PATH, which is not set; "
                     "give a path (./lib" + path_or_name + ".so) or set PLOTS_PLUGIN_PATH");
  }
  std::string searched;
  const std::string folders = search_path;
  std::size_t start = 0;
  while (start <= folders.size()) {
    const std::size_t colon = folders.find(':', start);
    const std::string folder = folders.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!folder.empty()) {
      for (const std::string& file : {"lib" + path_or_name + ".so", path_or_name}) {
        const fs::path candidate = fs::path(folder) / file;
        if (fs::is_regular_file(candidate)) return candidate.string();
        searched += " '" + candidate.string() + "'";
      }
    }
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  throw InputError("plugin '" + path_or_name + "' not found in PLOTS_PLUGIN_PATH; searched" + searched);
}

PluginContext load_plugin(Registry& registry, const std::string& path_or_name) {
  const std::string path = find_plugin(path_or_name);
  const std::string who = "plugin '" + path + "'";
  if (!fs::is_regular_file(path)) throw InputError(who + ": not a regular file");

  // RTLD_LOCAL keeps one plugin's symbols from another's; the handle is
  // never closed, since the registry's entries run the plugin's code.
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError(who + ": cannot load it: " + loader_error());

  using AbiVersionFunction = int (*)();
  auto abi_version = reinterpret_cast<AbiVersionFunction>(dlsym(handle, "plots_plugin_abi_version"));
  auto register_entries = reinterpret_cast<void (*)(Registry&, const PluginContext&)>(dlsym(handle, "plots_plugin_register"));
  if (!abi_version || !register_entries) {
    throw InputError(who + ": not a plots plugin (it has no plots_plugin_abi_version / plots_plugin_register; "
                     "define them with PLOTS_PLUGIN from plots/plugin.h)");
  }
  const int version = abi_version();
  if (version != PLOTS_PLUGIN_ABI_VERSION) {
    throw InputError(who + ": built for plugin ABI version " + std::to_string(version) + ", but this plots loads version " +
                     std::to_string(PLOTS_PLUGIN_ABI_VERSION) + "; rebuild it against this plots");
  }

  PluginContext context;
  std::error_code error;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(path), error);
  context.path = error ? path : absolute.string();
  context.directory = (error ? fs::path(path) : absolute).parent_path().string();

  // Registered into a copy, so a plugin that fails halfway leaves the
  // registry as it was.
  Registry trial = registry;
  try {
    // Messages about the entries' factories name the plugin.
    const detail::EntryOrigin origin(who);
    register_entries(trial, context);
  } catch (const InputError& e) {
    throw InputError(who + ": " + e.what());
  } catch (const std::exception& e) {
    throw InputError(who + ": registering its entries failed: " + e.what());
  } catch (...) {
    throw InputError(who + ": registering its entries failed: it threw an exception that is not a std::exception");
  }
  registry = std::move(trial);
  return context;
}

}  // namespace plots
