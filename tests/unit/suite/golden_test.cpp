// The golden store (suite/golden.h): update writes new goldens, leaves identical ones
// untouched (same inode and mtime) and rewrites changed ones; a crash between the
// temporary write and the rename leaves the old golden intact; CI refuses. check passes
// on the committed goldens with no renderer on PATH, and fails (naming the case and
// backend) for a corrupted golden or a scene changed without its golden.

#include "core/error.h"
#include "image/image.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "suite/golden.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace adsx {
namespace {

namespace fs = std::filesystem;

// Small (32x32) so every update renders in milliseconds; `diffuse` varies the scene.
std::string scene_text(const std::string& diffuse) {
  return R"({
  "adsx": 1,
  "name": "golden-control",
  "image": { "width": 32, "height": 32 },
  "camera": { "eye": [0, 1.5, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45 },
  "lights": [ { "type": "directional", "direction": [-1, -1, -1] } ],
  "materials": { "clay": { "ambient": [0.1, 0.1, 0.1], "diffuse": )" + diffuse + R"(,
                           "specular": [0.5, 0.5, 0.5], "shininess": 20 } },
  "objects": [ { "type": "torus", "major_radius": 1.0, "minor_radius": 0.4, "material": "clay" } ]
})";
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct FileId {
  ino_t inode;
  timespec mtime;
};

FileId file_id(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0) << path;
  return {st.st_ino, st.st_mtim};
}

std::vector<std::string> visible_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().filename().string()[0] != '.') names.push_back(f.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class GoldenStore : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("CI");
    // A death-test child (re-executed binary) works in its parent's directory.
    const bool child = !GTEST_FLAG_GET(internal_run_death_test).empty();
    dir_ = fs::temp_directory_path() /
           ("adsx_golden_test_" + std::to_string(child ? ::getppid() : ::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    // The child re-runs the test body from the start: with scene A in place its first
    // update changes nothing, so only the update under EXPECT_EXIT writes.
    if (!child) {
      fs::remove_all(dir_);
      fs::create_directories(dir_ / "images");
    }
    write_scene("[0.8, 0.5, 0.3]");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write_scene(const std::string& diffuse) const {
    std::ofstream(dir_ / "control.json") << scene_text(diffuse);
  }
  std::vector<SuiteCase> cases() const {
    SuiteCase c;
    c.name = "control";
    c.scene_path = (dir_ / "control.json").string();
    BackendCase b;
    b.backend = "reference";
    b.tolerance_name = "exact";
    b.tolerances = tolerance_preset("exact");
    c.backends.push_back(b);
    return {c};
  }
  GoldenUpdateOptions update_options() const {
    GoldenUpdateOptions o;
    o.images_dir = images();
    o.scratch_dir = (dir_ / "scratch").string();
    o.backends = {"reference"};
    o.command = "golden_test";
    return o;
  }
  std::string images() const { return (dir_ / "images").string(); }
  std::string golden() const { return golden_image_path(images(), "control", "reference"); }

  fs::path dir_;
};

TEST_F(GoldenStore, UpdateWritesNewGoldenWithProvenance) {
  const GoldenUpdateResult r = update_goldens(cases(), update_options());
  const std::string provenance = golden_provenance_path(images(), "control");
  EXPECT_EQ(r.changed, (std::vector<std::string>{golden(), provenance}));
  EXPECT_TRUE(r.unchanged.empty());
  EXPECT_TRUE(r.ok());
  EXPECT_NE(r.diff_stat.find("2 files changed"), std::string::npos) << r.diff_stat;

  // The stored image is the reference render, bit for bit.
  EXPECT_TRUE(images_identical(read_image(golden()), render(load_scene(cases()[0].scene_path))));
  const auto entries = read_provenance(provenance);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].first, "reference");
  EXPECT_EQ(entries[0].second.scene_hash, load_scene(cases()[0].scene_path).content_hash);
  EXPECT_EQ(entries[0].second.oiio_version, oiio_version());
  EXPECT_EQ(entries[0].second.openexr_version, openexr_version());
  EXPECT_EQ(entries[0].second.command, "golden_test");
  EXPECT_EQ(entries[0].second.adsx_commit, "unknown");  // no git_dir given
  EXPECT_TRUE(entries[0].second.half_channels.empty());  // the reference writes float
}

TEST_F(GoldenStore, AProvenanceFileWithADuplicateKeyIsRefused) {
  update_goldens(cases(), update_options());
  const std::string provenance = golden_provenance_path(images(), "control");
  std::ifstream in(provenance);
  std::stringstream text;
  text << in.rdbuf();
  std::string twice = text.str();
  const std::size_t at = twice.find("\"scene_hash\"");
  ASSERT_NE(at, std::string::npos) << twice;
  twice.insert(at, "\"scene_hash\": \"0\", ");
  std::ofstream(provenance, std::ios::trunc) << twice;
  try {
    read_provenance(provenance);
    FAIL() << "accepted a duplicate key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("provenance.json: /backends/reference/scene_hash: duplicate key"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(GoldenStore, UnchangedGoldenIsNotRewritten) {
  update_goldens(cases(), update_options());
  const std::string provenance = golden_provenance_path(images(), "control");
  const FileId image_before = file_id(golden()), provenance_before = file_id(provenance);
  const GoldenUpdateResult r = update_goldens(cases(), update_options());
  EXPECT_TRUE(r.changed.empty());
  EXPECT_EQ(r.unchanged, std::vector<std::string>{golden()});
  const FileId image_after = file_id(golden()), provenance_after = file_id(provenance);
  EXPECT_EQ(image_after.inode, image_before.inode);
  EXPECT_EQ(image_after.mtime.tv_nsec, image_before.mtime.tv_nsec);
  EXPECT_EQ(image_after.mtime.tv_sec, image_before.mtime.tv_sec);
  EXPECT_EQ(provenance_after.inode, provenance_before.inode);
}

TEST_F(GoldenStore, ChangedSceneRewritesItsGolden) {
  update_goldens(cases(), update_options());
  const std::string old_bytes = read_bytes(golden());
  write_scene("[0.2, 0.6, 0.9]");
  const GoldenUpdateResult r = update_goldens(cases(), update_options());
  ASSERT_EQ(r.changed.size(), 2u);
  EXPECT_EQ(r.changed[0], golden());
  EXPECT_TRUE(read_bytes(golden()) != old_bytes);
  EXPECT_TRUE(images_identical(read_image(golden()), render(load_scene(cases()[0].scene_path))));
  GoldenCheckOptions check;
  check.images_dir = images();
  EXPECT_TRUE(check_goldens(cases(), check).passed());
}

TEST_F(GoldenStore, CrashBeforeRenameLeavesOldGoldenIntact) {
  update_goldens(cases(), update_options());
  const std::string old_bytes = read_bytes(golden());
  const std::vector<std::string> old_files = visible_files(dir_ / "images" / "control");
  write_scene("[0.2, 0.6, 0.9]");  // so the update has something to write
  // A forked child would inherit OpenImageIO's thread pool without its threads, so the
  // killed update runs in a freshly executed copy of this binary (threadsafe style).
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  GoldenUpdateOptions o = update_options();
  o.before_rename = [](const std::string& temporary, const std::string&) {
    // The new file is complete under its temporary name: die here, like a kill -9.
    if (fs::file_size(temporary) > 0) ::raise(SIGKILL);
  };
  EXPECT_EXIT(update_goldens(cases(), o); ::_exit(0), ::testing::KilledBySignal(SIGKILL), "");
  EXPECT_TRUE(read_bytes(golden()) == old_bytes);
  EXPECT_EQ(visible_files(dir_ / "images" / "control"), old_files);
  // The next update cleans the leftover temporary up and stores the new golden.
  update_goldens(cases(), update_options());
  for (const auto& f : fs::directory_iterator(dir_ / "images" / "control"))
    EXPECT_NE(f.path().filename().string().rfind(".tmp-", 0), 0u) << f.path();
  EXPECT_TRUE(read_bytes(golden()) != old_bytes);
}

TEST_F(GoldenStore, FailureBeforeRenameRemovesTheTemporary) {
  update_goldens(cases(), update_options());
  const std::string old_bytes = read_bytes(golden());
  write_scene("[0.2, 0.6, 0.9]");
  GoldenUpdateOptions o = update_options();
  o.before_rename = [](const std::string&, const std::string&) { throw std::runtime_error("injected"); };
  EXPECT_THROW(update_goldens(cases(), o), std::runtime_error);
  EXPECT_TRUE(read_bytes(golden()) == old_bytes);
  for (const auto& f : fs::directory_iterator(dir_ / "images" / "control"))
    EXPECT_NE(f.path().filename().string().rfind(".tmp-", 0), 0u) << f.path();
}

TEST_F(GoldenStore, RefusedWhenCiIsSet) {
  ::setenv("CI", "true", 1);
  EXPECT_THROW(update_goldens(cases(), update_options()), InputError);
  ::unsetenv("CI");
  EXPECT_FALSE(fs::exists(golden()));
  EXPECT_FALSE(fs::exists(dir_ / "scratch"));
}

TEST_F(GoldenStore, CheckReportsMissingThenStaleAfterSceneChange) {
  GoldenCheckOptions check;
  check.images_dir = images();
  GoldenCheckResult r = check_goldens(cases(), check);
  ASSERT_EQ(r.entries.size(), 1u);
  EXPECT_EQ(r.entries[0].status, GoldenStatus::missing);
  update_goldens(cases(), update_options());
  EXPECT_TRUE(check_goldens(cases(), check).passed());
  write_scene("[0.8, 0.5, 0.31]");  // a small change still changes the content hash
  r = check_goldens(cases(), check);
  EXPECT_FALSE(r.passed());
  ASSERT_EQ(r.with_status(GoldenStatus::stale).size(), 1u);
  EXPECT_EQ(r.entries[0].case_name, "control");
}

// ---- The committed store (golden/images) ------------------------------------------

const std::string source_dir = ADSX_SOURCE_DIR;

std::vector<SuiteCase> committed_cases(const std::string& glob) {
  return filter_cases(load_suite(source_dir + "/golden/suite.json").cases, glob);
}

// A copy of one case's committed goldens, to be damaged.
class CommittedCopy : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("adsx_golden_copy_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "images");
    fs::copy(source_dir + "/golden/images/" + case_name, dir_ / "images" / case_name);
  }
  void TearDown() override { fs::remove_all(dir_); }
  GoldenCheckOptions options() const {
    GoldenCheckOptions o;
    o.images_dir = (dir_ / "images").string();
    return o;
  }
  const GoldenCheckEntry& entry(const GoldenCheckResult& r, const std::string& backend) const {
    for (const GoldenCheckEntry& e : r.entries)
      if (e.case_name == case_name && e.backend == backend) return e;
    throw std::runtime_error("no entry");
  }
  const std::string case_name = "blinn-phong";  // reference, povray and blender goldens
  fs::path dir_;
};

TEST(CommittedGoldens, CheckPassesWithoutAnyRendererOnPath) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  GoldenCheckOptions o;
  o.images_dir = source_dir + "/golden/images";
  const GoldenCheckResult r = check_goldens(committed_cases(""), o);
  ::setenv("PATH", path.c_str(), 1);
  for (const GoldenCheckEntry& e : r.entries)
    EXPECT_TRUE(e.status == GoldenStatus::pass || e.status == GoldenStatus::not_expressible)
        << e.case_name << " " << e.backend << ": " << e.message;
  // Every case has at least its reference golden; povray and blender appear too.
  EXPECT_GE(r.with_status(GoldenStatus::pass).size(), committed_cases("").size() * 2);
}

TEST_F(CommittedCopy, CorruptedPovrayGoldenFailsNamingIt) {
  EXPECT_TRUE(check_goldens(committed_cases(case_name), options()).passed());  // the copy is good
  const std::string path = golden_image_path(options().images_dir, case_name, "povray");
  Image image = read_image(path);
  // Brighten a 4x4 block in the middle of the torus by 10 %: far beyond half ULPs.
  const int c = image.channel_index("diffuse.G");
  for (int y = image.height / 2 - 2; y < image.height / 2 + 2; ++y)
    for (int x = image.width / 2 - 2; x < image.width / 2 + 2; ++x) image.at(x, y, c) = image.at(x, y, c) * 1.1f + 0.01f;
  write_exr(image, path);
  const GoldenCheckResult r = check_goldens(committed_cases(case_name), options());
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(entry(r, "povray").status, GoldenStatus::fail);
  EXPECT_NE(entry(r, "povray").message.find("diffuse"), std::string::npos)
      << entry(r, "povray").message;
  EXPECT_EQ(entry(r, "reference").status, GoldenStatus::pass);
  EXPECT_EQ(entry(r, "blender").status, GoldenStatus::pass);
}

TEST_F(CommittedCopy, OneFlippedBitInTheReferenceGoldenFails) {
  const std::string path = golden_image_path(options().images_dir, case_name, "reference");
  Image image = read_image(path);
  const int c = image.channel_index("specular.R");
  float& v = image.at(image.width / 2, image.height / 3, c);
  v = std::nextafter(v, 2.0f);  // one ULP: only an exact comparison sees it
  write_exr(image, path);
  const GoldenCheckResult r = check_goldens(committed_cases(case_name), options());
  EXPECT_EQ(entry(r, "reference").status, GoldenStatus::fail);
  EXPECT_NE(entry(r, "reference").message.find("1 pixels differ"), std::string::npos)
      << entry(r, "reference").message;
}

TEST_F(CommittedCopy, SceneChangedWithoutUpdatingItsGoldenIsStale) {
  // The same case, its scene edited (one colour) in a copy.
  std::vector<SuiteCase> cases = committed_cases(case_name);
  std::string text = read_bytes(cases[0].scene_path);
  const std::string edited = (dir_ / (case_name + ".json")).string();
  const std::string key = "\"description\": \"";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + key.size(), "Edited. ");  // any value change changes the content hash
  std::ofstream(edited) << text;
  cases[0].scene_path = edited;
  const GoldenCheckResult r = check_goldens(cases, options());
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(r.with_status(GoldenStatus::stale).size(), r.entries.size()) << "every golden of the case";
  EXPECT_GE(r.entries.size(), 4u);
  EXPECT_EQ(entry(r, "povray").status, GoldenStatus::stale);
}

}  // namespace
}  // namespace adsx
