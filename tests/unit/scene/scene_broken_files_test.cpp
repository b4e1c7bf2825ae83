// tests/scenes/broken/: every file fails to load, and names each JSON pointer that
// expected.txt lists for it; every file is listed; the valid scenes all load.

#include "scene_test_util.h"

#include <filesystem>
#include <map>
#include <set>

namespace adsx {
namespace {

using test::listing;
using test::scenes_dir;

// file name → pointers that must appear ("-" in the file stands for "", the file).
std::map<std::string, std::vector<std::string>> read_expectations() {
  std::map<std::string, std::vector<std::string>> out;
  std::istringstream lines(test::read_text(scenes_dir() + "/broken/expected.txt"));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string file, pointer;
    words >> file >> pointer;
    out[file].push_back(pointer == "-" ? "" : pointer);
  }
  return out;
}

std::set<std::string> json_files_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json") names.insert(entry.path().filename().string());
  return names;
}

TEST(BrokenScenes, EveryFileIsListedAndEveryListedFileExists) {
  const auto expected = read_expectations();
  const auto files = json_files_in(scenes_dir() + "/broken");
  EXPECT_GE(files.size(), 24u);
  for (const std::string& f : files) EXPECT_TRUE(expected.count(f)) << f << " has no line in expected.txt";
  for (const auto& item : expected) EXPECT_TRUE(files.count(item.first)) << item.first << " does not exist";
}

TEST(BrokenScenes, EachNamesItsPointers) {
  for (const auto& [file, pointers] : read_expectations()) {
    const std::string path = scenes_dir() + "/broken/" + file;
    std::vector<SceneProblem> problems;
    try {
      load_scene(path);
      ADD_FAILURE() << file << " loaded";
      continue;
    } catch (const SceneError& e) {
      problems = e.problems();
      EXPECT_EQ(e.file(), path);
      for (const std::string& line : e.lines()) EXPECT_EQ(line.find('\n'), std::string::npos);
    }
    for (const std::string& pointer : pointers)
      EXPECT_TRUE(test::names_pointer(problems, pointer))
          << file << " should name \"" << pointer << "\"; got:\n" << listing(problems);
  }
}

TEST(ValidScenes, AllLoad) {
  for (const std::string& dir : {scenes_dir() + "/valid", std::string(ADSX_SOURCE_DIR) + "/golden/scenes"}) {
    for (const std::string& f : json_files_in(dir)) {
      try {
        const Scene s = load_scene(dir + "/" + f);
        EXPECT_FALSE(s.objects.empty()) << f;
      } catch (const SceneError& e) {
        ADD_FAILURE() << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace adsx
