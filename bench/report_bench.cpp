// What a suite unit spends on its report after the comparison (docs/performance.md): the
// 256² blinn-phong golden against POV-Ray's, its comparison, and its report images (per
// component the A and B thumbnails and the heat map). Run: build/adsx_report_bench
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include "compare/compare.h"
#include "compare/report.h"
#include "compare/tolerances.h"
#include "image/image.h"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

const std::string golden = ADSX_SOURCE_DIR "/golden/images/blinn-phong/";

struct Pair {
  adsx::Image a = adsx::read_image(golden + "reference.exr");
  adsx::Image b = adsx::read_image(golden + "povray.exr");
};

const Pair& pair() {
  static const Pair p;
  return p;
}

void BM_Compare(benchmark::State& state) {
  const adsx::ToleranceSet tolerances = adsx::tolerance_preset("cross");
  for (auto _ : state) benchmark::DoNotOptimize(adsx::compare_images(pair().a, pair().b, tolerances, {}));
}
BENCHMARK(BM_Compare)->Unit(benchmark::kMillisecond);

void BM_ReportImages(benchmark::State& state) {
  const std::string dir = (std::filesystem::temp_directory_path() / "adsx_report_bench").string();
  adsx::ComparisonRecord record;
  record.result = adsx::compare_images(pair().a, pair().b, adsx::tolerance_preset("cross"), {});
  for (auto _ : state) adsx::write_report_images(pair().a, pair().b, record, dir, "");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReportImages)->Unit(benchmark::kMillisecond);

// B's EXR as the suite writes it (zlib level 1) and as `adsx render` does (RLE).
void BM_WriteExr(benchmark::State& state) {
  const auto compression = static_cast<adsx::ExrCompression>(state.range(0));
  const std::string path = (std::filesystem::temp_directory_path() / "adsx_report_bench.exr").string();
  for (auto _ : state) adsx::write_exr(pair().b, path, compression);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteExr)
    ->Arg(static_cast<int>(adsx::ExrCompression::zip_fast))
    ->Arg(static_cast<int>(adsx::ExrCompression::rle))
    ->Arg(static_cast<int>(adsx::ExrCompression::none))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
