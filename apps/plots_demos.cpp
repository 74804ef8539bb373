// plots-demos: regenerates the committed demonstrations from each domain's
// expert plan (--write), or checks that they are up to date.
#include <filesystem>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "plots/continuous/registry.h"
#include "plots/data_files.h"
#include "plots/demonstration.h"

namespace plots::cli {

namespace {

// Where a regenerated demo goes: into --out under the file's own name, or
// where the entry says its committed demo is.
std::string output_path(const std::string& demo_file, const std::string& output_dir) {
  if (output_dir.empty()) return demo_path(demo_file);
  return (std::filesystem::path(output_dir) / std::filesystem::path(demo_file).filename()).string();
}

// Writes `fresh` to `path`, or compares it with what is there. Returns 1 if
// the file there is stale, else 0.
int write_or_check(const std::string& path, const std::string& fresh, std::size_t horizon, bool write) {
  if (write) {
    write_text_file_atomically(path, fresh);
    std::cout << "wrote " << path << " (H = " << horizon << ")\n";
    return 0;
  }
  std::string committed;
  try {
    committed = read_text_file(path);
  } catch (const InputError&) {
    committed.clear();
  }
  const bool stale = committed != fresh;
  std::cout << (stale ? "stale  " : "ok     ") << path << "\n";
  return stale ? 1 : 0;
}

// Steps an observer cannot learn from: the expert's action changed nothing
// that the demonstration shows.
void warn_about_unchanged_steps(const Demonstration& demo, const std::string& path) {
  const std::vector<std::size_t> steps = unchanged_observation_steps(demo);
  if (steps.empty()) return;
  std::string listed;
  for (std::size_t i = 0; i < steps.size() && i < 10; ++i) listed += (i ? ", " : "") + std::to_string(steps[i]);
  if (steps.size() > 10) listed += ", ... (" + std::to_string(steps.size()) + " in all)";
  const bool one = steps.size() == 1;
  std::cerr << "plots-demos: warning: " << path << ": expert step" << (one ? " " : "s ") << listed
            << (one ? " leaves" : " leave") << " the observation unchanged; an observer cannot tell what "
            << (one ? "it" : "they") << " did, so any action that changes nothing visible reproduces "
            << (one ? "it" : "them") << "\n";
}

int run(int argc, char** argv) {
  CLI::App app{
      "Regenerate (--write) or check (--check, the default) the committed demonstrations from the expert plans\n"
      "of the registered environments (a plugin's too, with --plugin). --write warns about expert steps that\n"
      "leave the observation unchanged.\n\n"
      "An environment named with --env whose demonstration is recorded at each run (it commits none) is\n"
      "written to or checked in --out DIR; without --out it is refused.\n\n"
      "Exit codes: 0 all up to date (or written); 1 some demo differs from its expert plan's; 2 usage error,\n"
      "            an environment named with --env that has no demo to write or check, or an output that\n"
      "            cannot be written (standard output included).",
      "plots-demos"};
  bool write = false;
  std::vector<std::string> names;
  std::vector<std::string> plugins;
  std::string output_dir;
  app.add_flag("--write", write, "write the regenerated demos instead of checking them");
  app.add_option("--env", names, "only these environments (default: every one with an expert plan)");
  app.add_option("--out", output_dir, "directory to write into (default: where each demo is committed)")
      ->type_name("DIR");
  add_plugin_option(app, plugins);
  if (auto stop = parse_command_line(app, argc, argv)) return *stop;

  const Registry registry = tool_registry(plugins);
  const ContinuousSection& continuous = continuous_section(registry);
  const bool named = !names.empty();
  if (!named) {
    names = registry.environment_names();
    for (const std::string& name : continuous.environment_names()) names.push_back(name);
  }
  if (!output_dir.empty() && !std::filesystem::is_directory(output_dir)) {
    throw InputError("--out: '" + output_dir + "' is not a directory");
  }

  int stale = 0;
  for (const std::string& name : names) {
    // Without --env every entry with a committed demo is regenerated and the
    // rest are passed over; an entry named with --env must be done or refused.
    auto demo_file_of = [&](const std::string& demo_file, bool has_expert_plan) -> std::optional<std::string> {
      if (has_expert_plan && !demo_file.empty()) return demo_file;
      if (!named) return std::nullopt;
      if (!has_expert_plan) {
        throw InputError("environment " + quote_input(name) + " has no expert plan to record a demonstration from");
      }
      // It records its demonstration at each run and commits none.
      if (!output_dir.empty()) return name + ".json";
      throw InputError("environment " + quote_input(name) +
                       " has no committed demonstration: it is recorded from the expert plan at each run; give --out "
                       "DIR to " + (write ? "write" : "check") + " it as DIR/" + name + ".json");
    };
    if (continuous.has_environment(name)) {
      const ContinuousEnvironmentEntry& entry = continuous.environment(name);
      const auto demo_file = demo_file_of(entry.demo_file, static_cast<bool>(entry.record_demo));
      if (!demo_file) continue;
      const ContinuousDemonstration demo = entry.record_demo();
      stale += write_or_check(output_path(*demo_file, output_dir), continuous_demonstration_to_json(demo),
                              demo.horizon(), write);
      continue;
    }
    const EnvironmentEntry& entry = registry.environment(name);
    const auto demo_file = demo_file_of(entry.demo_file, static_cast<bool>(entry.record_demo));
    if (!demo_file) continue;
    const Demonstration demo = entry.record_demo();
    const std::string path = output_path(*demo_file, output_dir);
    if (write) warn_about_unchanged_steps(demo, path);
    stale += write_or_check(path, demonstration_to_json(demo), demo.horizon(), write);
  }
  return stale == 0 ? kLearned : kNotLearned;
}

}  // namespace

}  // namespace plots::cli

int main(int argc, char** argv) {
  return plots::cli::run_guarded("plots-demos", [&] { return plots::cli::run(argc, argv); });
}
