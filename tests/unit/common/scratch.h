#pragma once
// Files of one test process: every path lies in <TempDir>/adsx-test-<pid>, which is
// removed when the process's tests have all passed. When one failed it stays, and its
// path is printed, so that the files of the failure can be looked at. The process id
// keeps the test processes that ctest runs in parallel apart.

#include <string>

namespace adsx::testing {

// <TempDir>/adsx-test-<pid>/<name>; nothing is created or removed at that path.
std::string scratch_path(const std::string& name);

// scratch_path(name) as a fresh, empty directory.
std::string fresh_dir(const std::string& name);

// An environment variable set (or, with nullptr, unset) for the object's lifetime, then
// put back as it was, however the test ends.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value);
  ~ScopedEnv();
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_, old_;
  bool had_;
};

}  // namespace adsx::testing
