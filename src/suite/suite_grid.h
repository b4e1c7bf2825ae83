#pragma once
// The suite's at-a-glance grid (docs/suite.md, "index.html at a glance"): scenes x
// backends, one cell per unit drawn by compare/grid_html.h. suite_html draws it from a
// run, adsx suite merge from its shards' results.json (suite_report.cpp).

#include "compare/grid_html.h"
#include "suite/suite.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace adsx {

// The id of a unit's row in its suite page ("unit-<scene>.<backend>", characters other
// than letters, digits and . - _ : written _): the grid's cells link there.
std::string unit_anchor(const std::string& scene, const std::string& backend);

// One unit's cell: the five terms as marks (each its verdict; the unit's status when it
// was not compared), under them the catalogue title of the mistake its diagnosis named,
// its judgement and diagnosis line as tooltip, linking to `href`.
GridCell unit_grid_cell(const UnitResult& unit, const std::string& href);

// The legend line and the grid: scenes x backends in the units' order (cases by name,
// backends in registry order); units[i]'s cell links to href(i).
std::string suite_grid_html(const std::vector<UnitResult>& units,
                            const std::function<std::string(std::size_t)>& href);

}  // namespace adsx
