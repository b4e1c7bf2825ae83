#include "common/scratch.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <system_error>
#include <unistd.h>

namespace adsx::testing {

namespace fs = std::filesystem;

namespace {

fs::path process_dir() {
  return fs::path(::testing::TempDir()) / ("adsx-test-" + std::to_string(::getpid()));
}

// Removes the process's directory after the last test, unless a test failed.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    const fs::path dir = process_dir();
    std::error_code error;
    if (!fs::exists(dir, error)) return;
    if (::testing::UnitTest::GetInstance()->Passed()) {
      fs::remove_all(dir, error);
      if (error) std::cerr << "could not remove " << dir << ": " << error.message() << "\n";
    } else {
      std::cerr << "the failed tests' files are kept in " << dir << "\n";
    }
  }
};

// Every test binary links this file, so the environment is always registered.
::testing::Environment* const cleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

}  // namespace

std::string scratch_path(const std::string& name) {
  const fs::path dir = process_dir();
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = scratch_path(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

ScopedEnv::ScopedEnv(const char* name, const char* value) : name_(name) {
  const char* old = std::getenv(name);
  had_ = old != nullptr;
  if (had_) old_ = old;
  if (value) ::setenv(name, value, 1);
  else ::unsetenv(name);
}

ScopedEnv::~ScopedEnv() {
  if (had_) ::setenv(name_.c_str(), old_.c_str(), 1);
  else ::unsetenv(name_.c_str());
}

}  // namespace adsx::testing
