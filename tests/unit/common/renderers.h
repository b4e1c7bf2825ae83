#pragma once
// Tests that need an outside renderer (POV-Ray, OpenGL, Chromium): without it they skip
// with a message saying what is missing, except under ADSX_REQUIRE_RENDERERS=1 (what
// .ci/run sets once it has installed them), where they fail.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace adsx::testing {

inline bool require_renderers() {
  const char* v = std::getenv("ADSX_REQUIRE_RENDERERS");
  return v && std::string(v) == "1";
}

}  // namespace adsx::testing

// In a TEST body: when `available` is false, fail with `missing` under
// ADSX_REQUIRE_RENDERERS=1, else skip with `missing` and `hint`.
#define ADSX_NEED_RENDERER(available, missing, hint)                          \
  do {                                                                        \
    if (!(available)) {                                                       \
      if (::adsx::testing::require_renderers()) FAIL() << (missing);          \
      GTEST_SKIP() << (missing) << (std::string(hint).empty() ? "" : " (") << (hint) \
                   << (std::string(hint).empty() ? "" : ")");                 \
    }                                                                         \
  } while (0)
