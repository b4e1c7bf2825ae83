// Canonical image I/O: round trips by channel name, atomic writes, bad files.

#include "common/scratch.h"
#include "core/error.h"
#include "core/files.h"
#include "image/image.h"
#include "image/oiio_plugin.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace adsx {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) { return adsx::testing::scratch_path(name); }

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
    EXPECT_NE(std::string(e.what()).find("not an OpenEXR file"), std::string::npos) << e.what();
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

TEST(ImageIo, ComparableImageIsACanonicalExrOrARenderersPicture) {
  // A canonical EXR comes back as it is, with every term.
  Image canonical(2, 2, canonical_channels());
  canonical.at(1, 0, canonical.channel_index("specular.G")) = 0.25f;
  const std::string exr = temp_path("canonical.exr");
  write_exr(canonical, exr, ExrCompression::zip);
  const Image same = read_comparable_image(exr);
  EXPECT_EQ(same.channels, canonical.channels);
  EXPECT_EQ(same.at(1, 0, same.channel_index("specular.G")), 0.25f);
  EXPECT_EQ(same.quantisation, "");
  // An 8-bit PNG is the combined term in code values, its transfer function recorded.
  Image img(3, 2, {"R", "G", "B"});
  img.at(2, 1, 1) = 0.5f;
  const std::string png = temp_path("picture.png");
  write_png_preview(img, png, 1.0, "R", "G", "B");
  const Image srgb = read_comparable_image(png);
  EXPECT_EQ(srgb.channels, (std::vector<std::string>{"R", "G", "B", "A"}));  // the preview writes alpha
  EXPECT_EQ(srgb.quantisation, "srgb8");
  EXPECT_FLOAT_EQ(srgb.at(2, 1, 1), 188.0f / 255.0f);  // sRGB(0.5) = 0.7354 -> code 188
  EXPECT_EQ(read_comparable_image(png, false).quantisation, "linear8");
  // A picture without colour is named, not misread.
  const std::string text = temp_path("not-an-image.png");
  std::ofstream(text) << "P5 not a picture";
  EXPECT_THROW(read_comparable_image(text), InputError);
}

// The fast writer (a report's working images) and libpng's simplified one give the same
// pixels and alpha; and the fast one's file carries the sRGB chunk.
TEST(ImageIo, FastAndPlainPngsHoldTheSamePixels) {
  Image img(37, 5, {"R", "G", "B", "A"});  // an odd width: the Sub filter's last pixel
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      img.at(x, y, 0) = static_cast<float>(x) / 36.0f;
      img.at(x, y, 1) = x > 20 ? 0.0f : 0.5f;  // a run of equal pixels, then another
      img.at(x, y, 2) = static_cast<float>((x * 7 + y * 3) % 11) / 10.0f;
      img.at(x, y, 3) = (x + y) % 4 == 0 ? 0.0f : 1.0f;
    }
  const std::string fast = temp_path("fast.png"), plain = temp_path("plain.png");
  write_png_preview(img, fast, 1.0, "R", "G", "B", true);
  write_png_preview(img, plain, 1.0, "R", "G", "B", false);
  const Image a = read_any_image(fast), b = read_any_image(plain);
  ASSERT_EQ(a.channels, b.channels);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 4; ++c) ASSERT_EQ(a.at(x, y, c), b.at(x, y, c)) << x << "," << y << " channel " << c;
  EXPECT_EQ(a.at(36, 3, 0), 1.0f);
  EXPECT_EQ(a.at(0, 0, 3), 0.0f);
  std::ifstream f(fast, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(bytes.find("sRGB"), std::string::npos);
  // A folder that does not exist: one line naming the file, no file left behind.
  EXPECT_THROW(write_png_preview(img, temp_path("no-such-folder/x.png"), 1.0, "R", "G", "B", true), InputError);
}

// write_png_encoded's bytes and a preview's alpha are std::lround(255 v) of v clamped to
// [0, 1] (NaN 0), at every half-way point and the floats on either side of it.
TEST(ImageIo, PngBytesRoundLikeLround) {
  std::vector<float> values = {std::nanf(""), -1.0f, -0.0f, 2.0f, INFINITY, 1e-30f};
  for (int k = 0; k < 255; ++k) {
    const float half = static_cast<float>((k + 0.5) / 255.0);
    values.insert(values.end(), {std::nextafterf(half, 0.0f), half, std::nextafterf(half, 1.0f)});
  }
  // Opaque colours, then black with these alphas (a reader premultiplies: black stays).
  const int n = static_cast<int>(values.size());
  Image colours(n, 1, {"R", "G", "B", "A"}), alphas(n, 1, {"R", "G", "B", "A"});
  for (int x = 0; x < n; ++x)
    for (int c = 0; c < 4; ++c) {
      colours.at(x, 0, c) = c == 3 ? 1.0f : values[static_cast<std::size_t>(x)];
      alphas.at(x, 0, c) = c == 3 ? values[static_cast<std::size_t>(x)] : 0.0f;
    }
  const std::string encoded = temp_path("encoded.png"), preview = temp_path("preview.png");
  write_png_encoded(colours, encoded);
  write_png_preview(alphas, preview, 1.0, "R", "G", "B", true);
  const Image e = read_any_image(encoded), p = read_any_image(preview);
  for (int x = 0; x < n; ++x) {
    const double v = values[static_cast<std::size_t>(x)];
    const long want = std::isnan(v) ? 0 : std::lround(255.0 * std::clamp(v, 0.0, 1.0));
    for (int c = 0; c < 3; ++c) ASSERT_EQ(std::lround(255.0 * e.at(x, 0, c)), want) << "value " << v;
    ASSERT_EQ(std::lround(255.0 * p.at(x, 0, 3)), want) << "alpha " << v;
  }
}

// A file's bytes whole, a file whose size says 0 (procfs) too, and "" for none.
TEST(Files, ReadTextFileReadsEveryByte) {
  std::string bytes(300000, '\0');
  for (std::size_t k = 0; k < bytes.size(); ++k) bytes[k] = static_cast<char>(k * 7 % 251);
  const std::string path = temp_path("bytes.bin");
  write_file_atomic(path, bytes);
  EXPECT_EQ(read_text_file(path), bytes);
  EXPECT_NE(read_text_file("/proc/self/status").find("Pid:"), std::string::npos);
  EXPECT_EQ(read_text_file(temp_path("no-such-file")), "");
}

// The first make() of a name writes; the rest link to that file; a write that failed
// is tried again by the next make() of its name.
TEST(SharedFiles, FirstMakeWritesTheRestLinkToIt) {
  const std::filesystem::path dir = temp_path("shared");
  for (const char* sub : {"a", "b", "c"}) std::filesystem::create_directories(dir / sub);
  SharedFiles files;
  int writes = 0;
  const auto write = [&](const std::string& path) {
    ++writes;
    write_file_atomic(path, "thumbnail " + std::to_string(writes));
  };
  files.make("x.png", (dir / "a" / "x.png").string(), write);
  files.make("x.png", (dir / "b" / "x.png").string(), write);
  EXPECT_EQ(writes, 1);
  EXPECT_EQ(read_text_file((dir / "b" / "x.png").string()), "thumbnail 1");
  EXPECT_EQ(std::filesystem::hard_link_count(dir / "a" / "x.png"), 2u);
  // Making the first path again keeps it; a path already there is replaced by the link.
  files.make("x.png", (dir / "a" / "x.png").string(), write);
  write_file_atomic((dir / "c" / "x.png").string(), "stale");
  files.make("x.png", (dir / "c" / "x.png").string(), write);
  EXPECT_EQ(read_text_file((dir / "c" / "x.png").string()), "thumbnail 1");
  EXPECT_EQ(writes, 1);
  // Another name is another file; a throwing write leaves it to the next make().
  EXPECT_THROW(files.make("y.png", (dir / "a" / "y.png").string(),
                          [](const std::string&) { throw InputError("disk full"); }),
               InputError);
  files.make("y.png", (dir / "b" / "y.png").string(), write);
  EXPECT_EQ(read_text_file((dir / "b" / "y.png").string()), "thumbnail 2");
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    EXPECT_FALSE(is_temporary_name(entry.path().filename().string())) << entry.path();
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

std::string read_error(const std::string& path) {
  try {
    read_image(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ImageIo, FixedSizeAttributesMustHaveTheirSize) {
  // The fuzzer's fourth finding (CI, 2026-12-15): a 650-byte file whose displayWindow
  // (a box2i, 16 bytes) says 13. OpenEXR reads 16 anyway, parses the rest of the header
  // from the wrong place and allocated over 200 MB for a string it found there.
  const std::string finding = ADSX_SOURCE_DIR
      "/tests/fuzz/findings/fuzz_image_checks-oom-2cb39d388c6af7030fda8ac714c3edf8007b4f06";
  EXPECT_NE(read_error(finding).find("attribute 'displayWindow' of type box2i has 13 bytes, expected 16"),
            std::string::npos) << read_error(finding);
}

TEST(ImageIo, StructuredAttributesOfEveryPartAreChecked) {
  // The fuzzer's sixth finding (CI, 2026-12-21): a multi-part EXR whose second header's
  // channel list is garbage. adsx checked the channel list of the first part only;
  // OpenEXR parses every header, read the rest of that one from the wrong place and
  // allocated 1.7 GB for a string attribute it found there.
  const std::string finding = ADSX_SOURCE_DIR
      "/tests/fuzz/findings/fuzz_image_checks-oom-1931186a968d39047bff9235a02ce8615137c203";
  EXPECT_NE(read_error(finding).find("corrupt EXR header: channel '9' has pixel type 81664"),
            std::string::npos) << read_error(finding);
}

TEST(ImageIo, HeaderFieldsThatDecideAllocationsAreCheckedBeforeOpenExr) {
  // The fuzzer's third finding: a 921-byte file whose channel list has garbage pixel
  // type and sampling made OpenEXR allocate 3.6 GB before failing.
  const std::string finding = ADSX_SOURCE_DIR
      "/tests/fuzz/findings/fuzz_image_checks-oom-c70583857914b4be73443ad723a135ec01771a14";
  EXPECT_NE(read_error(finding).find("corrupt EXR header: channel 'A' has pixel type"),
            std::string::npos) << read_error(finding);
  // A tiled file whose tile size is patched to 1x1: 64x64 tiles need 32 KB of offsets,
  // more than the file has.
  const std::string tiled = temp_path("tiled.exr");
  {
    Imf::Header header(64, 64);
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.setTileDescription(Imf::TileDescription(32, 32, Imf::ONE_LEVEL));
    std::vector<float> pixels(64 * 64, 0.25f);
    Imf::FrameBuffer frame;
    frame.insert("R", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(pixels.data()),
                                 sizeof(float), 64 * sizeof(float)));
    Imf::TiledOutputFile out(tiled.c_str(), header);
    out.setFrameBuffer(frame);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  }
  EXPECT_EQ(read_error(tiled), "");  // as written, it reads
  EXPECT_EQ(read_image(tiled).at(63, 63, 0), 0.25f);
  {
    std::fstream f(tiled, std::ios::binary | std::ios::in | std::ios::out);
    std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::string key("tiles\0tiledesc\0", 15);
    const std::size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::int32_t one_by_one[2] = {1, 1};
    f.seekp(static_cast<std::streamoff>(at + key.size() + 4));
    f.write(reinterpret_cast<const char*>(one_by_one), sizeof one_by_one);
  }
  EXPECT_NE(read_error(tiled).find("4096 tiles cannot fit in"), std::string::npos) << read_error(tiled);
}

TEST(ImageIo, AnAttributeNamedTwiceIsACorruptHeader) {
  Image img(2, 2, canonical_channels());
  const std::string path = temp_path("twice.exr");
  write_exr(img, path, ExrCompression::none);
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t at = bytes.find(std::string("Software\0string", 15));
  ASSERT_NE(at, std::string::npos);
  f.seekp(static_cast<std::streamoff>(at));
  f.write("channels", 8);  // same length: the rest of the header is unchanged
  f.close();
  EXPECT_NE(read_error(path).find("corrupt EXR header: attribute 'channels' appears twice"),
            std::string::npos) << read_error(path);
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

TEST(ImageIo, ChannelsComeInCanonicalOrderThenByName) {
  // OpenEXR stores channels sorted by name; read_image puts the canonical ones first.
  Image img(2, 2, {"zz", "specular.B", "R", "A", "ambient.R", "Z", "B", "G", "aa"});
  for (int c = 0; c < img.channel_count(); ++c) img.at(1, 0, c) = static_cast<float>(c);
  const std::string path = temp_path("order.exr");
  write_exr(img, path, ExrCompression::none);
  const Image back = read_image(path);
  const std::vector<std::string> expected = {"R", "G", "B", "A", "ambient.R", "specular.B",
                                             "Z", "aa", "zz"};
  EXPECT_EQ(back.channels, expected);
  for (int c = 0; c < img.channel_count(); ++c)
    EXPECT_EQ(back.at(1, 0, back.channel_index(img.channels[static_cast<std::size_t>(c)])),
              static_cast<float>(c));
}

TEST(OiioPlugin, LoadsTheFirstUsablePathAndNamesEveryFailure) {
  const std::string missing = temp_path("no-such-plugin.so");
  const std::string not_elf = temp_path("not-a-plugin.so");
  std::ofstream(not_elf) << "not a shared object\n";
  const AdsxOiioApi& api = load_oiio_plugin({missing, not_elf, ADSX_OIIO_PLUGIN_FILE});
  EXPECT_EQ(api.abi, ADSX_OIIO_ABI);
  EXPECT_EQ(std::string(api.oiio_version).substr(0, 2), "2.");
  try {
    load_oiio_plugin({missing, not_elf});
    FAIL() << "loaded a plugin from neither path";
  } catch (const ExternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(missing + " (missing)"), std::string::npos) << what;
    EXPECT_NE(what.find(not_elf + " ("), std::string::npos) << what;
  }
  // A shared object that is not the plugin: no adsx_oiio_api symbol.
  const std::string zlib = "/lib/x86_64-linux-gnu/libz.so.1";
  if (!fs::exists(zlib)) GTEST_SKIP() << zlib << " not found";
  try {
    load_oiio_plugin({zlib});
    FAIL() << "took zlib for the plugin";
  } catch (const ExternalError& e) {
    EXPECT_NE(std::string(e.what()).find(zlib + " (not an adsx OpenImageIO plugin"),
              std::string::npos) << e.what();
  }
}

TEST(OiioPlugin, ColourMapThroughThePlugin) {
  const AdsxOiioApi& api = oiio_plugin();
  const float values[] = {0.0f, 1.0f};
  float rgb[6] = {};
  ASSERT_EQ(api.colour_map(values, 2, 1, "inferno", rgb), nullptr);
  EXPECT_LT(rgb[0] + rgb[1] + rgb[2], 0.1f);  // inferno starts near black
  EXPECT_GT(rgb[3] + rgb[4], 1.5f);           // and ends in pale yellow
  EXPECT_NE(api.colour_map(values, 2, 1, "no-such-map", rgb), nullptr);
}

// PixelBuffer::for_overwrite takes the mapping of the last large buffer released when
// the size matches, with its values; nothing else ever does.
TEST(PixelBuffer, ForOverwriteReusesOnlyTheReleasedMappingOfItsSize) {
  const std::size_t n = std::size_t(3) << 20;  // 12 MiB: its own mapping
  {
    PixelBuffer first(n);
    first[n / 2] = 7.0f;
  }
  // A plain buffer of the same size never takes it: zeros, always.
  {
    PixelBuffer plain(n);
    EXPECT_EQ(plain[n / 2], 0.0f);
  }
  // `plain` was released in turn and is now the spare, still holding zeros at n / 2,
  // while `first` went back to the kernel. Write a mark for the next owner to find.
  bool zeroed = true;
  float* spare = nullptr;
  {
    PixelBuffer again = PixelBuffer::for_overwrite(n, &zeroed);
    EXPECT_FALSE(zeroed);
    again[n / 3] = 5.0f;
    spare = again.data();
  }
  PixelBuffer taken = PixelBuffer::for_overwrite(n, &zeroed);
  EXPECT_FALSE(zeroed);
  EXPECT_EQ(taken.data(), spare);
  EXPECT_EQ(taken[n / 3], 5.0f);  // whatever the released buffer held
  // The spare is taken: the next one is new, and zeros.
  PixelBuffer next = PixelBuffer::for_overwrite(n, &zeroed);
  EXPECT_TRUE(zeroed);
  EXPECT_EQ(next[n / 3], 0.0f);
  // Another size is never the spare's.
  { PixelBuffer released_again(n); }
  PixelBuffer other = PixelBuffer::for_overwrite(n + 1024, &zeroed);
  EXPECT_TRUE(zeroed);
  // Small buffers (calloc) and ones above 128 MiB are not kept.
  { PixelBuffer small(1000); }
  PixelBuffer small_again = PixelBuffer::for_overwrite(1000, &zeroed);
  EXPECT_TRUE(zeroed);
  const std::size_t huge = (std::size_t(129) << 20) / sizeof(float);
  { PixelBuffer big(huge); }
  PixelBuffer big_again = PixelBuffer::for_overwrite(huge, &zeroed);
  EXPECT_TRUE(zeroed);
}

TEST(Image, TakesOnlyAPixelBufferOfItsSize) {
  bool zeroed = false;
  const Image image(4, 3, {"R", "G"}, PixelBuffer::for_overwrite(24, &zeroed));
  EXPECT_EQ(image.pixels.size(), 24u);
  EXPECT_THROW(Image(4, 3, {"R"}, PixelBuffer(24)), std::logic_error);
}

TEST(Srgb, TransferFunction) {
  EXPECT_EQ(srgb_encode(0.0), 0.0);
  EXPECT_EQ(srgb_encode(1.0), 1.0);
  EXPECT_DOUBLE_EQ(srgb_encode(0.002), 12.92 * 0.002);
  EXPECT_NEAR(srgb_encode(0.5), 0.735356983, 1e-9);
  EXPECT_EQ(srgb_encode(-1.0), 0.0);
  EXPECT_EQ(srgb_encode(7.0), 1.0);
}

// The table's code is the rounded encoding itself: on seeded values over the whole
// range and on the 200 doubles either side of every code's boundary, where a threshold
// one ulp off would show.
TEST(Srgb, CodeIsTheRoundedEncodingExactly) {
  auto direct = [](double v) { return static_cast<int>(std::lround(255.0 * srgb_encode(v))); };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-0.1, 1.1);
  int checked = 0;
  for (int i = 0; i < 200000; ++i, ++checked) {
    const double v = uniform(rng);
    ASSERT_EQ(srgb_code(v), direct(v)) << v;
  }
  for (int c = 1; c < 256; ++c) {
    double v = srgb_decode((c - 0.5) / 255.0);
    for (int k = 0; k < 100; ++k) v = std::nextafter(v, 0.0);
    for (int k = 0; k < 200; ++k, ++checked, v = std::nextafter(v, 2.0))
      ASSERT_EQ(srgb_code(v), direct(v)) << "near code " << c << ": " << v;
  }
  // Either side of each of the lookup's 4096 bucket edges b / 4096.
  for (int b = 1; b < 4096; ++b) {
    double v = b / 4096.0;
    for (int k = 0; k < 3; ++k) v = std::nextafter(v, 0.0);
    for (int k = 0; k < 7; ++k, ++checked, v = std::nextafter(v, 2.0))
      ASSERT_EQ(srgb_code(v), direct(v)) << "near bucket " << b << ": " << v;
  }
  EXPECT_EQ(srgb_code(std::nan("")), 0);
  EXPECT_EQ(srgb_code(-1.0), 0);
  EXPECT_EQ(srgb_code(1.0), 255);
  EXPECT_EQ(srgb_code(INFINITY), 255);
  EXPECT_EQ(srgb_code(srgb_decode(128.0 / 255.0)), 128);
  EXPECT_GT(checked, 250000);
}

}  // namespace
}  // namespace adsx
