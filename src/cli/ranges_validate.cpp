// smplsynth ranges validate FILE... [--strict] [--model M] [--samples N] [--seed S] — check
// pose-range tables and print each one's per-joint bounds and findings.
#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "ranges_for_model.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/family.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/ranges/diff.hpp"
#include "smplsynth/ranges/plausibility.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::cli {
namespace {

struct RangesValidateOptions {
  std::vector<std::string> files;
  bool strict = false;
  std::string model;  // empty: the default body
  int samples = -1;   // −1: 1000 when --model is given, else no plausibility check
  std::uint64_t seed = 0;
};

std::string tie_label(const ranges::RangeTable& table, ranges::Component c) {
  for (const ranges::Tie& tie : table.ties)
    for (const ranges::Component m : tie.members)
      if (m == c) return " (" + tie.name + ")";
  return "";
}

// The per-joint table, bounds in degrees; tied components name their tie.
void print_table(std::ostream& out, const ranges::RangeTable& table) {
  out << "  " << table.name << ": " << ranges::to_string(table.representation) << ", file in "
      << ranges::to_string(table.units) << " (shown in degrees)\n";
  if (!table.description.empty()) out << "  " << table.description << "\n";
  out << "   #  joint           x                         y                         z\n";
  std::vector<std::string> unlisted;
  for (int j = 0; j < table.joint_count(); ++j) {
    const std::string& name = table.joints[j];
    out << "  " << std::setw(2) << j << "  " << std::left << std::setw(14) << name;
    for (int a = 0; a < 3; ++a) {
      const std::string cell =
          ranges::format_degrees(table.bounds[j][a]) + tie_label(table, {j, a});
      out << "  " << (a < 2 || !table.listed[j] ? std::setw(24) : std::setw(0)) << cell;
    }
    out << std::right;
    if (!table.listed[j]) {
      out << "not listed: fixed at 0";
      unlisted.push_back(name);
    }
    out << "\n";
  }
  if (!unlisted.empty()) {
    out << "  not listed (fixed at 0):";
    for (const std::string& name : unlisted)
      out << " " << name;
    out << "\n";
  }
  for (const ranges::Tie& tie : table.ties) {
    out << "  tie " << tie.name << ":";
    for (const ranges::Component c : tie.members)
      out << " " << table.component_name(c);
    out << "\n";
  }
  const ranges::BetaDistribution& b = table.betas;
  out << "  betas: " << b.count << ", ";
  if (b.kind == ranges::BetaDistribution::Kind::kUniform)
    out << "uniform [" << b.lo << ", " << b.hi << ")";
  else
    out << "normal mean " << b.mean << " std " << b.stddev;
  if (b.clamp) out << ", clamped to [" << b.clamp->lo << ", " << b.clamp->hi << "]";
  out << "\n";
}

// The joints a table is shown for without --model: the first family (SMPL, SMPL+H, SMPL-X, MANO,
// SMAL) whose tree has every joint the table lists, else the table's own joints.
std::vector<std::string> display_joints(const ranges::RangeTable& table) {
  for (const body::FamilyLayout& family : body::family_layouts()) {
    bool has_all = true;
    for (int j = 0; j < table.joint_count(); ++j)
      has_all = has_all && (!table.listed[j] ||
                            std::ranges::find(family.joint_names, table.joints[j]) !=
                                family.joint_names.end());
    if (has_all) return {family.joint_names.begin(), family.joint_names.end()};
  }
  return table.joints;
}

// The file's findings, and the table resolved for the model's joints (or the display joints): a
// joint the model lacks is a warning, a table that bounds none of the model's joints an error.
ranges::Validation validate_for_model(const std::string& file, const body::Model* model) {
  ranges::Validation v = ranges::validate_table_file(file);
  if (!v.table) return v;
  const std::vector<std::string> joints =
      model ? model->arrays().joint_names : display_joints(*v.table);
  const std::string skeleton = model ? model->source() : "its family's joints";
  try {
    ranges::ResolvedTable resolved = ranges::resolve_table(*v.table, joints, skeleton);
    if (!resolved.dropped.empty()) {
      std::string message = "bounds joints " + skeleton + " does not have:";
      for (const std::string& joint : resolved.dropped)
        message += " " + joint;
      v.findings.push_back({ranges::Finding::Severity::kWarning, file, message + " (left out)"});
    }
    v.table = std::move(resolved.table);
  } catch (const Error& e) {
    v.findings.push_back({ranges::Finding::Severity::kError, file, e.what()});
    v.table.reset();
  }
  return v;
}

void run_ranges_validate(const RangesValidateOptions& options, Output& output) {
  const int samples = options.samples >= 0 ? options.samples : options.model.empty() ? 0 : 1000;
  std::optional<body::Model> model;
  if (!options.model.empty() || samples > 0) model = body::load_model_argument(options.model);
  int invalid = 0;
  for (const std::string& file : options.files) {
    const ranges::Validation v =
        validate_for_model(file, options.model.empty() ? nullptr : &*model);
    output.out << file << ":\n";
    if (v.table) print_table(output.out, *v.table);
    for (const ranges::Finding& f : v.findings)
      output.out << ranges::to_string(f) << "\n";
    const int errors = v.count(ranges::Finding::Severity::kError);
    const int warnings = v.count(ranges::Finding::Severity::kWarning);
    const bool ok = v.ok(options.strict);
    invalid += ok ? 0 : 1;
    output.out << file << ": " << (ok ? "valid" : "invalid") << " (" << errors
               << (errors == 1 ? " error, " : " errors, ") << warnings
               << (warnings == 1 ? " warning" : " warnings")
               << (!ok && errors == 0 ? "; warnings are errors with --strict" : "") << ")\n";
    if (ok && samples > 0)
      output.out << "plausibility on " << model->source() << " (" << samples << " samples, seed "
                 << options.seed << "):\n"
                 << ranges::format_report(
                        ranges::check_plausibility(*v.table, *model, samples, options.seed));
  }
  if (invalid > 0)
    fail("ranges validate",
         std::to_string(invalid) + " of " + std::to_string(options.files.size()) +
             (options.files.size() == 1 ? " file is" : " files are") + " invalid");
}

}  // namespace

void setup_ranges_validate(CLI::App& ranges, Output& output) {
  auto options = std::make_shared<RangesValidateOptions>();
  CLI::App* command = ranges.add_subcommand(
      "validate", "Check pose-range tables (docs/ranges.md) and print their per-joint bounds");
  command->add_option("files", options->files, "pose-range tables: TOML files or shipped tables' names (npt-code, ...)")->required();
  command->add_flag("--strict", options->strict,
                    "treat warnings (hard and anatomical limits) as errors");
  command->add_option("--model", options->model,
                      "model whose joints the tables are checked against, and posed for the "
                      "plausibility check (default: the built-in body)");
  command->add_option("--samples", options->samples,
                      "N: poses sampled for the plausibility check (default 1000 with --model)");
  command->add_option("--seed", options->seed, "seed of the plausibility samples")
      ->capture_default_str();
  command->callback([options, &output] { run_ranges_validate(*options, output); });
}

}  // namespace smplsynth::cli
