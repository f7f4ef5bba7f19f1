// check_html: the Markdown report as a web page, with the charts a page can show beside its tables.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "smplsynth/io/report_html.hpp"
#include "smplsynth/transfer/check_report.hpp"

namespace smplsynth::transfer {
namespace {

// The chart area of every SVG: its size and the margins the axes' labels take, pixels.
constexpr int kWidth = 640, kHeight = 260, kLeft = 56, kRight = 36, kTop = 16, kBottom = 40;
constexpr int kHistogramBins = 20;

std::string number(const char* format, double value) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string svg_open(const std::string& label) {
  return "<svg class=\"chart\" width=\"" +
         std::to_string(kWidth) + "\" height=\"" + std::to_string(kHeight) +
         "\" role=\"img\" aria-label=\"" + io::html_escaped(label) + "\">\n";
}

std::string text_at(double x, double y, const std::string& text, const char* anchor = "middle") {
  return "<text x=\"" + number("%.1f", x) + "\" y=\"" + number("%.1f", y) + "\" text-anchor=\"" +
         anchor + "\">" + io::html_escaped(text) + "</text>\n";
}

std::string axes(const std::string& x_label, const std::string& y_label) {
  const int bottom = kHeight - kBottom;
  return "<path class=\"axis\" d=\"M" + std::to_string(kLeft) + " " + std::to_string(kTop) + " V" +
         std::to_string(bottom) + " H" + std::to_string(kWidth - kRight) + "\"/>\n" +
         text_at((kLeft + kWidth - kRight) / 2.0, kHeight - 6, x_label) +
         "<text transform=\"translate(14 " + std::to_string((kTop + bottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + io::html_escaped(y_label) + "</text>\n";
}

// Per-triplet PMD ×10⁴ in kHistogramBins bins from 0 to the largest value; each bar carries its
// count (data-count) and range (title).
std::string histogram_svg(const std::string& split, const std::vector<double>& pmd) {
  const double top = std::max(*std::max_element(pmd.begin(), pmd.end()) * 1e4, 1e-9);
  std::vector<int> counts(kHistogramBins, 0);
  for (const double value : pmd)
    ++counts[std::min(kHistogramBins - 1, int(value * 1e4 / top * kHistogramBins))];
  const int most = *std::max_element(counts.begin(), counts.end());
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const double bar_w = plot_w / kHistogramBins;
  std::string svg = svg_open("histogram of per-triplet PMD, " + split);
  for (int b = 0; b < kHistogramBins; ++b) {
    const double h = plot_h * counts[b] / most;
    svg += "<rect class=\"bar\" data-count=\"" + std::to_string(counts[b]) + "\" x=\"" +
           number("%.1f", kLeft + b * bar_w + 1) + "\" y=\"" +
           number("%.1f", kTop + plot_h - h) + "\" width=\"" + number("%.1f", bar_w - 2) +
           "\" height=\"" + number("%.1f", h) + "\"><title>" +
           number("%.2f", top * b / kHistogramBins) + "–" +
           number("%.2f", top * (b + 1) / kHistogramBins) + ": " + std::to_string(counts[b]) +
           " triplets</title></rect>\n";
  }
  for (int tick = 0; tick <= 4; ++tick) {
    svg += text_at(kLeft + plot_w * tick / 4, kHeight - kBottom + 16, number("%.2f", top * tick / 4));
    svg += text_at(kLeft - 6, kTop + plot_h * (1 - tick / 4.0) + 4,
                   std::to_string(int(std::lround(most * tick / 4.0))), "end");
  }
  return svg + axes("PMD ×10⁴ (m²) per triplet", "triplets") + "</svg>\n";
}

// PMD ×10⁴ against steps, log scale, one line per split.
std::string curve_svg(const LearningCurve& curve) {
  double low = INFINITY, high = 0;
  for (const std::vector<double>& values : curve.pmd)
    for (const double v : values) {
      low = std::min(low, v * 1e4);
      high = std::max(high, v * 1e4);
    }
  const double log_low = std::floor(std::log10(low)), log_high = std::ceil(std::log10(high));
  const double span = std::max(log_high - log_low, 1.0);
  const double last = double(std::max<std::int64_t>(curve.steps.back(), 1));
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const auto x_of = [&](std::int64_t step) { return kLeft + plot_w * double(step) / last; };
  const auto y_of = [&](double v) {
    return kTop + plot_h * (1 - (std::log10(v * 1e4) - log_low) / span);
  };
  std::string svg = svg_open("learning curve: " + curve.file);
  for (std::size_t s = 0; s < curve.splits.size(); ++s) {
    svg += "<polyline class=\"line" + std::to_string(s % 4) + "\" points=\"";
    for (std::size_t n = 0; n < curve.steps.size(); ++n)
      svg += number("%.1f", x_of(curve.steps[n])) + "," + number("%.1f", y_of(curve.pmd[s][n])) + " ";
    svg += "\"><title>" + io::html_escaped(curve.splits[s]) + "</title></polyline>\n";
    svg += "<text class=\"line" + std::to_string(s % 4) + "\" x=\"" + number("%.1f", kLeft + 8) +
           "\" y=\"" + std::to_string(kTop + 14 + 16 * int(s)) + "\">" +
           io::html_escaped(curve.splits[s]) + ": " + number("%.2f", curve.pmd[s].back() * 1e4) +
           " at step " + std::to_string(curve.steps.back()) + "</text>\n";
  }
  for (double e = log_low; e <= log_high; ++e)
    svg += text_at(kLeft - 6, y_of(std::pow(10.0, e) * 1e-4) + 4, number("%g", std::pow(10.0, e)), "end");
  for (int tick = 0; tick <= 4; ++tick)
    svg += text_at(kLeft + plot_w * tick / 4, kHeight - kBottom + 16,
                   std::to_string(std::int64_t(last * tick / 4)));
  return svg + axes("training step", "PMD ×10⁴ (m², log)") + "</svg>\n";
}

// The viewer's entries as the JSON viewer.js reads (lengths in mm), inside a script element: every
// '<' is written as its JSON escape, so that no text of a file name or label can end the element.
std::string viewer_data(const ReportViewer& viewer) {
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const ViewerEntry& entry : viewer.entries) {
    nlohmann::ordered_json panels = nlohmann::ordered_json::array();
    for (const ViewerPanel& panel : entry.panels)
      panels.push_back({{"title", panel.title},
                        {"mesh", panel.mesh},
                        {"colour", panel.colour},
                        {"overlay", panel.overlay}});
    nlohmann::ordered_json legend = nullptr;
    if (!entry.legend.empty())
      legend = {{"title", entry.legend},
                {"low_mm", entry.legend_low * 1e3},
                {"high_mm", entry.legend_high * 1e3}};
    entries.push_back({{"label", entry.label},
                       {"script", entry.script},
                       {"files", entry.files},
                       {"panels", panels},
                       {"legend", legend}});
  }
  std::string json;
  for (const char c : nlohmann::ordered_json{{"entries", entries}}.dump())
    json += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return json;
}

// The 3D viewer: its controls, one canvas for all views (viewer.js draws each view in its own
// part of it, with one camera), its data and its scripts, all beside the page in viewer/.
//   method  the checked method's label (Markdown), whose predictions the triplets show
std::string viewer_html(const ReportViewer& viewer, const std::string& method) {
  std::string html = "<h2 id=\"viewer\">3D viewer</h2>\n";
  if (!viewer.missing.empty())
    return html.append("<p>").append(io::html_escaped(viewer.missing)).append("</p>\n");
  html.append("<p>Drag to turn, scroll to zoom, right-drag to move: every view shares one camera. "
              "Each mesh is centred on its bounding box, as PMD centres it; the prediction, of ")
      .append(io::inline_report_html(method))
      .append(", is coloured by each vertex's distance to the ground truth.</p>\n");
  html +=
      "<div id=\"viewer-controls\"><label>Show <select id=\"viewer-entry\"></select></label>\n"
      "<label><input type=\"checkbox\" id=\"viewer-wireframe\"> wireframe</label>\n"
      "<label><input type=\"checkbox\" id=\"viewer-overlay\"> ground truth over the "
      "prediction</label></div>\n"
      "<div id=\"viewer-titles\"></div>\n<canvas id=\"viewer-canvas\"></canvas>\n"
      "<div id=\"viewer-legend\"></div>\n<p id=\"viewer-files\"></p>\n"
      "<script type=\"application/json\" id=\"viewer-data\">" + viewer_data(viewer) +
      "</script>\n";
  // The first entry's meshes load beside three.js rather than after it (viewer.js takes them
  // whichever runs first); the scripts are deferred, so that the rest of the page shows first.
  if (!viewer.entries.empty())
    html.append("<script async src=\"")
        .append(io::html_escaped(viewer.entries.front().script))
        .append("\"></script>\n");
  for (const char* script : {"three.min.js", "GLTFLoader.js", "OrbitControls.js", "viewer.js"})
    html.append("<script defer src=\"viewer/").append(script).append("\"></script>\n");
  return html;
}

constexpr const char* kStyle = R"(<style>
body { font: 15px/1.45 system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1em; }
th, td { border: 1px solid #ccc; padding: 3px 8px; }
th { background: #f2f2f2; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
code { background: #f4f4f4; padding: 0 3px; }
img { max-width: 100%; border: 1px solid #ddd; }
svg.chart { font: 12px sans-serif; margin: 0.5em 0; }
svg .axis { stroke: #444; fill: none; }
svg .bar { fill: #4a78b5; }
svg polyline { fill: none; stroke-width: 2; }
svg polyline.line0 { stroke: #1f77b4; } svg text.line0 { fill: #1f77b4; }
svg polyline.line1 { stroke: #ff7f0e; } svg text.line1 { fill: #ff7f0e; }
svg polyline.line2 { stroke: #2ca02c; } svg text.line2 { fill: #2ca02c; }
svg polyline.line3 { stroke: #d62728; } svg text.line3 { fill: #d62728; }
#viewer-controls label { margin-right: 1.2em; }
#viewer-titles { display: flex; margin-top: 0.6em; }
#viewer-titles div { flex: 1; text-align: center; font-weight: 600; }
#viewer-canvas { display: block; width: 100%; height: 440px; border: 1px solid #ddd; }
#viewer-legend { margin: 0.4em 0; font-size: 13px; }
#viewer-legend .bar { display: inline-block; vertical-align: middle; width: 260px; height: 12px;
  margin: 0 0.5em; border: 1px solid #999; background: linear-gradient(to right, #fff, #f00); }
</style>
)";

}  // namespace

std::string check_html(const CheckReport& report, const std::optional<LearningCurve>& curve) {
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>smplsynth check: " + io::html_escaped(report.dataset) + "</title>\n" + kStyle +
      "</head>\n<body>\n" + io::report_html(check_markdown(report));
  page += "<h2 id=\"histograms\">Per-triplet PMD of " +
          io::inline_report_html(subject_of(report.methods).label) + "</h2>\n";
  for (const SplitCheck& split : report.splits) {
    page += "<h3>" + io::html_escaped(split.split) + "</h3>\n";
    page += histogram_svg(split.split, split.method(subject_of(report.methods).key).pmd.per_triplet);
  }
  if (report.viewer) page += viewer_html(*report.viewer, subject_of(report.methods).label);
  if (curve) {
    page += "<h2 id=\"learning-curve\">Learning curve</h2>\n<p>PMD ×10⁴ at full resolution as the "
            "training run evaluated it, from <code>" + io::html_escaped(curve->file) + "</code>.</p>\n";
    page += curve_svg(*curve);
  }
  return page + "</body>\n</html>\n";
}

}  // namespace smplsynth::transfer
