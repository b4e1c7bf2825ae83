// The HTML report: one self-contained page (inline CSS and vanilla JS, no network) with
// one row group per comparison x component; images are relative PNG files.

#include "compare/report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace adsx {

namespace fs = std::filesystem;

namespace {

std::string g(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// The diagnosis's best hypotheses (diagnosis_to_json's "ranked"), a line each: what it
// is, its residual, and whether it explains B or why not.
std::string ranked_html(const std::string& diagnosis_json) {
  if (diagnosis_json.empty()) return "";
  const nlohmann::json d = nlohmann::json::parse(diagnosis_json, nullptr, false);
  if (!d.is_object() || !d.contains("ranked") || d["ranked"].empty()) return "";
  std::ostringstream out;
  out << "<details><summary>hypotheses, best first</summary><ol>";
  int shown = 0;
  for (const nlohmann::json& h : d["ranked"]) {
    if (shown++ >= 8) break;
    out << "<li>" << xml_escape(h.value("title", "")) << ": residual " << g(h.value("residual", 0.0)) << ", "
        << (h.value("explains", false) ? "explains B" : xml_escape(h.value("failing", std::string("does not explain B"))))
        << "</li>";
  }
  out << "</ol></details>";
  return out.str();
}

// Full precision for sorting keys; JavaScript's parseFloat reads "Infinity".
std::string key(double v) {
  if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string relative_to(const std::string& path, const fs::path& dir) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec).lexically_normal();
  const fs::path rel = abs.lexically_relative(dir);
  return (rel.empty() ? abs : rel).generic_string();
}

constexpr const char* style = R"(
body{font-family:system-ui,sans-serif;margin:1em;background:#fafafa;color:#222}
table{border-collapse:collapse;width:100%;font-size:12px}
th,td{border:1px solid #ccc;padding:3px 6px;text-align:right;vertical-align:top}
th{background:#eee;cursor:pointer;user-select:none}
th.sorted-asc::after{content:" \25B2"} th.sorted-desc::after{content:" \25BC"}
td.t{text-align:left}
tr.main.fail td.status{background:#f4b6b6} tr.main.warn td.status{background:#f6e3a1}
tr.main.pass td.status{background:#bfe5bf}
tr.detail td{text-align:left;background:#fff}
.imgs{white-space:nowrap}
figure{display:inline-block;margin:0 4px;text-align:center}
figure img{width:96px;height:auto;image-rendering:pixelated;background:#444;display:block}
figcaption{font-size:11px}
code{background:#eee;padding:1px 3px}
table.classes{width:auto;margin-top:4px}
.controls{margin:.5em 0}
)";

constexpr const char* script = R"(
(function(){
  var table=document.getElementById('results');
  var groups=Array.prototype.slice.call(table.querySelectorAll('tbody.rec'));
  function applyFilter(){
    var st=document.getElementById('f-status').value,
        sc=document.getElementById('f-scene').value,
        co=document.getElementById('f-component').value, shown=0;
    groups.forEach(function(g){
      var ok=(!st||g.dataset.status===st)&&(!sc||g.dataset.scene===sc)&&(!co||g.dataset.component===co);
      g.style.display=ok?'':'none'; if(ok) shown++;
    });
    document.getElementById('shown').textContent='Showing '+shown+' of '+groups.length+' rows';
  }
  ['f-status','f-scene','f-component'].forEach(function(id){
    document.getElementById(id).addEventListener('change',applyFilter);
  });
  var ths=table.querySelectorAll('th[data-key]');
  Array.prototype.forEach.call(ths,function(th){
    th.addEventListener('click',function(){
      var k=th.dataset.key, num=th.dataset.type==='num';
      var asc=!th.classList.contains('sorted-asc');
      Array.prototype.forEach.call(ths,function(o){o.classList.remove('sorted-asc','sorted-desc');});
      th.classList.add(asc?'sorted-asc':'sorted-desc');
      groups.sort(function(a,b){
        var x=a.dataset[k], y=b.dataset[k];
        if(num){x=parseFloat(x);y=parseFloat(y);} 
        var c=x<y?-1:x>y?1:0; return asc?c:-c;
      });
      groups.forEach(function(g){table.appendChild(g);});
    });
  });
  applyFilter();
})();
)";

struct Column {
  const char* key;    // dataset key (lower case, no dashes)
  const char* title;
  bool numeric;
};

const Column columns[] = {
    {"scene", "scene", false},       {"backends", "backends", false},
    {"component", "component", false}, {"status", "status", false},
    {"", "images (A | B | |A-B|)", false},
    {"mean", "mean", true},          {"rms", "rms", true},
    {"max", "max", true},            {"", "@ (x,y,ch): a vs b", false},
    {"psnr", "psnr (dB)", true},     {"warnpct", "%>warn", true},
    {"failpct", "%>fail", true},     {"ulp", "max ULP", true},
    {"decided", "decided by", false}};

std::string figure(const std::string& src, const std::string& caption) {
  return "<figure><img src=\"" + xml_escape(src) + "\" alt=\"" + xml_escape(caption) +
         "\"><figcaption>" + caption + "</figcaption></figure>";
}

std::string classes_table(const ComponentResult& c) {
  std::ostringstream t;
  t << "<table class=\"classes\"><tr><th>class</th><th>pixels</th><th>mean</th><th>rms</th>"
       "<th>max @ (x,y,ch)</th><th>psnr</th><th>%&gt;warn</th><th>%&gt;fail</th><th>ULP max"
       " / histogram 0,1,2,more</th></tr>";
  std::vector<const ClassMetrics*> rows = {&c.judged};
  for (const ClassMetrics& m : c.classes) rows.push_back(&m);
  for (const ClassMetrics* m : rows) {
    t << "<tr><td class=\"t\">" << xml_escape(m->name) << "</td><td>" << m->pixels << "</td><td>"
      << g(m->mean) << "</td><td>" << g(m->rms) << "</td><td>";
    if (m->max.error >= 0)
      t << g(m->max.error) << " @ (" << m->max.x << "," << m->max.y << ","
        << xml_escape(m->max.channel) << ") " << g(m->max.a) << " vs " << g(m->max.b);
    else
      t << "-";
    t << "</td><td>" << g(m->psnr) << "</td><td>" << g(m->warn_percent) << "</td><td>"
      << g(m->fail_percent) << "</td><td>";
    if (m->ulp.present)
      t << m->ulp.max << " / " << m->ulp.histogram[0] << "," << m->ulp.histogram[1] << ","
        << m->ulp.histogram[2] << "," << m->ulp.histogram[3];
    else
      t << "-";
    t << "</td></tr>";
  }
  t << "</table>";
  return t.str();
}

std::string row_group(const ComparisonRecord& r, const ComponentResult& c, const fs::path& dir) {
  const ClassMetrics& m = c.judged;
  const std::string status = verdict_name(c.verdict);
  const std::string backends = r.backend_a + " vs " + r.backend_b;
  const double ulp = m.ulp.present ? static_cast<double>(m.ulp.max) : -1.0;
  std::ostringstream s;
  s << "<tbody class=\"rec\" data-status=\"" << status << "\" data-scene=\"" << xml_escape(r.scene)
    << "\" data-backends=\"" << xml_escape(backends) << "\" data-component=\""
    << component_name(c.component) << "\" data-mean=\"" << key(m.mean) << "\" data-rms=\""
    << key(m.rms) << "\" data-max=\"" << key(m.max.error) << "\" data-psnr=\"" << key(m.psnr)
    << "\" data-warnpct=\"" << key(m.warn_percent) << "\" data-failpct=\"" << key(m.fail_percent)
    << "\" data-ulp=\"" << key(ulp) << "\" data-decided=\"" << xml_escape(c.decided_by) << "\">\n";
  s << "<tr class=\"main " << status << "\"><td class=\"t\">" << xml_escape(r.scene)
    << "</td><td class=\"t\">" << xml_escape(backends) << "</td><td class=\"t\">"
    << component_name(c.component) << "</td><td class=\"t status\">" << status
    << "</td><td class=\"imgs\">";
  for (const ComponentImages& img : r.images)
    if (img.component == c.component)
      s << figure(relative_to(img.a_png, dir), xml_escape(r.backend_a))
        << figure(relative_to(img.b_png, dir), xml_escape(r.backend_b))
        << figure(relative_to(img.diff_png, dir), "inferno 0 &rarr; " + g(img.diff_scale));
  // The named mistake's render beside B, and what it leaves.
  for (const ComponentImages& img : r.diagnosis_images)
    if (img.component == c.component)
      s << "<br>" << figure(relative_to(img.a_png, dir), "reference with " + xml_escape(r.diagnosis_named))
        << figure(relative_to(img.b_png, dir), xml_escape(r.backend_b))
        << figure(relative_to(img.diff_png, dir), "inferno 0 &rarr; " + g(img.diff_scale));
  s << "</td><td>" << g(m.mean) << "</td><td>" << g(m.rms) << "</td><td>"
    << (m.max.error >= 0 ? g(m.max.error) : "-") << "</td><td class=\"t\">";
  if (m.max.error >= 0)
    s << "(" << m.max.x << "," << m.max.y << "," << xml_escape(m.max.channel) << "): "
      << g(m.max.a) << " vs " << g(m.max.b);
  s << "</td><td>" << g(m.psnr) << "</td><td>" << g(m.warn_percent) << "</td><td>"
    << g(m.fail_percent) << "</td><td>" << (m.ulp.present ? std::to_string(m.ulp.max) : "-")
    << "</td><td class=\"t\">" << xml_escape(c.decided_by) << "</td></tr>\n";
  s << "<tr class=\"detail\"><td colspan=\"" << std::size(columns) << "\">"
    << (r.diagnosis.empty() || c.verdict != Verdict::fail
            ? ""
            : "<b>" + xml_escape(r.diagnosis) + "</b>" + ranked_html(r.diagnosis_json) + "<br>")
    << xml_escape(c.reason) << "; edge policy "
    << edge_policy_name(r.result.tolerances[c.component].edge) << ", " << c.edge_unjudged
    << " edge pixels unjudged, " << c.position_tolerance_passes
    << " forgiven by position tolerance";
  if (c.component == Component::coverage)
    s << "; " << r.result.geometry.disagreements << " coverage disagreements";
  for (const std::string& note : r.result.notes) s << "; " << xml_escape(note);
  if (c.component == Component::combined && r.result.attribution.present)
    s << "; " << xml_escape(r.result.attribution.line());
  s << classes_table(c) << "<div>files: <code>" << xml_escape(r.path_a) << "</code> vs <code>"
    << xml_escape(r.path_b) << "</code>; reproduce: <code>" << xml_escape(r.command)
    << "</code></div></td></tr>\n</tbody>\n";
  return s.str();
}

std::string options(const std::set<std::string>& values) {
  std::string out = "<option value=\"\">all</option>";
  for (const std::string& v : values)
    out += "<option value=\"" + xml_escape(v) + "\">" + xml_escape(v) + "</option>";
  return out;
}

}  // namespace

std::string report_html(const std::vector<ComparisonRecord>& records, const std::string& html_path,
                        const std::string& command) {
  std::error_code ec;
  const fs::path dir = fs::absolute(html_path, ec).lexically_normal().parent_path();
  std::set<std::string> scenes, components;
  long fails = 0, warns = 0, total = 0;
  for (const ComparisonRecord& r : records) {
    scenes.insert(r.scene);
    for (const ComponentResult& c : r.result.components) {
      components.insert(component_name(c.component));
      ++total;
      fails += c.verdict == Verdict::fail ? 1 : 0;
      warns += c.verdict == Verdict::warn ? 1 : 0;
    }
  }
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>adsx compare report</title><style>" << style << "</style></head><body>\n"
    << "<h1>adsx compare report</h1>\n<p>" << records.size() << " comparison"
    << (records.size() == 1 ? "" : "s") << ", " << total << " rows: " << fails << " fail, "
    << warns << " warn, " << (total - fails - warns) << " pass.</p>\n"
    << "<p>Command: <code>" << xml_escape(command) << "</code></p>\n"
    << "<p>Numbers are over the judged pixels (details row: every pixel class). Heat maps: per "
       "pixel the largest |A&minus;B| over the component's channels, colour map inferno from "
       "black (0) to pale yellow (the scale under each map: the component's largest error). "
       "Thumbnails: linear values, sRGB-encoded, clamped; transparent where A = 0.</p>\n"
    << "<div class=\"controls\">Status <select id=\"f-status\">"
    << options({"pass", "warn", "fail"}) << "</select> Scene <select id=\"f-scene\">"
    << options(scenes) << "</select> Component <select id=\"f-component\">" << options(components)
    << "</select> <span id=\"shown\"></span></div>\n<table id=\"results\"><thead><tr>";
  for (const Column& col : columns) {
    if (*col.key)
      h << "<th data-key=\"" << col.key << "\" data-type=\"" << (col.numeric ? "num" : "text")
        << "\">" << col.title << "</th>";
    else
      h << "<th>" << col.title << "</th>";
  }
  h << "</tr></thead>\n";
  // Failures first, then warnings, then passes (input order within each), as Blender does.
  for (Verdict v : {Verdict::fail, Verdict::warn, Verdict::pass})
    for (const ComparisonRecord& r : records)
      for (const ComponentResult& c : r.result.components)
        if (c.verdict == v) h << row_group(r, c, dir);
  h << "</table>\n<script>" << script << "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace adsx
