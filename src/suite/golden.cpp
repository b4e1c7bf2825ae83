// The golden-image store: provenance, check and update (golden.h, docs/golden.md).

#include "suite/golden.h"

#include "backends/registry.h"
#include "compare/compare.h"
#include "core/error.h"
#include "core/files.h"
#include "exporters/common/process.h"
#include "image/image.h"
#include "json/strict.h"
#include "render/renderer.h"
#include "scene/load.h"

#include <nlohmann/json.hpp>

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace adsx {

namespace fs = std::filesystem;
using Entries = std::vector<std::pair<std::string, GoldenProvenance>>;

namespace {

// A provenance file is a few kilobytes per case.
constexpr std::uintmax_t max_provenance_bytes = 1 << 20;

void sort_entries(Entries& entries) {
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return std::make_pair(backend_order(a.first), a.first) < std::make_pair(backend_order(b.first), b.first);
  });
}

const GoldenProvenance* find_entry(const Entries& entries, const std::string& backend) {
  for (const auto& [name, p] : entries)
    if (name == backend) return &p;
  return nullptr;
}

void set_entry(Entries& entries, const std::string& backend, const GoldenProvenance& p) {
  for (auto& [name, q] : entries)
    if (name == backend) {
      q = p;
      return;
    }
  entries.emplace_back(backend, p);
  // Keep the registry's backend order so the file does not churn.
  sort_entries(entries);
}

// ---- The environment a golden is made in ------------------------------------------

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string platform_name() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  return std::string(u.sysname) + " " + u.release + " " + u.machine;
}

// The non-empty lines `argv` prints (stdout and stderr), or {} when it cannot run.
std::vector<std::string> output_lines(const std::vector<std::string>& argv) {
  const std::string exe = argv[0].find('/') == std::string::npos ? find_executable(argv[0]) : argv[0];
  if (exe.empty()) return {};
  const fs::path log = fs::temp_directory_path() / ("adsx-golden-" + std::to_string(::getpid()) + ".txt");
  ProcessOptions options;
  options.log_path = log.string();
  options.timeout_seconds = 60.0;  // --version and rev-parse take milliseconds: only a hang hits this
  std::vector<std::string> args = argv;
  args[0] = exe;
  std::vector<std::string> lines;
  if (run_process(args, options).succeeded()) {
    std::istringstream in(read_text_file(log.string()));
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(line);
  }
  std::error_code ec;
  fs::remove(log, ec);
  return lines;
}

std::string git_commit(const std::string& git_dir) {
  if (git_dir.empty()) return "unknown";
  const auto lines = output_lines({"git", "-C", git_dir, "rev-parse", "HEAD"});
  return lines.size() == 1 && lines[0].size() == 40 ? lines[0] : "unknown";
}

// ---- Images -----------------------------------------------------------------------

Image read_golden(const std::string& path, const GoldenProvenance& provenance) {
  Image image = read_image(path);
  for (const std::string& name : provenance.half_channels) {
    const int c = image.channel_index(name);
    if (c >= 0) image.from_half[static_cast<std::size_t>(c)] = true;
  }
  return image;
}

std::size_t differing_pixels(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) return a.pixels.size();
  std::size_t count = 0;
  const std::size_t n = a.channels.size();
  for (std::size_t p = 0; p + n <= a.pixels.size(); p += n)
    if (std::memcmp(&a.pixels[p], &b.pixels[p], n * sizeof(float)) != 0) ++count;
  return count;
}

// ---- Leftovers of killed writers ---------------------------------------------------

void remove_leftover_temporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& f : fs::directory_iterator(dir, ec))
    if (is_temporary_name(f.path().filename().string())) fs::remove(f.path(), ec);
}

// ---- Check ------------------------------------------------------------------------

// A case's fresh reference renders, made once per distinct compared scene.
struct CaseRenders {
  Scene scene;
  std::map<std::string, Image> by_scene;  // keyed by tessellation_key

  const Image& of(const Backend& backend) {
    const Scene compared = backend.reference_scene(scene);
    const std::string key = tessellation_key(compared);
    auto it = by_scene.find(key);
    if (it == by_scene.end()) it = by_scene.emplace(key, render(compared)).first;
    return it->second;
  }
};

// The backends of the selected specs, created once.
class BackendCache {
 public:
  const Backend& get(const std::string& spec) {
    auto it = backends_.find(spec);
    if (it == backends_.end()) it = backends_.emplace(spec, suite_backends({spec}).front()).first;
    return *it->second;
  }

 private:
  std::map<std::string, std::shared_ptr<const Backend>> backends_;
};

// Whether a case's backend is in a --backend list (empty: every one): by spec, or by
// its backend file.
bool backend_selected(const std::vector<std::string>& list, const BackendCase& b) {
  if (list.empty()) return true;
  for (const std::string& spec : list) {
    if (spec == b.backend) return true;
    std::error_code ec;
    if (!b.file.empty() && is_backend_file_spec(spec) && fs::equivalent(spec, b.file, ec)) return true;
  }
  return false;
}

// What a golden holds, as terms: a component whose channels are missing is one its
// backend could not express.
TermSupport golden_terms(const Image& golden) {
  TermSupport terms;
  for (Component c : all_components())
    for (const std::string& channel : component_channels(c))
      if (!golden.has_channel(channel)) terms[c] = Expressibility::not_expressible("absent from the golden");
  return terms;
}

// Judges `image` (a golden or a fresh render) against the reference render under the
// case's expectation and tolerance, comparing the terms the image holds.
// A unit that expects a diagnosis is diagnosed on `compared_scene` (what the reference
// rendered for it), as the suite does.
UnitResult judge_image(const BackendCase& b, const Scene& compared_scene, const Image& reference, const Image& image,
                       const std::string& name) {
  CompareOptions compare;
  compare.name_a = "reference";
  compare.name_b = name;
  UnitResult unit;
  unit.expected = b.expected;
  unit.terms = golden_terms(image);
  compare.components.clear();
  for (Component c : all_components())
    if (unit.terms.renders(c)) compare.components.push_back(c);
  unit.status = UnitStatus::compared;
  unit.record.emplace();
  unit.record->result = compare_images(reference, image, b.tolerances, compare);
  if (!b.expected.diagnosis.empty())
    diagnose_unit(compared_scene, reference, image, b.tolerances, compare.components, {}, unit);
  judge_unit(unit, false);
  return unit;
}

GoldenCheckEntry check_one(const SuiteCase& c, const BackendCase& b, const Backend& backend,
                           CaseRenders& renders, const Entries& entries, const std::string& images_dir) {
  GoldenCheckEntry entry{c.name, b.backend, GoldenStatus::fail, ""};
  const std::string path = golden_image_path(images_dir, c.name, b.backend);
  const bool exists = fs::exists(path);
  if (b.expected.kind == ExpectedKind::not_expressible) {
    entry.status = exists ? GoldenStatus::fail : GoldenStatus::not_expressible;
    entry.message = exists ? "a golden exists but suite.json expects not expressible: " + path
                           : "not expressible, as expected";
    return entry;
  }
  const GoldenProvenance* p = find_entry(entries, b.backend);
  if (!exists || !p) {
    entry.status = GoldenStatus::missing;
    entry.message = !exists ? "no golden " + path : "no provenance entry for " + b.backend;
    return entry;
  }
  if (p->scene_hash != renders.scene.content_hash) {
    entry.status = GoldenStatus::stale;
    entry.message = "scene changed since the golden was made (scene hash " + p->scene_hash + ", now " +
                    renders.scene.content_hash + ")";
    return entry;
  }
  try {
    const Image golden = read_golden(path, *p);
    const Image& reference = renders.of(backend);
    const std::size_t n = differing_pixels(reference, golden);
    if (n == 0) {
      entry.status = GoldenStatus::pass;
      entry.message = "bit-identical to a fresh reference render";
      return entry;
    }
    const UnitResult unit =
        judge_image(b, backend.reference_scene(renders.scene), reference, golden, b.backend + " golden");
    entry.status = unit.meets ? GoldenStatus::pass : GoldenStatus::fail;
    entry.message = unit.judgement;
    if (!unit.meets && reference.channels == golden.channels)
      entry.message += " (" + std::to_string(n) + " pixels differ from a fresh reference render)";
  } catch (const std::exception& e) {
    entry.status = GoldenStatus::fail;
    entry.message = e.what();
  }
  return entry;
}

// What a fresh render of a backend says of its golden. `stale` is "" when the render is
// the golden: the same bits, or for a backend whose bits depend on the CPU, within the
// case's tolerance. `note` says, for such a backend, whether the bits were the same and
// on which CPUs (the golden's renderer_details and this machine's): how "do its bits
// depend on the CPU" gets answered when a golden made on one machine is checked on another.
struct RerenderFinding {
  std::string stale;
  std::string note;
};

RerenderFinding rerender_finding(const UnitResult& unit, const Backend& backend, const BackendCase& b,
                                 const std::string& golden_path, const GoldenProvenance* provenance) {
  const Image image = read_image(unit.record->path_b);
  const Image golden = read_image(golden_path);
  const std::size_t n = differing_pixels(image, golden);
  if (backend.reproducible_across_machines())
    return {n == 0 ? "" : "re-render differs from the golden in " + std::to_string(n) + " pixels (exporter changed?)", ""};
  const std::string machines = provenance && !provenance->renderer_details.empty()
                                   ? " (golden made on " + provenance->renderer_details + "; here " +
                                         backend.machine_details() + ")"
                                   : "";
  if (n == 0) return {"", "re-render: the same bits" + machines};
  // Within the case's tolerance of the golden: a pass, whatever the case expects of
  // the backend against the reference (a known disagreement is between those two).
  BackendCase same = b;
  same.expected = Expectation{};
  const UnitResult judged = judge_image(same, Scene{}, golden, image, b.backend);
  if (!judged.meets) return {"re-render does not meet the tolerance against the golden: " + judged.judgement, ""};
  return {"", "re-render: " + std::to_string(n) + " pixels differ, within the tolerance" + machines};
}

// Re-renders the selected backends and marks goldens whose renderer version or image
// changed as stale.
void rerender_check(const std::vector<SuiteCase>& cases, const GoldenCheckOptions& options,
                    GoldenCheckResult& result) {
  if (options.scratch_dir.empty()) throw InputError("golden check --rerender: a scratch directory is required");
  SuiteRunOptions run;
  const std::vector<std::string> specs = options.backends.empty() ? case_backends(cases) : options.backends;
  run.backends = suite_backends(specs);
  run.out_dir = options.scratch_dir;
  run.require_renderers = options.require_renderers;
  const SuiteResult fresh = run_suite(cases, run);
  std::map<std::string, std::string> versions;
  for (const auto& backend : run.backends) versions[backend->spec()] = backend->version();
  for (const UnitResult& unit : fresh.units)
    for (GoldenCheckEntry& entry : result.entries) {
      if (entry.case_name != unit.case_name || entry.backend != unit.backend) continue;
      if (entry.status != GoldenStatus::pass) break;  // already reported
      if (unit.status == UnitStatus::renderer_missing) {
        if (options.require_renderers) entry.status = GoldenStatus::fail;
        entry.message += " (not re-rendered: renderer missing)";
        break;
      }
      if (unit.status != UnitStatus::compared) {
        entry.status = GoldenStatus::fail;
        entry.message = "re-render: " + unit.judgement;
        break;
      }
      const auto entries = read_provenance(golden_provenance_path(options.images_dir, entry.case_name));
      const GoldenProvenance* p = find_entry(entries, entry.backend);
      const std::string& now = versions[entry.backend];
      if (p && p->renderer_version != now) {
        entry.status = GoldenStatus::stale;
        entry.message = "renderer version changed: golden from '" + p->renderer_version + "', now '" + now + "'";
        break;
      }
      const auto backend = std::find_if(run.backends.begin(), run.backends.end(),
                                        [&](const auto& x) { return x->spec() == entry.backend; });
      const SuiteCase& c = *std::find_if(cases.begin(), cases.end(), [&](const SuiteCase& x) { return x.name == entry.case_name; });
      const RerenderFinding found =
          rerender_finding(unit, **backend, *c.find(entry.backend),
                           golden_image_path(options.images_dir, entry.case_name, entry.backend), p);
      if (!found.stale.empty()) {
        entry.status = GoldenStatus::stale;
        entry.message = found.stale;
      } else if (!found.note.empty()) {
        entry.message += "; " + found.note;
      }
      break;
    }
}

}  // namespace

std::string golden_image_path(const std::string& images_dir, const std::string& case_name,
                              const std::string& backend) {
  return (fs::path(images_dir) / case_name / (backend_file_stem(backend) + ".exr")).string();
}

std::vector<std::string> case_backends(const std::vector<SuiteCase>& cases) {
  std::vector<std::string> specs;
  for (const SuiteCase& c : cases)
    for (const BackendCase& b : c.backends) {
      const std::string& spec = b.file.empty() ? b.backend : b.file;
      if (std::find(specs.begin(), specs.end(), spec) == specs.end()) specs.push_back(spec);
    }
  std::stable_sort(specs.begin(), specs.end(), [](const std::string& a, const std::string& b) {
    return std::make_pair(backend_order(a), a) < std::make_pair(backend_order(b), b);
  });
  return specs;
}

std::string golden_provenance_path(const std::string& images_dir, const std::string& case_name) {
  return (fs::path(images_dir) / case_name / "provenance.json").string();
}

Entries read_provenance(const std::string& path) {
  Entries entries;
  if (!fs::exists(path)) return entries;
  const nlohmann::json j = strict::load_document(path, max_provenance_bytes, "provenance file");
  if (!j.is_object() || !j.contains("backends") || !j["backends"].is_object())
    throw InputError(path + ": expected an object with \"backends\"");
  for (const auto& entry : j["backends"].items()) {
    // Named references, not a structured binding: C++17 lambdas cannot capture those.
    const std::string& name = entry.key();
    const nlohmann::json& v = entry.value();
    // A registry spec or a backend file's name ([A-Za-z0-9._-]+, ':' before a mode).
    const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-' || ch == ':';
    });
    if (!valid) throw InputError(path + ": /backends/" + name + ": not a backend name");
    const auto text = [&](const char* key) {
      if (!v.contains(key) || !v[key].is_string())
        throw InputError(path + ": /backends/" + name + "/" + key + ": expected a string");
      return v[key].get<std::string>();
    };
    GoldenProvenance p;
    p.renderer = text("renderer");
    p.renderer_version = text("renderer_version");
    p.exporter_version = text("exporter_version");
    p.command = text("command");
    p.adsx_commit = text("adsx_commit");
    p.oiio_version = text("oiio_version");
    // Goldens written before adsx wrote EXRs through OpenEXR itself have no such key.
    if (v.contains("openexr_version")) p.openexr_version = text("openexr_version");
    p.platform = text("platform");
    p.date = text("date");
    p.scene_hash = text("scene_hash");
    p.compared_with = text("compared_with");
    if (v.contains("half_channels")) {
      if (!v["half_channels"].is_array())
        throw InputError(path + ": /backends/" + name + "/half_channels: expected an array of names");
      for (const auto& c : v["half_channels"]) {
        if (!c.is_string())
          throw InputError(path + ": /backends/" + name + "/half_channels: expected an array of names");
        p.half_channels.push_back(c.get<std::string>());
      }
    }
    if (v.contains("renderer_details")) p.renderer_details = text("renderer_details");
    entries.emplace_back(name, std::move(p));
  }
  // The parser sorts keys alphabetically; the file keeps the registry's backend order.
  sort_entries(entries);
  return entries;
}

std::string provenance_json(const std::string& case_name, const Entries& entries) {
  nlohmann::ordered_json j;
  j["adsx_golden"] = 1;
  j["scene"] = case_name;
  j["backends"] = nlohmann::ordered_json::object();
  for (const auto& [name, p] : entries) {
    nlohmann::ordered_json e;
    e["renderer"] = p.renderer;
    e["renderer_version"] = p.renderer_version;
    e["exporter_version"] = p.exporter_version;
    e["command"] = p.command;
    e["adsx_commit"] = p.adsx_commit;
    e["oiio_version"] = p.oiio_version;
    if (!p.openexr_version.empty()) e["openexr_version"] = p.openexr_version;
    e["platform"] = p.platform;
    e["date"] = p.date;
    e["scene_hash"] = p.scene_hash;
    e["compared_with"] = p.compared_with;
    e["half_channels"] = p.half_channels;
    if (!p.renderer_details.empty()) e["renderer_details"] = p.renderer_details;
    j["backends"][name] = e;
  }
  return j.dump(2) + "\n";
}

const char* golden_status_name(GoldenStatus status) {
  switch (status) {
    case GoldenStatus::pass: return "pass";
    case GoldenStatus::fail: return "FAIL";
    case GoldenStatus::stale: return "STALE";
    case GoldenStatus::missing: return "MISSING";
    case GoldenStatus::not_expressible: return "not expressible";
  }
  return "?";
}

bool GoldenCheckResult::passed() const {
  return std::all_of(entries.begin(), entries.end(), [](const GoldenCheckEntry& e) {
    return e.status == GoldenStatus::pass || e.status == GoldenStatus::not_expressible;
  });
}

std::vector<const GoldenCheckEntry*> GoldenCheckResult::with_status(GoldenStatus status) const {
  std::vector<const GoldenCheckEntry*> out;
  for (const GoldenCheckEntry& e : entries)
    if (e.status == status) out.push_back(&e);
  return out;
}

bool images_identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         differing_pixels(a, b) == 0;
}

GoldenCheckResult check_goldens(const std::vector<SuiteCase>& cases, const GoldenCheckOptions& options) {
  if (options.images_dir.empty()) throw InputError("golden check: an images directory is required");
  GoldenCheckResult result;
  BackendCache backends;
  for (const SuiteCase& c : cases) {
    CaseRenders renders;
    renders.scene = load_scene(c.scene_path);  // a broken golden scene stops the check
    Entries entries;
    std::string provenance_error;
    try {
      entries = read_provenance(golden_provenance_path(options.images_dir, c.name));
    } catch (const InputError& e) {
      provenance_error = e.what();
    }
    for (const BackendCase& b : c.backends) {
      if (!backend_selected(options.backends, b)) continue;
      if (!provenance_error.empty()) {
        result.entries.push_back({c.name, b.backend, GoldenStatus::fail, provenance_error});
        continue;
      }
      result.entries.push_back(
          check_one(c, b, backends.get(b.file.empty() ? b.backend : b.file), renders, entries, options.images_dir));
    }
  }
  if (options.rerender) rerender_check(cases, options, result);
  return result;
}

namespace {

// Writes one golden EXR unless the stored one has the same bits; true when written.
bool store_image(const Image& image, const std::string& path, const GoldenUpdateOptions& options) {
  if (fs::exists(path)) {
    try {
      if (images_identical(read_image(path), image)) return false;
    } catch (const InputError&) {  // unreadable: replace it
    }
  }
  fs::create_directories(fs::path(path).parent_path());
  write_exr(image, path, ExrCompression::zip, options.before_rename);
  return true;
}

bool store_text(const std::string& text, const std::string& path, const GoldenUpdateOptions& options) {
  if (fs::exists(path) && read_text_file(path) == text) return false;
  write_file_atomic(path, text, options.before_rename);
  return true;
}

// One `git diff --stat` line: binary files by size, text files by changed lines.
std::string stat_line(const std::string& name, const std::string& before, const std::string& after,
                      bool binary) {
  std::ostringstream line;
  line << " " << name << " | ";
  if (binary) {
    line << "Bin " << before.size() << " -> " << after.size() << " bytes";
    return line.str();
  }
  std::map<std::string, int> count;
  std::istringstream a(before), b(after);
  for (std::string l; std::getline(a, l);) ++count[l];
  int added = 0, removed = 0;
  for (std::string l; std::getline(b, l);)
    if (count[l] > 0) --count[l];
    else ++added;
  for (const auto& [l, n] : count) removed += n;
  line << added + removed << " " << std::string(static_cast<std::size_t>(std::min(added, 40)), '+')
       << std::string(static_cast<std::size_t>(std::min(removed, 40)), '-');
  return line.str();
}

GoldenProvenance make_provenance(const Backend& backend, const UnitResult& unit, const Scene& scene,
                                 const std::string& version, const std::string& commit,
                                 const GoldenUpdateOptions& options) {
  GoldenProvenance p;
  p.renderer = backend.renderer_name();
  p.renderer_version = version;
  p.exporter_version = ADSX_VERSION;
  p.command = options.command;
  p.adsx_commit = commit;
  p.oiio_version = oiio_version();
  p.openexr_version = openexr_version();
  p.platform = platform_name();
  p.date = utc_now();
  p.scene_hash = scene.content_hash;
  p.compared_with = backend.compared_with();
  p.half_channels = unit.half_channels;
  p.renderer_details = backend.machine_details();
  return p;
}

}  // namespace

GoldenUpdateResult update_goldens(const std::vector<SuiteCase>& cases, const GoldenUpdateOptions& options) {
  if (std::getenv("CI"))
    throw InputError("golden update: refused because CI is set (goldens are updated by a person, then reviewed)");
  if (options.images_dir.empty() || options.scratch_dir.empty())
    throw InputError("golden update: an images directory and a scratch directory are required");
  GoldenUpdateResult result;

  // What to render: every selected case x backend, or only what check does not pass.
  std::map<std::pair<std::string, std::string>, bool> wanted;
  std::vector<SuiteCase> to_run;
  if (options.only_failing) {
    GoldenCheckOptions check;
    check.images_dir = options.images_dir;
    check.backends = options.backends;
    for (const GoldenCheckEntry& e : check_goldens(cases, check).entries)
      if (e.status != GoldenStatus::pass && e.status != GoldenStatus::not_expressible)
        wanted[{e.case_name, e.backend}] = true;
    for (const SuiteCase& c : cases)
      if (std::any_of(c.backends.begin(), c.backends.end(),
                      [&](const BackendCase& b) { return wanted.count({c.name, b.backend}) > 0; }))
        to_run.push_back(c);
  } else {
    to_run = cases;
  }
  if (to_run.empty()) return result;

  SuiteRunOptions run;
  run.backends = suite_backends(options.backends.empty() ? case_backends(to_run) : options.backends);
  run.out_dir = options.scratch_dir;
  run.require_renderers = options.require_renderers;
  const SuiteResult fresh = run_suite(to_run, run);

  const std::string commit = git_commit(options.git_dir);
  std::map<std::string, std::string> versions;
  std::map<std::string, const Backend*> by_spec;
  for (const auto& backend : run.backends) {
    versions[backend->spec()] = backend->version();
    by_spec[backend->spec()] = backend.get();
  }
  for (const SuiteCase& c : to_run) {
    const fs::path dir = fs::path(options.images_dir) / c.name;
    remove_leftover_temporaries(dir);
    const Scene scene = load_scene(c.scene_path);
    const std::string provenance_path = golden_provenance_path(options.images_dir, c.name);
    const std::string provenance_before = fs::exists(provenance_path) ? read_text_file(provenance_path) : "";
    Entries entries = read_provenance(provenance_path);
    for (const UnitResult& unit : fresh.units) {
      if (unit.case_name != c.name) continue;
      if (options.only_failing && !wanted.count({c.name, unit.backend})) continue;
      const std::string label = c.name + " " + unit.backend;
      if (unit.status == UnitStatus::not_expressible && unit.meets) continue;  // nothing to store
      if (unit.status != UnitStatus::compared || !unit.meets) {
        result.not_updated.push_back(label + ": " + unit.judgement);
        if (!unit.skipped) ++result.not_updated_failures;
        continue;
      }
      const Image image = read_image(unit.record->path_b);
      const std::string path = golden_image_path(options.images_dir, c.name, unit.backend);
      const std::string before = fs::exists(path) ? read_text_file(path) : "";
      const bool wrote = store_image(image, path, options);
      const GoldenProvenance* old = find_entry(entries, unit.backend);
      const std::string& version = versions[unit.backend];
      if (wrote || !old || old->scene_hash != scene.content_hash || old->renderer_version != version)
        set_entry(entries, unit.backend,
                  make_provenance(*by_spec[unit.backend], unit, scene, version, commit, options));
      if (wrote) {
        result.changed.push_back(path);
        result.diff_stat += stat_line(fs::relative(path, options.images_dir).string(), before,
                                      read_text_file(path), true) + "\n";
      } else {
        result.unchanged.push_back(path);
      }
    }
    if (entries.empty()) continue;
    const std::string after = provenance_json(c.name, entries);
    if (store_text(after, provenance_path, options)) {
      result.changed.push_back(provenance_path);
      result.diff_stat += stat_line(fs::relative(provenance_path, options.images_dir).string(),
                                    provenance_before, after, false) + "\n";
    }
  }
  result.diff_stat += " " + std::to_string(result.changed.size()) + " files changed\n";
  return result;
}

}  // namespace adsx
