// The one file reader every loader uses refuses what is not a regular file
// (before reading anything, so none of them can hang or fill memory) and
// files beyond the size cap, naming the path and the reason.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "plots/data_files.h"
#include "plots/domains/craft.h"
#include "plots/errors.h"
#include "support/test_support.h"

using namespace plots;
using Catch::Contains;

namespace {

std::string read_error(const std::string& path) {
  try {
    read_text_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A fresh path under the scratch directory, nothing there.
std::string fresh_path(const std::string& name) {
  const std::string path = testing::scratch_path(name);
  std::filesystem::remove_all(path);
  return path;
}

}  // namespace

TEST_CASE("read_text_file reads a regular file, also through a symbolic link") {
  const std::string path = fresh_path("reader-regular.txt");
  std::ofstream(path) << "hello";
  CHECK(read_text_file(path) == "hello");
  const std::string link = fresh_path("reader-link.txt");
  std::filesystem::create_symlink(path, link);
  CHECK(read_text_file(link) == "hello");
}

TEST_CASE("read_text_file refuses what is not a regular file, naming it") {
  const std::string directory = fresh_path("reader-directory");
  std::filesystem::create_directory(directory);
  CHECK_THAT(read_error(directory), Contains(directory) && Contains("is a directory, not a regular file"));

  CHECK_THAT(read_error("/dev/zero"), Contains("/dev/zero") && Contains("is a character device"));

  const std::string link = fresh_path("reader-urandom");
  std::filesystem::create_symlink("/dev/urandom", link);
  CHECK_THAT(read_error(link), Contains(link) && Contains("character device"));

  // A FIFO nobody writes to: opening it must not wait for a writer.
  const std::string fifo = fresh_path("reader-fifo");
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(read_error(fifo), Contains(fifo) && Contains("is a FIFO"));

  CHECK_THAT(read_error(fresh_path("reader-missing.json")), Contains("cannot open file for reading"));
}

TEST_CASE("read_text_file refuses a file beyond the size cap before reading it") {
  const std::string path = fresh_path("reader-too-big.json");
  std::ofstream(path) << "{}";
  // Sparse: one byte over the cap costs no disk space.
  std::filesystem::resize_file(path, kMaxInputFileBytes + 1);
  CHECK_THAT(read_error(path), Contains(path) && Contains("bytes, more than the") && Contains("one input file"));
  std::filesystem::resize_file(path, 2);
  CHECK(read_text_file(path) == "{}");
}

TEST_CASE("A task file whose recipes path is /dev/zero is refused at once") {
  const std::string tasks = fresh_path("reader-tasks");
  std::filesystem::create_directories(tasks);
  std::ofstream(tasks + "/zero.json") << R"({"description": "x", "recipes": "/dev/zero", "map": [], "start": {}, "expert": []})";
  try {
    load_craft_task(tasks + "/zero.json");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("/dev/zero") && Contains("character device"));
  }
}

TEST_CASE("A task file named like a built-in environment is the file's error, naming it") {
  const std::string tasks = fresh_path("reader-collision");
  std::filesystem::create_directories(tasks);
  std::filesystem::copy_file(std::string(PLOTS_SOURCE_DIR) + "/data/craft/tasks/island.json", tasks + "/chain.json");
  std::filesystem::copy_file(std::string(PLOTS_SOURCE_DIR) + "/data/craft/recipes.json", tasks + "/../recipes.json",
                             std::filesystem::copy_options::overwrite_existing);
  Registry registry = Registry::builtin();  // holds the synthetic "chain"
  try {
    register_craft_tasks(registry, tasks);
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains(tasks + "/chain.json") && Contains("'chain'") && Contains("rename"));
  }
}
