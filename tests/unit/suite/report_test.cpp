// The suite page's at-a-glance grid (suite_html, docs/suite.md "index.html"): a cell per
// scene x backend, its five terms as marks coloured by verdict, the named mistake under
// them only where the diagnosis named one, each cell linking to its unit's table row.

#include "diagnosis/catalogue.h"
#include "suite/suite.h"
#include "suite/suite_grid.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace adsx {
namespace {

// A compared unit whose components have the given verdicts (others pass), judged.
UnitResult compared(const std::string& scene, const std::string& backend,
                    const std::vector<std::pair<Component, Verdict>>& verdicts) {
  UnitResult unit;
  unit.case_name = scene;
  unit.backend = backend;
  unit.status = UnitStatus::compared;
  ComparisonRecord record;
  for (Component c : all_components()) {
    ComponentResult result;
    result.component = c;
    for (const auto& [component, verdict] : verdicts)
      if (component == c) result.verdict = verdict;
    result.reason = "because";
    record.result.components.push_back(result);
  }
  unit.record = record;
  judge_unit(unit, false);
  return unit;
}

// The four kinds of cell: alpha x reference passes; alpha x povray fails on specular and
// combined with a named mistake; beta x reference is not expressible, as expected; beta
// x povray is skipped (no renderer).
SuiteResult four_units() {
  SuiteResult result;
  result.units.push_back(compared("alpha", "reference", {}));
  UnitResult failing = compared("alpha", "povray", {{Component::specular, Verdict::fail},
                                                    {Component::combined, Verdict::fail}});
  failing.diagnosed = {"no-renormalise"};
  failing.diagnosis_line = "diagnosis: likely \"interpolated normal not renormalised\"";
  judge_unit(failing, false);
  result.units.push_back(failing);
  UnitResult nx;
  nx.case_name = "beta";
  nx.backend = "reference";
  nx.status = UnitStatus::not_expressible;
  nx.message = "no spot lights";
  nx.expected.kind = ExpectedKind::not_expressible;
  judge_unit(nx, false);
  result.units.push_back(nx);
  UnitResult missing;
  missing.case_name = "beta";
  missing.backend = "povray";
  missing.status = UnitStatus::renderer_missing;
  judge_unit(missing, false);
  result.units.push_back(missing);
  return result;
}

struct Cell {
  std::string css, title, body;
  std::vector<std::string> marks;  // each mark's class
};

std::string attribute(const std::string& tag, const std::string& name) {
  const std::size_t at = tag.find(" " + name + "=\"");
  if (at == std::string::npos) return "";
  const std::size_t from = at + name.size() + 3;
  return tag.substr(from, tag.find('"', from) - from);
}

// The grid's cells in row order, read from the page.
std::vector<Cell> grid_cells(const std::string& html) {
  const std::size_t begin = html.find("<table class=\"adsx-grid\" id=\"suite-grid\">");
  if (begin == std::string::npos) return {};
  const std::string grid = html.substr(begin, html.find("</table>", begin) - begin);
  std::vector<Cell> cells;
  for (std::size_t at = grid.find("<td"); at != std::string::npos; at = grid.find("<td", at + 1)) {
    const std::size_t open_end = grid.find('>', at);
    const std::string tag = grid.substr(at, open_end - at);
    Cell cell{attribute(tag, "class"), attribute(tag, "title"),
              grid.substr(open_end + 1, grid.find("</td>", open_end) - open_end - 1), {}};
    const std::string mark = "<span class=\"m ";
    for (std::size_t m = cell.body.find(mark); m != std::string::npos; m = cell.body.find(mark, m + 1)) {
      const std::size_t from = m + mark.size();
      cell.marks.push_back(cell.body.substr(from, cell.body.find('"', from) - from));
    }
    cells.push_back(cell);
  }
  return cells;
}

// The catalogue's words for the failing unit's mistake.
std::string mistake_title() {
  const Mistake* m = find_mistake("no-renormalise");
  return m ? m->title : "no-renormalise is not in the catalogue";
}

TEST(SuiteGrid, EachCellShowsItsTermsAndOnlyTheFailingOneItsMistake) {
  const std::string title = mistake_title();
  const SuiteResult result = four_units();
  ASSERT_FALSE(result.units[1].meets) << result.units[1].judgement;
  const std::string html = suite_html(result, "/tmp/index.html", "cmd");
  const std::vector<Cell> cells = grid_cells(html);
  ASSERT_EQ(cells.size(), 4u) << "2 scenes x 2 backends";
  const std::vector<std::string> expected_css = {"pass", "fail", "nx", "skip"};
  const std::vector<std::vector<std::string>> expected_marks = {
      {"pass", "pass", "pass", "pass", "pass"},
      {"pass", "pass", "fail", "fail", "pass"},
      {"nx", "nx", "nx", "nx", "nx"},
      {"skip", "skip", "skip", "skip", "skip"}};
  for (std::size_t i = 0; i < cells.size(); ++i) {
    SCOPED_TRACE(result.units[i].case_name + " x " + result.units[i].backend);
    EXPECT_EQ(cells[i].css, expected_css[i]);
    EXPECT_EQ(cells[i].marks, expected_marks[i]);
    EXPECT_EQ(cells[i].body.find(title) != std::string::npos, i == 1) << cells[i].body;
    // The tooltip gives the judgement; the link goes to the unit's row, which exists.
    EXPECT_NE(cells[i].title.find(xml_escape(result.units[i].judgement)), std::string::npos) << cells[i].title;
    const std::string anchor = "unit-" + result.units[i].case_name + "." + result.units[i].backend;
    EXPECT_NE(cells[i].body.find("href=\"#" + anchor + "\""), std::string::npos) << cells[i].body;
    EXPECT_NE(html.find("<tr id=\"" + anchor + "\">"), std::string::npos);
  }
  EXPECT_NE(cells[1].title.find("diagnosis: likely"), std::string::npos) << "the diagnosis line in the tooltip";
  EXPECT_LT(html.find("id=\"suite-grid\""), html.find("id=\"suite-table\"")) << "the grid above the table";
}

// Negative control: the same failing unit with its specular and combined passing, and
// no diagnosis, turns green and names nothing; the grid follows the verdicts.
TEST(SuiteGrid, AFixedUnitLosesItsRedMarksAndItsMistake) {
  SuiteResult result = four_units();
  result.units[1] = compared("alpha", "povray", {});
  const std::vector<Cell> cells = grid_cells(suite_html(result, "/tmp/index.html", "cmd"));
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[1].css, "pass");
  EXPECT_EQ(cells[1].marks, std::vector<std::string>(5, "pass"));
  for (const Cell& cell : cells) EXPECT_EQ(cell.body.find(mistake_title()), std::string::npos) << cell.body;
}

// Term gains are no catalogue entry: the cell says them as the diagnosis did.
TEST(SuiteGrid, TermGainsAreNamedAsTheDiagnosisSaidThem) {
  SuiteResult result = four_units();
  result.units[1].diagnosed = {"term-gains"};
  result.units[1].record->diagnosis_named = "specular x0.50";
  const std::vector<Cell> cells = grid_cells(suite_html(result, "/tmp/index.html", "cmd"));
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_NE(cells[1].body.find("<span class=\"n\">specular x0.50</span>"), std::string::npos) << cells[1].body;
  EXPECT_EQ(cells[1].body.find("term-gains"), std::string::npos) << cells[1].body;
}

// A scene without a unit for some backend gets an empty cell, not a shifted row.
TEST(SuiteGrid, AMissingUnitLeavesAnEmptyCell) {
  SuiteResult result = four_units();
  result.units.erase(result.units.begin() + 2);  // beta x reference
  const std::vector<Cell> cells = grid_cells(suite_html(result, "/tmp/index.html", "cmd"));
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[2].css, "none");
  EXPECT_TRUE(cells[2].marks.empty());
  EXPECT_EQ(cells[3].css, "skip") << "beta x povray stays in the povray column";
}

// A row's id keeps a spec's ':' (a valid id and fragment) and writes what a link would
// have to escape as '_'.
TEST(SuiteGrid, AnchorsAreSafeInALink) {
  EXPECT_EQ(unit_anchor("gouraud-blinn", "opengl:fixed-function"), "unit-gouraud-blinn.opengl:fixed-function");
  EXPECT_EQ(unit_anchor("a b", "my \"tracer\"#1"), "unit-a_b.my__tracer__1");
}

}  // namespace
}  // namespace adsx
