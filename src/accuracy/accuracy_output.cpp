// Outputs of the accuracy study: CSV, JSON (written by hand: nlohmann stays in the
// modules docs/architecture.md allows it in), gnuplot scripts and the markdown tables.

#include "accuracy/accuracy.h"
#include "accuracy/pareto.h"
#include "core/error.h"
#include "exporters/common/process.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace adsx {

namespace {

// Seventeen significant digits: every double reads back exactly.
std::string number(double value) {
  if (!std::isfinite(value)) return "nan";
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// Nine digits are plenty on a plot and keep the script readable.
std::string plot_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string json_number(double value) { return std::isfinite(value) ? number(value) : "null"; }

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", u);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// CSV fields here never need quoting except for a comma or quote a scene name might
// bring; those are replaced so that gnuplot's plain comma split stays right.
std::string csv_field(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '"', '\'');
  return s;
}

const double* combined_all_rms(const AccuracyPoint& p) {
  const ErrorRow* row = p.find("combined", "all");
  return row != nullptr ? &row->rms : nullptr;
}

std::string milliseconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, seconds < 0.01 ? "%.3f" : seconds < 1.0 ? "%.1f" : "%.0f",
                seconds * 1000.0);
  return text;
}

std::string ratio(double value, double of) {
  if (!(of > 0.0) || !std::isfinite(value)) return "–";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value / of);
  return text;
}

std::string error_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, value == 0.0 ? "0" : "%.3g", value);
  return text;
}

}  // namespace

std::vector<std::string> report_knobs(const AccuracyReport& report) {
  std::vector<std::string> knobs;
  for (const AccuracyPoint& p : report.points)
    if (std::find(knobs.begin(), knobs.end(), p.knob) == knobs.end()) knobs.push_back(p.knob);
  return knobs;
}

std::vector<bool> knob_pareto_front(const AccuracyReport& report, const std::string& knob) {
  std::vector<TimeErrorPoint> points;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < report.points.size(); ++i) {
    const AccuracyPoint& p = report.points[i];
    if (p.knob != knob) continue;
    // A point without a combined row (a per-term peer point) is ranked on its own term.
    const double* rms = combined_all_rms(p);
    const double error = rms != nullptr ? *rms : (p.errors.empty() ? NAN : p.errors[0].rms);
    points.push_back({p.time.median_s, error});
    index.push_back(i);
  }
  const std::vector<bool> front = pareto_front(points);
  std::vector<bool> flags(report.points.size(), false);
  for (std::size_t k = 0; k < index.size(); ++k) flags[index[k]] = front[k];
  return flags;
}

std::string accuracy_csv(const AccuracyReport& report) {
  std::vector<bool> front(report.points.size(), false);
  for (const std::string& knob : report_knobs(report)) {
    const std::vector<bool> f = knob_pareto_front(report, knob);
    for (std::size_t i = 0; i < f.size(); ++i) front[i] = front[i] || f[i];
  }
  std::ostringstream out;
  out << "knob,setting,spp,reference,median_s,min_s,max_s,runs,component,class,pixels,rms,max,"
         "pareto,startup_s,render_s\n";
  for (std::size_t i = 0; i < report.points.size(); ++i) {
    const AccuracyPoint& p = report.points[i];
    for (const ErrorRow& e : p.errors)
      out << csv_field(p.knob) << ',' << csv_field(p.setting) << ',' << p.samples_per_pixel << ','
          << csv_field(p.reference) << ',' << number(p.time.median_s) << ','
          << number(p.time.min_s) << ',' << number(p.time.max_s) << ',' << p.time.runs << ','
          << e.component << ',' << e.pixel_class << ',' << e.pixels << ',' << number(e.rms)
          << ',' << number(e.max) << ',' << (front[i] ? 1 : 0) << ','
          << (std::isnan(p.render_s) ? "" : number(p.startup_s())) << ','
          << (std::isnan(p.render_s) ? "" : number(p.render_s)) << '\n';
  }
  return out.str();
}

std::string accuracy_json(const AccuracyReport& report) {
  std::ostringstream out;
  const TimingStats& g = report.ground_truth_time;
  out << "{\n  \"scene\": " << json_string(report.scene_name) << ",\n  \"width\": " << report.width
      << ",\n  \"height\": " << report.height << ",\n  \"threads\": " << report.threads
      << ",\n  \"repeats\": " << report.repeats
      << ",\n  \"ground_truth_spp\": " << report.ground_truth_spp
      << ",\n  \"knob_spp\": " << report.knob_spp
      << ",\n  \"ground_truth_seconds\": " << json_number(g.median_s) << ",\n  \"points\": [";
  for (std::size_t i = 0; i < report.points.size(); ++i) {
    const AccuracyPoint& p = report.points[i];
    out << (i == 0 ? "\n" : ",\n") << "    {\"knob\": " << json_string(p.knob)
        << ", \"setting\": " << json_string(p.setting) << ", \"spp\": " << p.samples_per_pixel
        << ", \"reference\": " << json_string(p.reference)
        << ", \"default\": " << (p.default_setting ? "true" : "false")
        << ", \"median_s\": " << json_number(p.time.median_s)
        << ", \"min_s\": " << json_number(p.time.min_s)
        << ", \"max_s\": " << json_number(p.time.max_s) << ", \"runs\": " << p.time.runs
        << ", \"startup_s\": " << (std::isnan(p.render_s) ? "null" : json_number(p.startup_s()))
        << ", \"render_s\": " << (std::isnan(p.render_s) ? "null" : json_number(p.render_s))
        << ", \"note\": " << json_string(p.note) << ",\n     \"errors\": [";
    for (std::size_t k = 0; k < p.errors.size(); ++k) {
      const ErrorRow& e = p.errors[k];
      out << (k == 0 ? "" : ", ") << "{\"component\": " << json_string(e.component)
          << ", \"class\": " << json_string(e.pixel_class) << ", \"pixels\": " << e.pixels
          << ", \"rms\": " << json_number(e.rms) << ", \"max\": " << json_number(e.max) << "}";
    }
    out << "]}";
  }
  out << "\n  ],\n  \"notes\": [";
  for (std::size_t i = 0; i < report.notes.size(); ++i)
    out << (i == 0 ? "\n    " : ",\n    ") << json_string(report.notes[i]);
  out << "\n  ]\n}\n";
  return out.str();
}

namespace {

// Zero errors cannot sit on a log axis; they are drawn at this value and the axis says so.
constexpr double plotted_zero = 1e-8;

double plotted(double error) { return error > 0.0 ? error : plotted_zero; }

struct PlotRange {
  double x_min = 1e300, x_max = 0.0, y_min = 1e300, y_max = 0.0;  // x in ms
};

// Explicit ranges: gnuplot's autoscale on log axes with NaN-filtered rows is unreliable,
// and the labels need room on the right.
PlotRange plot_range(const AccuracyReport& report, const std::string& knob) {
  PlotRange r;
  for (const AccuracyPoint& p : report.points) {
    if (p.knob != knob) continue;
    r.x_min = std::min(r.x_min, p.time.min_s * 1000.0);
    r.x_max = std::max(r.x_max, p.time.max_s * 1000.0);
    const std::string plotted_component =
        p.find("combined", "all") != nullptr || p.errors.empty() ? "combined"
                                                                 : p.errors[0].component;
    for (const ErrorRow& e : p.errors) {
      if (e.component != plotted_component) continue;
      r.y_min = std::min(r.y_min, plotted(e.rms));
      r.y_max = std::max(r.y_max, plotted(e.rms));
    }
  }
  if (!(r.x_max > 0.0)) r = PlotRange{1.0, 10.0, 1e-3, 1.0};
  r.x_min = std::max(r.x_min, 1e-3) / 1.5;  // 1 µs: a zero time still has a place
  r.x_max *= 3.0;
  r.y_min /= 3.0;
  r.y_max *= 3.0;
  return r;
}

}  // namespace

namespace {

// True when every point of the knob is for the tables only.
bool knob_table_only(const AccuracyReport& report, const std::string& knob) {
  for (const AccuracyPoint& p : report.points)
    if (p.knob == knob && !p.table_only) return false;
  return true;
}

}  // namespace

std::string accuracy_gnuplot_script(const AccuracyReport& report, const std::string& knob,
                                    const std::string& csv_path, const std::string& png_path) {
  // Columns of accuracy_csv: 1 knob, 2 setting, 5 median_s, 6 min_s, 7 max_s,
  // 9 component, 10 class, 12 rms. A per-term peer point has only its own component.
  bool per_term = false;
  for (const AccuracyPoint& p : report.points)
    if (p.knob == knob && p.find("combined", "all") == nullptr) per_term = true;
  const std::string component = per_term ? "1" : "strcol(9) eq \"combined\"";
  const PlotRange range = plot_range(report, knob);
  std::ostringstream gp;
  gp << "# Generated by adsx bench accuracy: " << knob << " on " << report.scene_name << "\n"
     << "set terminal pngcairo size 900,600 font 'Sans,10'\n"
     << "set output '" << png_path << "'\n"
     << "set datafile separator ','\n"
     << "set logscale xy\n"
     << "set format y '%.0e'\n"
     << "set grid\n"
     << "set key outside bottom center horizontal\n"
     << "set xrange [" << plot_number(range.x_min) << ":" << plot_number(range.x_max) << "]\n"
     << "set yrange [" << plot_number(range.y_min) << ":" << plot_number(range.y_max) << "]\n"
     << "set title '" << report.scene_name << ": " << knob << " (" << report.width << "x"
     << report.height << ", error against the " << report.ground_truth_spp
     << "-spp ground truth)' noenhanced\n"
     << "set xlabel 'median wall time per render (ms); bars: min..max over the runs'\n"
     << "set ylabel 'RMS error, " << (per_term ? "that term" : "combined RGB")
     << " (0 drawn at " << plot_number(plotted_zero) << ")'\n"
     << "shown(v) = v > 0 ? v : " << plot_number(plotted_zero) << "\n"
     << "sel(c) = strcol(1) eq '" << knob << "' && " << component << " && strcol(10) eq c\n";
  // The front, sorted by time, as a data block: a line through CSV rows would follow
  // file order instead.
  std::vector<std::pair<double, double>> front_points;
  const std::vector<bool> front = knob_pareto_front(report, knob);
  for (std::size_t i = 0; i < report.points.size(); ++i) {
    if (!front[i]) continue;
    const AccuracyPoint& p = report.points[i];
    const double* rms = combined_all_rms(p);
    const double e = rms != nullptr ? *rms : p.errors[0].rms;
    front_points.emplace_back(p.time.median_s * 1000.0, plotted(e));
  }
  std::sort(front_points.begin(), front_points.end());
  gp << "$front << EOD\n";
  for (const auto& [x, y] : front_points) gp << plot_number(x) << "," << plot_number(y) << "\n";
  gp << "EOD\n"
     << "plot $front using 1:2 with steps lw 2 dt 2 lc rgb '#d62728' title 'Pareto front', \\\n"
     << "     '" << csv_path << "' skip 1 using (sel('all') ? $5*1000 : NaN):(shown($12)):"
     << "($6*1000):($7*1000) with xerrorbars pt 7 ps 1.3 lc rgb '#1f77b4' title 'all pixels', \\\n"
     << "     '' skip 1 using (sel('interior') ? $5*1000 : NaN):(shown($12)) with points pt 4 "
     << "ps 1.2 lc rgb '#2ca02c' title 'interior', \\\n"
     << "     '' skip 1 using (sel('edge') ? $5*1000 : NaN):(shown($12)) with points pt 6 "
     << "ps 1.2 lc rgb '#ff7f0e' title 'edge', \\\n"
     << "     '' skip 1 using (sel('all') ? $5*1000 : NaN):(shown($12)):2 with labels "
     << "offset char 1,0.8 left font 'Sans,9' noenhanced notitle, \\\n"
     << "     $front using 1:2 with points pt 6 ps 2.2 lw 2 lc rgb '#d62728' notitle\n";
  return gp.str();
}

std::string accuracy_markdown(const AccuracyReport& report, const std::string& plot_prefix) {
  std::ostringstream md;
  md << "### " << report.scene_name << "\n\n"
     << report.width << "×" << report.height << " pixels; ground truth: analytic tori, robust "
     << "solver, double, " << report.ground_truth_spp << " spp on the grid ("
     << milliseconds(report.ground_truth_time.median_s) << " ms). Knobs other than `samples` "
     << "render at " << report.knob_spp << " spp. Times: median of " << report.repeats
     << " renders (peers: fewer runs, see the notes), with min–max. RMS and max are of the "
     << "combined RGB unless a column says otherwise; ×default is the ratio to the row marked "
     << "default.\n\n";
  for (const std::string& knob : report_knobs(report)) {
    const std::vector<bool> front = knob_pareto_front(report, knob);
    const AccuracyPoint* def = nullptr;
    for (const AccuracyPoint& p : report.points)
      if (p.knob == knob && p.default_setting && def == nullptr) def = &p;
    md << "#### " << knob << "\n\n";
    if (!knob_table_only(report, knob)) md << "![" << knob << "](" << plot_prefix << knob << ".png)\n\n";
    md << "| setting | spp | reference | median ms (min–max) | start-up / render ms | time ×default | "
          "RMS all | ×default | RMS interior | RMS edge | max all | coverage RMS | Pareto |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < report.points.size(); ++i) {
      const AccuracyPoint& p = report.points[i];
      if (p.knob != knob) continue;
      const ErrorRow* all = p.find("combined", "all");
      if (all == nullptr && !p.errors.empty()) all = &p.errors[0];  // per-term point
      const std::string comp = all != nullptr ? all->component : "combined";
      const ErrorRow* interior = p.find(comp, "interior");
      const ErrorRow* edge = p.find(comp, "edge");
      const ErrorRow* coverage = p.find("coverage", "all");
      const double* def_rms = def != nullptr ? combined_all_rms(*def) : nullptr;
      md << "| " << p.setting << (p.default_setting ? " (default)" : "") << " | "
         << p.samples_per_pixel << " | " << p.reference << " | "
         << milliseconds(p.time.median_s) << " (" << milliseconds(p.time.min_s) << "–"
         << milliseconds(p.time.max_s) << ") | "
         << (std::isnan(p.render_s) ? "–"
                                    : milliseconds(p.startup_s()) + " / " + milliseconds(p.render_s))
         << " | " << (def != nullptr ? ratio(p.time.median_s, def->time.median_s) : "–") << " | "
         << (all ? error_text(all->rms) : "–") << " | "
         << (all && def_rms ? ratio(all->rms, *def_rms) : "–") << " | "
         << (interior ? error_text(interior->rms) : "–") << " | "
         << (edge ? error_text(edge->rms) : "–") << " | " << (all ? error_text(all->max) : "–")
         << " | " << (coverage ? error_text(coverage->rms) : "–") << " | "
         << (front[i] ? "yes" : "") << " |\n";
    }
    if (def != nullptr) {
      const std::size_t d = static_cast<std::size_t>(def - report.points.data());
      md << "\nDefault `" << def->setting << "`: "
         << (front[d] ? "on the Pareto front." : "not on the Pareto front (dominated).");
      const double* def_rms = combined_all_rms(*def);
      for (std::size_t i = 0; i < report.points.size() && def_rms != nullptr; ++i) {
        const AccuracyPoint& p = report.points[i];
        if (p.knob != knob || !front[i] || &p == def || combined_all_rms(p) == nullptr) continue;
        md << " `" << p.setting << "` is on the front at " << ratio(p.time.median_s,
                                                                   def->time.median_s)
           << "× the time for " << ratio(*combined_all_rms(p), *def_rms) << "× the RMS.";
      }
    }
    md << "\n\n";
  }
  if (!report.notes.empty()) {
    md << "Notes:\n\n";
    for (const std::string& note : report.notes) md << "- " << note << "\n";
    md << "\n";
  }
  return md.str();
}

namespace {
void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError("bench accuracy: cannot write " + path);
}
}  // namespace

std::vector<std::string> write_accuracy_outputs(const AccuracyReport& report,
                                                const std::string& directory,
                                                const std::string& plot_prefix) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw InputError("bench accuracy: cannot create " + directory + ": " + ec.message());
  const std::string dir = fs::absolute(directory).lexically_normal().string();
  const std::string csv = dir + "/results.csv";
  write_text(csv, accuracy_csv(report));
  write_text(dir + "/results.json", accuracy_json(report));
  write_text(dir + "/report.md", accuracy_markdown(report, plot_prefix));
  std::vector<std::string> pngs;
  const std::string gnuplot = find_executable("gnuplot");
  for (const std::string& knob : report_knobs(report)) {
    if (knob_table_only(report, knob)) continue;
    const std::string gp = dir + "/" + knob + ".gp", png = dir + "/" + knob + ".png";
    write_text(gp, accuracy_gnuplot_script(report, knob, csv, png));
    if (gnuplot.empty()) continue;
    ProcessOptions process;
    process.log_path = dir + "/" + knob + ".gnuplot.log";
    process.timeout_seconds = 60.0;  // a plot of tens of points takes well under a second
    if (run_process({gnuplot, gp}, process).succeeded() && fs::exists(png)) pngs.push_back(png);
  }
  return pngs;
}

}  // namespace adsx
