#pragma once
// The at-a-glance grid (docs/suite.md, "index.html"): rows x columns of cells, each cell
// a run of coloured marks (one per term) and, under them, a one-line note (the named
// mistake). Compact by design: 35 rows x 8 columns fit one 1920x1080 screen. The suite's
// index.html draws scenes x backends with it; any page with one judgement per row and
// column can (a class overview: submissions x cases, each cell its points as `text`).
// Conventions:
//   - States are the suite table's colours: pass green, warn yellow, fail red, nx blue
//     (not expressible, as expected), skip grey; a cell's state tints the whole cell,
//     a mark's colours the mark.
//   - Every string given is plain text; it is escaped here. A note longer than the cell
//     is cut with an ellipsis; the cell's title (its tooltip) should hold it whole.
//   - The page needs grid_style() once (grid_html includes it).

#include "compare/compare.h"

#include <string>
#include <vector>

namespace adsx {

enum class GridState { pass, warn, fail, not_expressible, skip, none };
// The CSS class: "pass", "warn", "fail", "nx", "skip", "none".
const char* grid_state_class(GridState state);
GridState grid_state(Verdict verdict);

struct GridMark {
  std::string label;  // one character or two: "a" for ambient
  GridState state = GridState::none;
  std::string title;  // its tooltip: "ambient: fail"
};

struct GridCell {
  GridState state = GridState::none;  // none: an empty cell (no such row x column)
  std::string text;                   // before the marks, e.g. "7/10"; "" for none
  std::vector<GridMark> marks;
  std::string note;   // under the marks; "" for none
  std::string href;   // where the cell links; "" for no link
  std::string title;  // the cell's tooltip
};

struct Grid {
  std::string id;      // the table's element id
  std::string corner;  // the header over the row names, e.g. "scene"
  std::vector<std::string> columns;
  std::vector<std::string> rows;
  std::vector<std::vector<GridCell>> cells;  // cells[row][column]; missing ones are empty
};

// The <style> element of every grid (scoped to table.adsx-grid).
std::string grid_style();
// One <td>: the marks, the note under them, all inside the link when there is one.
std::string grid_cell_html(const GridCell& cell);
// grid_style() and the <table>.
std::string grid_html(const Grid& grid);

}  // namespace adsx
