#pragma once
// Shared by the accuracy-study sources only (not a public header): error rows from the
// compare module, and the peer runs. Same conventions as bench/accuracy.h.

#include "accuracy/accuracy.h"
#include "compare/tolerances.h"
#include "image/image.h"

#include <vector>

namespace adsx::bench_detail {

// compare_images(truth, image) reduced to rows for `components` × {all, interior, edge}.
std::vector<ErrorRow> error_rows(const Image& truth, const Image& image,
                                 const std::vector<Component>& components);

bool is_perfect_square(int n);

// The points of every backend in options.peers, appended to report; skips are notes.
void run_peers(const Scene& base, const Image& truth, const AccuracyOptions& options,
               AccuracyReport& report);

}  // namespace adsx::bench_detail
