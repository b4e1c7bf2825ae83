// The at-a-glance grid (compare/grid_html.h): a table of cells of coloured marks.

#include "compare/grid_html.h"

#include "compare/report.h"

#include <sstream>

namespace adsx {

const char* grid_state_class(GridState state) {
  switch (state) {
    case GridState::pass: return "pass";
    case GridState::warn: return "warn";
    case GridState::fail: return "fail";
    case GridState::not_expressible: return "nx";
    case GridState::skip: return "skip";
    case GridState::none: break;
  }
  return "none";
}

GridState grid_state(Verdict verdict) {
  switch (verdict) {
    case Verdict::pass: return GridState::pass;
    case Verdict::warn: return GridState::warn;
    case Verdict::fail: return GridState::fail;
  }
  return GridState::none;
}

std::string grid_style() {
  // Marks in the suite table's colours, cells in lighter tints of the same; one line
  // of marks and one of note keep every row the same height.
  return "<style>table.adsx-grid{border-collapse:collapse;font-size:10px;width:auto;margin:4px 0 10px}"
         "table.adsx-grid th,table.adsx-grid td{border:1px solid #ccc;padding:1px 3px;text-align:left;"
         "vertical-align:top;line-height:12px;white-space:nowrap}"
         "table.adsx-grid th{background:#eee;font-weight:600;cursor:default}"
         "table.adsx-grid th .h{max-width:8em;white-space:normal;overflow-wrap:anywhere}"
         "table.adsx-grid td.none{background:#fff}table.adsx-grid td.pass{background:#eefaee}"
         "table.adsx-grid td.warn{background:#fbf8e4}table.adsx-grid td.fail{background:#fbe1e1;"
         "outline:1px solid #c44;outline-offset:-1px}table.adsx-grid td.nx{background:#eef0fd}"
         "table.adsx-grid td.skip{background:#f2f2f2}"
         "table.adsx-grid a{color:inherit;text-decoration:none;display:block}"
         "table.adsx-grid .m{display:inline-block;width:11px;height:11px;margin-right:1px;"
         "font-size:9px;line-height:11px;text-align:center;border:1px solid rgba(0,0,0,.25)}"
         "table.adsx-grid .m.pass{background:#9e9}table.adsx-grid .m.warn{background:#ee9}"
         "table.adsx-grid .m.fail{background:#e99}table.adsx-grid .m.nx{background:#bcf}"
         "table.adsx-grid .m.skip{background:#ddd}table.adsx-grid .m.none{background:#fff}"
         "table.adsx-grid .t{margin-right:3px;font-weight:600}"
         "table.adsx-grid .n{display:block;max-width:12em;overflow:hidden;text-overflow:ellipsis;"
         "font-size:9px;color:#800}</style>\n";
}

std::string grid_cell_html(const GridCell& cell) {
  std::ostringstream out;
  out << "<td class=\"" << grid_state_class(cell.state) << "\"";
  if (!cell.title.empty()) out << " title=\"" << xml_escape(cell.title) << "\"";
  out << ">";
  if (cell.state == GridState::none) return out.str() + "</td>";
  if (!cell.href.empty()) out << "<a href=\"" << xml_escape(cell.href) << "\">";
  if (!cell.text.empty()) out << "<span class=\"t\">" << xml_escape(cell.text) << "</span>";
  for (const GridMark& m : cell.marks) {
    out << "<span class=\"m " << grid_state_class(m.state) << "\"";
    if (!m.title.empty()) out << " title=\"" << xml_escape(m.title) << "\"";
    out << ">" << xml_escape(m.label) << "</span>";
  }
  if (!cell.note.empty()) out << "<span class=\"n\">" << xml_escape(cell.note) << "</span>";
  if (!cell.href.empty()) out << "</a>";
  out << "</td>";
  return out.str();
}

std::string grid_html(const Grid& grid) {
  std::ostringstream out;
  out << grid_style() << "<table class=\"adsx-grid\"";
  if (!grid.id.empty()) out << " id=\"" << xml_escape(grid.id) << "\"";
  out << "><thead><tr><th>" << xml_escape(grid.corner) << "</th>";
  // A long column name wraps (backend files' names can be long); row names do not.
  for (const std::string& c : grid.columns) out << "<th><div class=\"h\">" << xml_escape(c) << "</div></th>";
  out << "</tr></thead><tbody>\n";
  const GridCell empty;
  for (std::size_t r = 0; r < grid.rows.size(); ++r) {
    out << "<tr><th>" << xml_escape(grid.rows[r]) << "</th>";
    for (std::size_t c = 0; c < grid.columns.size(); ++c) {
      const bool present = r < grid.cells.size() && c < grid.cells[r].size();
      out << grid_cell_html(present ? grid.cells[r][c] : empty);
    }
    out << "</tr>\n";
  }
  out << "</tbody></table>\n";
  return out.str();
}

}  // namespace adsx
