// Where adsx finds its own files (core/own_files.h).

#include "core/own_files.h"

#include <filesystem>
#include <system_error>

namespace adsx {

namespace fs = std::filesystem;

namespace {

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

}  // namespace

std::string program_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "" : self.parent_path().string();
}

bool running_from_build_tree() {
  const std::string dir = program_dir();
  return !dir.empty() && same_folder(dir, ADSX_BUILD_DIR);
}

std::vector<std::string> own_helper_places(const std::string& file_name) {
  const std::string dir = program_dir();
  if (dir.empty()) return {};
  return {(fs::path(dir) / file_name).string(), (fs::path(dir) / "examples" / file_name).string(),
          (fs::path(dir) / ".." / "lib" / "adsx" / file_name).lexically_normal().string()};
}

std::string own_helper(const std::string& file_name) {
  for (const std::string& p : own_helper_places(file_name))
    if (present(p)) return fs::weakly_canonical(p).string();
  return "";
}

std::string installed_data_dir() {
  const std::string dir = program_dir();
  return dir.empty() ? "" : (fs::path(dir) / ".." / "share" / "adsx").lexically_normal().string();
}

std::string own_data_dir() {
  const std::string installed = installed_data_dir();
  if (installed.empty()) return "";
  if (present(fs::path(installed) / "golden" / "suite.json")) return fs::weakly_canonical(installed).string();
  if (running_from_build_tree() && present(fs::path(ADSX_SOURCE_DIR) / "golden" / "suite.json"))
    return ADSX_SOURCE_DIR;
  return "";
}

}  // namespace adsx
