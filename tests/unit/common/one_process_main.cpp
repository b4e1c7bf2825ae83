// main() of a test binary that CTest runs as one test (adsx_add_unit_test ONE_PROCESS):
// exit status 77, CTest's SKIP_RETURN_CODE, when nothing failed and some test skipped
// (its renderer is missing), so that the whole binary shows as skipped, not passed.

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  if (status == 0 && ::testing::UnitTest::GetInstance()->skipped_test_count() > 0) return 77;
  return status;
}
