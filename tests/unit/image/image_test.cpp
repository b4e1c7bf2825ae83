// Canonical image I/O: round trips by channel name, atomic writes, bad files.

#include "core/error.h"
#include "image/image.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace adsx {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  return (fs::path(::testing::TempDir()) / ("adsx_image_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(ImageIo, RoundTripKeepsEveryChannelByName) {
  Image img(5, 3, canonical_channels());
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < img.channel_count(); ++c) img.at(x, y, c) = 0.125f * c + x - 0.5f * y;
  const std::string path = temp_path("round.exr");
  write_exr(img, path);
  const Image back = read_image(path);
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  // OpenEXR sorts channels: look them up by name.
  for (const std::string& name : canonical_channels()) {
    const int a = img.channel_index(name), b = back.channel_index(name);
    ASSERT_GE(b, 0) << name;
    EXPECT_FALSE(back.from_half[b]);
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 5; ++x) EXPECT_EQ(back.at(x, y, b), img.at(x, y, a)) << name;
  }
  // No temporary file of this write is left next to it.
  const std::string stem = fs::path(path).stem().string();
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    files += e.path().filename().string().find(stem) != std::string::npos;
  EXPECT_EQ(files, 1);
}

TEST(ImageIo, CorruptHeaderIsAnInputErrorNotAHugeAllocation) {
  // The fuzzer's finding: a 1 KB EXR whose attribute claims 1.9 GB.
  const std::string finding = ADSX_SOURCE_DIR
      "/tests/fuzz/findings/fuzz_image_checks-oom-43e5d450145182c3119d03bd8a9a1526f7316a13";
  try {
    read_image(finding);
    FAIL() << "read a corrupt file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt EXR header"), std::string::npos) << e.what();
  }
}

TEST(ImageIo, MissingTruncatedAndDirectory) {
  EXPECT_THROW(read_image(temp_path("does-not-exist.exr")), InputError);
  EXPECT_THROW(read_image(::testing::TempDir()), InputError);
  Image img(64, 64, canonical_channels());
  const std::string path = temp_path("whole.exr");
  write_exr(img, path, ExrCompression::none);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  EXPECT_THROW(read_image(path), InputError);
  EXPECT_THROW(write_exr(img, "/nonexistent-dir/x.exr"), InputError);
}

TEST(Srgb, TransferFunction) {
  EXPECT_EQ(srgb_encode(0.0), 0.0);
  EXPECT_EQ(srgb_encode(1.0), 1.0);
  EXPECT_DOUBLE_EQ(srgb_encode(0.002), 12.92 * 0.002);
  EXPECT_NEAR(srgb_encode(0.5), 0.735356983, 1e-9);
  EXPECT_EQ(srgb_encode(-1.0), 0.0);
  EXPECT_EQ(srgb_encode(7.0), 1.0);
}

}  // namespace
}  // namespace adsx
