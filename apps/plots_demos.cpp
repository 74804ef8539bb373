// plots-demos: regenerates the committed demonstrations in data/demos/ from
// each domain's expert plan, or checks that they are up to date.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "plots/continuous/continuous.h"
#include "plots/plots.h"

namespace {

// The continuous counterpart of the loop body below (continuous demos have
// their own format: a tolerance, real values). Returns 1 if the committed
// demo is stale, else 0.
int write_or_check_continuous(const plots::ContinuousEnvironmentEntry& entry, const std::string& output_dir,
                              bool write) {
  if (!entry.record_demo || entry.demo_file.empty()) return 0;
  const plots::ContinuousDemonstration demo = entry.record_demo();
  const std::string path = output_dir + "/" + entry.demo_file;
  if (write) {
    plots::save_continuous_demonstration(demo, path);
    std::cout << "wrote " << path << " (H = " << demo.horizon() << ")\n";
    return 0;
  }
  std::string committed;
  try {
    committed = plots::read_text_file(path);
  } catch (const plots::InputError&) {
    committed.clear();
  }
  const bool stale = committed != plots::continuous_demonstration_to_json(demo);
  std::cout << (stale ? "stale  " : "ok     ") << path << "\n";
  return stale ? 1 : 0;
}

int run(int argc, char** argv) {
  CLI::App app{
      "Regenerate (--write) or check (--check, the default) the demonstrations in data/demos/ from the\n"
      "expert plans of the registered environments.\n\n"
      "Exit codes: 0 all up to date (or written); 1 some demo differs from its expert plan's; 2 usage error.",
      "plots-demos"};
  bool write = false;
  std::vector<std::string> names;
  std::string output_dir;
  app.add_flag("--write", write, "write the regenerated demos instead of checking them");
  app.add_option("--env", names, "only these environments (default: every one with an expert plan)");
  app.add_option("--out", output_dir, "directory to write into (default: <data>/demos)");
  if (auto stop = plots::cli::parse_command_line(app, argc, argv)) return *stop;

  const plots::Registry& registry = plots::Registry::builtin();
  if (names.empty()) {
    names = registry.environment_names();
    const std::vector<std::string> continuous = registry.continuous_environment_names();
    names.insert(names.end(), continuous.begin(), continuous.end());
  }
  if (output_dir.empty()) output_dir = plots::data_path("demos");

  int stale = 0;
  for (const std::string& name : names) {
    if (registry.has_continuous_environment(name)) {
      stale += write_or_check_continuous(registry.continuous_environment(name), output_dir, write);
      continue;
    }
    const plots::EnvironmentEntry& entry = registry.environment(name);
    if (!entry.record_demo || entry.demo_file.empty()) continue;
    const plots::Demonstration demo = entry.record_demo();
    const std::string path = output_dir + "/" + entry.demo_file;
    const std::string fresh = plots::demonstration_to_json(demo);
    if (write) {
      plots::save_demonstration(demo, path);
      std::cout << "wrote " << path << " (H = " << demo.horizon() << ")\n";
      continue;
    }
    std::string committed;
    try {
      committed = plots::read_text_file(path);
    } catch (const plots::InputError&) {
      committed.clear();
    }
    if (committed != fresh) {
      std::cout << "stale  " << path << "\n";
      ++stale;
    } else {
      std::cout << "ok     " << path << "\n";
    }
  }
  return stale == 0 ? plots::cli::kLearned : plots::cli::kNotLearned;
}

}  // namespace

int main(int argc, char** argv) {
  return plots::cli::run_guarded("plots-demos", [&] { return run(argc, argv); });
}
