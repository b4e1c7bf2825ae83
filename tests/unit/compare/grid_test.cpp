// The at-a-glance grid (compare/grid_html.h): cells, marks, notes, links, escaping.

#include "compare/grid_html.h"

#include <gtest/gtest.h>

namespace adsx {
namespace {

TEST(GridHtml, ACellHoldsItsTextMarksNoteAndLink) {
  GridCell cell;
  cell.state = GridState::fail;
  cell.text = "7/10";
  cell.marks.push_back({"a", GridState::pass, "ambient: pass"});
  cell.marks.push_back({"s", grid_state(Verdict::fail), "specular: fail"});
  cell.note = "specular <not> gated";
  cell.href = "#unit-3";
  cell.title = "fails: \"specular\"";
  EXPECT_EQ(grid_cell_html(cell),
            "<td class=\"fail\" title=\"fails: &quot;specular&quot;\"><a href=\"#unit-3\">"
            "<span class=\"t\">7/10</span><span class=\"m pass\" title=\"ambient: pass\">a</span>"
            "<span class=\"m fail\" title=\"specular: fail\">s</span>"
            "<span class=\"n\">specular &lt;not&gt; gated</span></a></td>");
}

TEST(GridHtml, EveryStateHasItsOwnClass) {
  EXPECT_STREQ(grid_state_class(GridState::pass), "pass");
  EXPECT_STREQ(grid_state_class(GridState::warn), "warn");
  EXPECT_STREQ(grid_state_class(GridState::fail), "fail");
  EXPECT_STREQ(grid_state_class(GridState::not_expressible), "nx");
  EXPECT_STREQ(grid_state_class(GridState::skip), "skip");
  EXPECT_STREQ(grid_state_class(GridState::none), "none");
  EXPECT_EQ(grid_state(Verdict::warn), GridState::warn);
  EXPECT_EQ(grid_state(Verdict::pass), GridState::pass);
}

// An empty cell shows nothing, not even a link; missing cells of a short row are empty.
TEST(GridHtml, MissingCellsAreEmpty) {
  Grid grid;
  grid.id = "g";
  grid.corner = "case";
  grid.columns = {"x", "y"};
  grid.rows = {"r<1>"};
  GridCell full;
  full.state = GridState::pass;
  full.href = "#a";
  grid.cells = {{full}};
  const std::string html = grid_html(grid);
  EXPECT_NE(html.find("<table class=\"adsx-grid\" id=\"g\">"), std::string::npos);
  EXPECT_NE(html.find("<tr><th>r&lt;1&gt;</th><td class=\"pass\"><a href=\"#a\"></a></td>"
                      "<td class=\"none\"></td></tr>"),
            std::string::npos)
      << html;
  GridCell empty;
  empty.href = "#b";
  EXPECT_EQ(grid_cell_html(empty), "<td class=\"none\"></td>");
}

}  // namespace
}  // namespace adsx
