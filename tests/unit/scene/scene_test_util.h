#pragma once
// Helpers shared by the scene tests: the test scenes' folder, file reading, and the
// problems a text produces. Test code only; no JSON library here on purpose (the
// tests must not share the loader's parser).

#include "scene/load.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace adsx::test {

inline std::string scenes_dir() { return std::string(ADSX_SOURCE_DIR) + "/tests/scenes"; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The problems parse_scene finds in `text`; empty when it loads.
inline std::vector<SceneProblem> problems_of(const std::string& text) {
  try {
    parse_scene(text, "test.json");
  } catch (const SceneError& e) {
    return e.problems();
  }
  return {};
}

inline bool names_pointer(const std::vector<SceneProblem>& problems, const std::string& pointer) {
  for (const SceneProblem& p : problems)
    if (p.pointer == pointer) return true;
  return false;
}

// All problems, one per line, for failure messages.
inline std::string listing(const std::vector<SceneProblem>& problems) {
  std::string out;
  for (const SceneProblem& p : problems) out += "  " + p.pointer + ": " + p.message + "\n";
  return out.empty() ? "  (no problems)\n" : out;
}

// `text` with the one occurrence of `from` replaced by `to`; a test whose `from` is
// missing or ambiguous fails instead of silently testing the unchanged text.
inline std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the base scene: " << from;
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "ambiguous: " << from;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

}  // namespace adsx::test
