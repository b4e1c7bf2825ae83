#pragma once
// Reports of comparisons: the text table, JSON, JUnit XML, HTML, and the images they show
// (docs/comparing.md "Reports" documents every field).
// Conventions:
//   - A report is built from a list of ComparisonRecord, so one page or file can hold
//     any number of comparisons (the suite feeds many; `adsx compare` feeds one).
//   - Text is returned as std::string; nothing here writes except the write_* functions,
//     which write through image/image.h (atomic renames) and throw InputError on an
//     unwritable path.
//   - Heat maps: per pixel the largest |a - b| over the component's channels, divided by
//     the scale, through the "inferno" colour map (black 0 → pale yellow 1); the scale is
//     the component's largest error over the whole image (1 when the images are equal).
//   - Thumbnails are 8-bit sRGB PNGs of the linear values (exposure 1, clamped);
//     coverage is shown as grey A.
//   - JSON never holds NaN or infinity: +inf (PSNR of identical data, hard_max without a
//     limit) is written as null.

#include "compare/compare.h"
#include "core/files.h"
#include "image/image.h"

#include <string>
#include <vector>

namespace adsx {

struct ComponentImages {
  Component component = Component::combined;
  std::string a_png, b_png, diff_png;  // paths as written
  double diff_scale = 0.0;             // the error that maps to the top of the colour map
};

struct ComparisonRecord {
  std::string scene;                  // e.g. "torus_phong"; free text
  std::string backend_a = "A";        // e.g. "reference"
  std::string backend_b = "B";        // e.g. "povray"
  std::string path_a, path_b;         // the two image files
  std::string command;                // the command line that reproduces this comparison
  ComparisonResult result;
  std::vector<ComponentImages> images;  // optional, from write_report_images
  // A failing comparison's diagnosis (diagnosis/diagnose.h): its line, and when it named
  // a mistake, the reference rendered with that mistake against B (a_png the mistake's
  // render, b_png B, diff_png their difference), as write_report_images makes them.
  std::string diagnosis;
  std::string diagnosis_named;  // the named hypothesis, in words
  std::string diagnosis_json;   // its ranked hypotheses (diagnosis_to_json), for the JSON report
  std::vector<ComponentImages> diagnosis_images;
};

// The table `adsx compare` prints: one row per component and pixel class.
// Text escaped for XML and HTML attribute values and content (& < > " ').
std::string xml_escape(const std::string& text);

std::string format_table(const ComparisonRecord& record);

std::string report_json(const std::vector<ComparisonRecord>& records);
// One testcase per comparison x component; failing ones carry the numbers.
std::string report_junit(const std::vector<ComparisonRecord>& records);
// A self-contained page (inline CSS and JS, no network); image paths are made relative
// to the directory of `html_path`. `command` is the command line that made the page.
std::string report_html(const std::vector<ComparisonRecord>& records, const std::string& html_path,
                        const std::string& command);

// Writes, for every component of record.result, A and B thumbnails and the heat map into
// `dir` (created if missing) as <prefix><component>.{a,b,diff}.png, and fills
// record.images. With `shared_a` (the files of one A, core/files.h), A's thumbnails
// are made through it: written once, linked into every other folder.
void write_report_images(const Image& a, const Image& b, ComparisonRecord& record,
                         const std::string& dir, const std::string& prefix,
                         SharedFiles* shared_a = nullptr);

// Writes <dir>/<component>.diff.exr (signed a - b, the component's channel names) and
// <dir>/<component>.heat.png for every component of `result`; returns the files written.
std::vector<std::string> write_difference_images(const Image& a, const Image& b,
                                                 const ComparisonResult& result,
                                                 const std::string& dir);

// Largest |a - b| over the component's channels per pixel (row-major): the heat map's
// values before scaling; exposed for its tests.
std::vector<float> max_abs_difference(const Image& a, const Image& b, Component component);

}  // namespace adsx
