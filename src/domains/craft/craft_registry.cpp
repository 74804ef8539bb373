// Registers one Craft environment per task file, so a new map and task is a
// new data/craft/tasks/NAME.json, not a new build.
#include <algorithm>
#include <filesystem>

#include "plots/data_files.h"
#include "plots/domains/craft.h"
#include "plots/registry.h"

namespace plots {

void register_craft_tasks(Registry& registry, const std::string& tasks_directory) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(tasks_directory, error)) {
    throw InputError(tasks_directory + ": not a directory of craft task files");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(tasks_directory)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
  }
  // Directory order is the file system's; sorting keeps registration stable.
  std::sort(files.begin(), files.end());

  for (const fs::path& file : files) {
    const std::string name = file.stem().string();
    std::shared_ptr<const CraftTask> task;
    std::string problem;
    try {
      task = std::make_shared<const CraftTask>(load_craft_task(file.string()));
    } catch (const InputError& e) {
      problem = e.what();
    }
    if (!task) {
      // Registered anyway: `plots-run --env NAME` then reports exactly what is
      // wrong, and every other environment keeps working.
      EnvironmentEntry broken;
      broken.name = name;
      broken.description = "craft task with an invalid file: " + problem;
      broken.make = [problem]() -> std::unique_ptr<Environment> { throw InputError(problem); };
      broken.demo_file = name + ".json";
      broken.defined_by_file = file.string();
      broken.record_demo = [problem]() -> Demonstration { throw InputError(problem); };
      registry.add(std::move(broken));
      continue;
    }
    EnvironmentEntry entry;
    entry.name = name;
    entry.description = "craft: " + task->description;
    entry.make = [task] { return std::make_unique<CraftWorld>(task); };
    entry.demo_file = name + ".json";
    entry.defined_by_file = file.string();
    entry.record_demo = [task] { return record_craft_demonstration(*task); };
    entry.table1 = task->paper_table1;
    registry.add(std::move(entry));
  }
}

namespace registrars {

void register_craft_world(Registry& registry) {
  std::string tasks_directory;
  try {
    tasks_directory = data_path("craft/tasks");
  } catch (const InputError&) {
    return;  // no data directory at all: there are no task files to register
  }
  if (!std::filesystem::is_directory(tasks_directory)) return;
  register_craft_tasks(registry, tasks_directory);
}

}  // namespace registrars
}  // namespace plots
