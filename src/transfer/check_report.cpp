#include "smplsynth/transfer/check_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace smplsynth::transfer {
namespace {

using nlohmann::ordered_json;

// PMD in m² as the papers print it: ×10⁴, two decimals.
std::string scaled(double pmd) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", pmd * 1e4);
  return text;
}

std::string network_label(const CheckedNetwork& network) {
  return "NPT " + network.variant + " (`" + network.weights + "`)";
}

// The Table 4 layout: one row per method, one column per split.
void comparison_table(std::ostream& out, const CheckReport& report) {
  out << "| method |";
  for (const SplitCheck& split : report.splits)
    out << " " << split.split << " |";
  out << "\n|---|";
  for (std::size_t s = 0; s < report.splits.size(); ++s)
    out << "---:|";
  const auto row = [&](const std::string& label, auto&& summary_of) {
    out << "\n| " << label << " |";
    for (const SplitCheck& split : report.splits)
      out << " " << scaled(summary_of(split).mean) << " |";
  };
  row("identity mesh unchanged", [](const SplitCheck& s) { return s.identity_unchanged; });
  if (!report.baselines.empty())
    row(network_label(report.baselines.front()), [](const SplitCheck& s) { return *s.baseline; });
  row("**" + network_label(report.network) + "**", [](const SplitCheck& s) { return s.network; });
  out << "\n";
}

void distribution_table(std::ostream& out, const CheckReport& report) {
  out << "| split | triplets | mean | median | 95th percentile | max "
         "|\n|---|---:|---:|---:|---:|---:|\n";
  for (const SplitCheck& split : report.splits)
    out << "| " << split.split << " | " << split.triplets << " | " << scaled(split.network.mean)
        << " | " << scaled(split.network.median) << " | " << scaled(split.network.p95) << " | "
        << scaled(split.network.max) << " |\n";
}

void ranked_table(std::ostream& out, const CheckReport& report) {
  out << "| split | rank | sample | identity (id, pose) | pose mesh (id, pose) | PMD ×10⁴ |\n"
         "|---|---:|---:|---|---|---:|\n";
  for (const SplitCheck& split : report.splits)
    for (std::size_t r = 0; r < split.network.worst.size(); ++r) {
      const ScoredTriplet& t = split.network.worst[r];
      out << "| " << split.split << " | " << r + 1 << " | " << t.sample << " | (" << t.triplet[0]
          << ", " << t.triplet[1] << ") | (" << t.triplet[2] << ", " << t.triplet[3] << ") | "
          << scaled(t.pmd) << " |\n";
    }
}

void order_table(std::ostream& out, const CheckReport& report) {
  out << "| split | invariance, mean | max | wrong-correspondence scale | ratio | vs target in "
         "identity order | in pose order | answers in identity order | invariant |\n"
         "|---|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (const SplitCheck& split : report.splits) {
    const OrderCheck& o = split.order;
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.4f", o.invariance_ratio);
    out << "| " << split.split << " | " << scaled(o.invariance_mean) << " | "
        << scaled(o.invariance_max) << " | " << scaled(o.correspondence_scale) << " | " << ratio
        << " | " << scaled(o.identity_order_pmd) << " | " << scaled(o.pose_order_pmd) << " | "
        << (o.follows_identity_order ? "yes" : "**no**") << " | " << (o.passed ? "yes" : "**NO**")
        << " |\n";
  }
}

void noise_table(std::ostream& out, const CheckReport& report) {
  if (report.splits.empty()) return;
  out << "| split |";
  for (const NoiseCheck& level : report.splits.front().noise)
    out << " σ = " << level.sigma * 100 << " cm |";
  out << "\n|---|";
  for (std::size_t l = 0; l < report.splits.front().noise.size(); ++l)
    out << "---:|";
  out << "\n";
  for (const SplitCheck& split : report.splits) {
    out << "| " << split.split << " |";
    for (const NoiseCheck& level : split.noise)
      out << " " << scaled(level.pmd_mean) << " |";
    out << "\n";
  }
}

ordered_json summary_json(const PmdSummary& summary) {
  const auto ranked = [](const std::vector<ScoredTriplet>& list) {
    ordered_json out = ordered_json::array();
    for (const ScoredTriplet& t : list)
      out.push_back({{"sample", t.sample}, {"triplet", t.triplet}, {"pmd", t.pmd}});
    return out;
  };
  return {{"mean", summary.mean}, {"median", summary.median},       {"p95", summary.p95},
          {"max", summary.max},   {"worst", ranked(summary.worst)}, {"best", ranked(summary.best)}};
}

ordered_json network_json(const CheckedNetwork& network) {
  return {{"weights", network.weights},
          {"weights_sha256", network.weights_sha256},
          {"variant", network.variant},
          {"widths", network.widths}};
}

}  // namespace

std::string check_markdown(const CheckReport& report) {
  std::ostringstream out;
  out << "# smplsynth check\n\n"
      << "Network: " << network_label(report.network) << ", " << report.network.widths
      << ", SHA-256 " << report.network.weights_sha256.substr(0, 12) << "…\n"
      << "Dataset: `" << report.dataset << "`; ";
  for (std::size_t s = 0; s < report.splits.size(); ++s)
    out << (s ? ", " : "") << report.splits[s].split << " (" << report.splits[s].triplets
        << " triplets)";
  out << "\n\n## PMD ×10⁴ (m²), mean over the triplets — the seed's Table 4\n\n";
  comparison_table(out, report);
  out << "\n## " << network_label(report.network) << ": PMD ×10⁴ per triplet\n\n";
  distribution_table(out, report);
  out << "\nWorst pairs:\n\n";
  ranked_table(out, report);
  out << "\n## D.1 vertex-order invariance (PMD ×10⁴)\n\n"
      << "Identity shuffled by π, pose mesh by an independent σ. Invariance: PMD between the "
         "un-permuted output and the unshuffled output; the ratio divides it by the PMD a wrong "
         "vertex correspondence of the output would give, and must be ≤ "
      << kInvarianceRatioLimit
      << ". The shuffled output is also scored against the target in π's order and in σ's: a "
         "network that answers in the identity's vertex order scores lower on the first.\n\n";
  order_table(out, report);
  out << "\n## D.2 pose-mesh noise (PMD ×10⁴)\n\nGaussian noise of σ on every coordinate of "
         "the pose mesh.\n\n";
  noise_table(out, report);
  if (!report.contact_sheet.empty())
    out << "\n## Best and worst pairs\n\n![contact sheet](" << report.contact_sheet
        << ")\n\nColumns: identity, pose mesh, prediction (coloured by its error, white 0 → red "
           "≥ 5 cm), ground truth. Rows per split: the best pairs, then the worst.\n";
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f", report.seconds);
  out << "\nChecked in " << seconds << " s.\n";
  return out.str();
}

std::string check_json(const CheckReport& report) {
  ordered_json root;
  root["format"] = "smplsynth-check";
  root["format_version"] = 1;
  root["dataset"] = report.dataset;
  root["network"] = network_json(report.network);
  if (!report.baselines.empty()) root["baseline"] = network_json(report.baselines.front());
  root["pmd_unit"] = "m^2";
  ordered_json splits = ordered_json::object();
  for (const SplitCheck& split : report.splits) {
    ordered_json s;
    s["triplets"] = split.triplets;
    s["network"] = summary_json(split.network);
    s["identity_unchanged"] = summary_json(split.identity_unchanged);
    if (split.baseline) s["baseline"] = summary_json(*split.baseline);
    s["order"] = {{"invariance_mean", split.order.invariance_mean},
                  {"invariance_max", split.order.invariance_max},
                  {"correspondence_scale", split.order.correspondence_scale},
                  {"invariance_ratio", split.order.invariance_ratio},
                  {"identity_order_pmd", split.order.identity_order_pmd},
                  {"pose_order_pmd", split.order.pose_order_pmd},
                  {"follows_identity_order", split.order.follows_identity_order},
                  {"passed", split.order.passed}};
    ordered_json noise = ordered_json::array();
    for (const NoiseCheck& level : split.noise)
      noise.push_back({{"sigma", level.sigma}, {"pmd_mean", level.pmd_mean}});
    s["noise"] = noise;
    splits[split.split] = s;
  }
  root["splits"] = splits;
  if (!report.contact_sheet.empty()) root["contact_sheet"] = report.contact_sheet;
  root["seconds"] = report.seconds;
  return root.dump(2) + "\n";
}

}  // namespace smplsynth::transfer
