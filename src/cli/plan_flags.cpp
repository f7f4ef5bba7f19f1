#include "plan_flags.hpp"

#include <array>
#include <cstdio>
#include <optional>
#include <utility>

#include "commands.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::cli {
namespace {

// PlanRequest's fields, then the other options library messages name, and their flags.
constexpr std::array<std::pair<std::string_view, std::string_view>, 22> kFlags{{
    {"preset", "--preset"},
    {"protocol", "--protocol"},
    {"obj_names", "--obj-names"},
    {"ranges", "--ranges"},
    {"poses_from", "--poses-from"},
    {"smal_data", "--smal-data"},
    {"identities", "--identities"},
    {"poses", "--poses"},
    {"triplets", "--triplets"},
    {"shard_size", "--shard-size"},
    {"seed", "--seed"},
    {"layout", "--layout"},
    {"shuffle_vertices", "--shuffle-vertices"},
    {"pose_noise", "--pose-noise"},
    {"reject_intersecting", "--reject-intersecting"},
    {"out", "--out"},
    {"resume", "--resume"},
    {"force", "--force"},
    {"shard_range", "--shard-range"},
    {"model", "--model"},
    {"weights", "--weights"},
    {"variant", "--variant"},
}};

std::optional<std::string_view> exact_flag(std::string_view field) {
  for (const auto& [name, flag] : kFlags)
    if (name == field) return flag;
  return std::nullopt;
}

}  // namespace

std::string flag_of(std::string_view field) {
  if (field.starts_with("splits[") && field.find("].") != std::string_view::npos)
    field.remove_prefix(field.find("].") + 2);  // splits[0].triplets → triplets
  const std::string_view member = field.substr(0, field.find('['));  // ranges[k] → ranges
  return std::string(exact_flag(member).value_or(field));
}

std::string with_flags(std::string_view message) {
  std::string text;
  text.reserve(message.size());
  while (!message.empty()) {
    const std::size_t open = message.find('`');
    const std::size_t close = open == std::string_view::npos ? open : message.find('`', open + 1);
    if (close == std::string_view::npos) break;
    text.append(message.substr(0, open));
    const std::string_view quoted = message.substr(open, close + 1 - open);
    const std::optional<std::string_view> flag = exact_flag(quoted.substr(1, quoted.size() - 2));
    text.append(flag.value_or(quoted));
    message.remove_prefix(close + 1);
  }
  return text.append(message);
}

dataset::Plan make_plan_from_flags(const dataset::PlanRequest& request,
                                   const std::string& model_name) {
  dataset::Plan plan;
  try {
    plan = dataset::make_plan(request);
  } catch (const dataset::RequestError& e) {
    fail_usage(flag_of(e.field()), e.message());
  }
  plan.model_name = model_name;
  plan.command = plan_command(plan);
  return plan;
}

std::string plan_command(const dataset::Plan& plan) {
  std::string command = "smplsynth generate";
  const auto add = [&](std::string_view option, std::string_view value) {
    command.append(" ").append(option).append(" ").append(value);
  };
  if (plan.preset != dataset::Preset::kNone)
    add("--preset", name_of(dataset::kPresetNames, plan.preset));
  if (!plan.protocol.empty() && plan.protocol != "npt") add("--protocol", plan.protocol);
  if (!plan.model_name.empty()) add("--model", plan.model_name);
  if (!plan.smal_data.empty()) add("--smal-data", plan.smal_data);
  if (plan.preset == dataset::Preset::kNone) {
    for (const dataset::PoseSource& source : plan.pose_sources)
      if (source.motion)
        add("--poses-from", source.name);
      else
        add("--ranges", source.name + ":" + std::to_string(source.count));
    add("--identities", std::to_string(plan.identities));
    add("--poses", std::to_string(plan.poses));
  }
  add("--triplets", std::to_string(plan.splits.front().triplets));
  add("--shard-size", std::to_string(plan.shard_size));
  add("--seed", std::to_string(plan.seed));
  add("--layout", to_string(plan.layout));
  if (plan.obj_names != dataset::ObjNames::kId)
    add("--obj-names", name_of(dataset::kObjNamesNames, plan.obj_names));
  if (plan.shuffle_vertices) command += " --shuffle-vertices";
  if (plan.reject_intersecting) command += " --reject-intersecting";
  if (plan.pose_noise > 0) {
    char sigma[32];
    std::snprintf(sigma, sizeof sigma, "%.17g", plan.pose_noise);
    add("--pose-noise", sigma);
  }
  add("--compression", to_string(plan.compression));
  return command;
}

}  // namespace smplsynth::cli
