// Canonical image I/O: round trips by channel name, atomic writes, bad files.

#include "core/error.h"
#include "image/image.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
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

TEST(ImageIo, OnlyOpenExrIsReadWhateverTheName) {
  // The fuzzer's second finding: a WebP file named .exr that claims 16247x16384 pixels.
  // read_image must not hand it to OIIO's other readers.
  const std::string finding = ADSX_SOURCE_DIR
      "/tests/fuzz/findings/fuzz_image_checks-oom-c89e492d29d08984c58f7ea4bcca94f3534d4a8f";
  try {
    read_image(finding);
    FAIL() << "read a WebP file as a canonical image";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read image"), std::string::npos) << e.what();
  }
  // A real PNG is refused by read_image and read by read_any_image.
  Image img(3, 2, {"R", "G", "B"});
  img.at(2, 1, 1) = 1.0f;
  const std::string png = temp_path("tiny.png");
  write_png_preview(img, png, 1.0, "R", "G", "B");
  EXPECT_THROW(read_image(png), InputError);
  const Image back = read_any_image(png);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.at(2, 1, 1), 1.0f);
  EXPECT_EQ(back.at(1, 1, 1), 0.0f);
}

// Rewrites both windows of an EXR header in place to (0,0)-(w-1,h-1).
void patch_windows(const std::string& path, int w, int h) {
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  for (const std::string name : {"dataWindow", "displayWindow"}) {
    const std::string key = name + std::string("\0box2i\0", 7);
    const std::size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos) << name;
    const std::int32_t box[4] = {0, 0, w - 1, h - 1};  // little-endian on this machine
    f.seekp(static_cast<std::streamoff>(at + key.size() + 4));
    f.write(reinterpret_cast<const char*>(box), sizeof box);
  }
}

TEST(ImageIo, HeaderClaimingMorePixelsThanTheFileHoldsIsRefusedBeforeAllocating) {
  Image img(4, 4, canonical_channels());
  const std::string path = temp_path("claims.exr");
  write_exr(img, path, ExrCompression::zip);
  // 2e6 x 16 x 13 float samples would be 1.7 GB; the file is well under 2 KB. (A taller
  // claim fails earlier, in OpenEXR, on the missing table of chunk offsets.)
  patch_windows(path, 2000000, 16);
  try {
    read_image(path);
    FAIL() << "read an implausible header";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("header claims 2000000x16x13 samples"),
              std::string::npos) << e.what();
  }
  // The limit is not a fixed size: a header that is merely large but plausible for the
  // file gets to the pixel read, which then fails on the missing data, not on the size.
  patch_windows(path, 64, 64);
  try {
    read_image(path);
    FAIL() << "read pixels that are not there";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("header claims"), std::string::npos) << e.what();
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
