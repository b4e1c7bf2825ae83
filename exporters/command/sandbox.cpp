// Running a user's renderer under bubblewrap (sandbox.h).

#include "exporters/command/sandbox.h"

#include "core/error.h"
#include "core/own_files.h"
#include "exporters/common/process.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace adsx {

namespace {

namespace fs = std::filesystem;

// Whether `path` lies strictly beneath `folder` (both absolute and normal).
bool beneath(const std::string& path, const std::string& folder) {
  const std::string f = folder.back() == '/' ? folder : folder + "/";
  return path.size() > f.size() && path.compare(0, f.size(), f) == 0;
}

std::string normal(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(path), ec);
  return (ec ? fs::absolute(path) : canonical).lexically_normal().string();
}

// /usr read-only; /bin, /lib, ... as the symbolic links into /usr they are on merged-/usr
// systems, else read-only too; /etc read-only (the loader's and Python's configuration).
void system_view(std::vector<std::string>& a) {
  a.insert(a.end(), {"--ro-bind", "/usr", "/usr"});
  for (const char* d : {"/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"}) {
    std::error_code ec;
    if (fs::is_symlink(d, ec)) a.insert(a.end(), {"--symlink", fs::read_symlink(d, ec).string(), d});
    else if (fs::is_directory(d, ec)) a.insert(a.end(), {"--ro-bind", d, d});
  }
  a.insert(a.end(), {"--ro-bind", "/etc", "/etc", "--proc", "/proc", "--dev", "/dev", "--tmpfs", "/tmp"});
}

}  // namespace

const char* sandbox_path_list() { return "/usr/local/bin:/usr/bin:/bin"; }

std::string find_bwrap() {
  const std::string bwrap = find_executable("bwrap");
  if (bwrap.empty())
    throw ExternalError("--sandbox needs bwrap, which is not installed (Debian package bubblewrap: apt-get install bubblewrap)");
  return bwrap;
}

SandboxView renderer_view(const std::string& scratch, const std::vector<std::string>& readable,
                          const std::string& backend_folder, const std::vector<std::string>& hidden) {
  SandboxView view;
  view.scratch = scratch;
  view.readable = readable;
  view.hidden = hidden;
  const std::string golden = nearest_golden_folder(backend_folder);
  if (!golden.empty()) view.hidden.push_back(golden);
  for (const std::string& own : adsx_own_files()) view.hidden.push_back(own);
  for (fs::path p = fs::path(scratch).parent_path(); p.has_relative_path(); p = p.parent_path())
    view.hidden.push_back(p.string());
  return view;
}

std::vector<std::string> sandboxed_command(const std::vector<std::string>& command, const SandboxView& view) {
  std::vector<std::string> a = {find_bwrap(), "--unshare-all", "--unshare-user", "--uid", "65534", "--gid", "65534",
                                "--cap-drop", "ALL", "--die-with-parent", "--new-session"};
  system_view(a);
  std::vector<std::string> readable;
  for (const std::string& r : view.readable) {
    const std::string n = normal(r);
    if (n == "/" || !fs::is_directory(n)) continue;  // "/" would show everything
    readable.push_back(n);
    a.insert(a.end(), {"--ro-bind", n, n});
  }
  // Masks after the binds they cover: an empty folder where a hidden one was, made
  // read-only after the scratch directory (which may lie beneath one) is bound.
  std::vector<std::string> masks;
  std::vector<std::string> shown = readable;  // what a hidden folder may lie beneath
  shown.insert(shown.end(), {"/usr", "/etc"});  // an installed adsx's data: PREFIX/share/adsx
  // Outer folders first: one beneath a mask is hidden with it (and could not be masked
  // again once its parent is an empty tmpfs).
  std::vector<std::string> hidden;
  for (const std::string& h : view.hidden)
    if (!h.empty()) hidden.push_back(normal(h));
  std::sort(hidden.begin(), hidden.end(), [](const std::string& x, const std::string& y) {
    return x.size() != y.size() ? x.size() < y.size() : x < y;
  });
  for (const std::string& n : hidden) {
    if (std::any_of(masks.begin(), masks.end(), [&](const std::string& m) { return m == n || beneath(n, m); })) continue;
    // A folder that holds one of the renderer's own stays (adsx's data folder holding
    // the installed example tracer): masking it would hide the renderer from itself.
    if (std::any_of(readable.begin(), readable.end(), [&](const std::string& r) { return r == n || beneath(r, n); }))
      continue;
    for (const std::string& r : shown) {
      if (!beneath(n, r)) continue;
      if (fs::is_directory(n)) {
        a.insert(a.end(), {"--tmpfs", n});
        masks.push_back(n);
      } else if (fs::is_regular_file(n)) {
        a.insert(a.end(), {"--ro-bind", "/dev/null", n});  // a file: an empty one in its place
      }
      break;
    }
  }
  const std::string scratch = normal(view.scratch);
  a.insert(a.end(), {"--bind", scratch, scratch});
  for (const std::string& m : masks) a.insert(a.end(), {"--remount-ro", m});
  a.insert(a.end(), {"--chdir", scratch, "--setenv", "HOME", scratch, "--setenv", "TMPDIR", "/tmp", "--setenv",
                     "PATH", sandbox_path_list(), "--"});
  a.insert(a.end(), command.begin(), command.end());
  return a;
}

std::vector<std::string> adsx_own_files() {
  std::vector<std::string> own;
  if (const std::string data = own_data_dir(); !data.empty()) own.insert(own.end(), {data + "/golden", data});
  // Another adsx installed beside this one holds the same goldens and sample solution,
  // and renders the reference (a build tree's adsx grading on a machine with the Debian
  // package installed).
  for (const char* prefix : {"/usr", "/usr/local"})
    for (const char* part : {"share/adsx", "bin/adsx", "lib/adsx"}) {
      const fs::path installed = fs::path(prefix) / part;
      std::error_code ec;
      if (fs::exists(installed, ec)) own.push_back(fs::weakly_canonical(installed, ec).string());
    }
  if (const std::string dir = program_dir(); !dir.empty()) {
    std::error_code ec;
    own.push_back(fs::read_symlink("/proc/self/exe", ec).string());
    own.push_back((fs::path(dir).parent_path() / "lib" / "adsx").string());
  }
  return own;
}

std::string nearest_golden_folder(const std::string& folder) {
  for (fs::path p = normal(folder); !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    if (fs::is_regular_file(p / "golden" / "suite.json", ec)) return (p / "golden").string();
    if (p == p.parent_path()) break;
  }
  return "";
}

}  // namespace adsx
