// smplsynth ranges clamp --ranges R --in P.npz --out Q.npz — project given poses into a table.
#include <cmath>
#include <iomanip>
#include <memory>
#include <numbers>
#include <ostream>
#include <vector>

#include "commands.hpp"
#include "ranges_for_model.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/ranges/clamp.hpp"

namespace smplsynth::cli {
namespace {

struct RangesClampOptions {
  std::string ranges;
  std::string model;  // empty: the default body
  std::string in;
  std::string out;
  bool quiet = false;
};

void run_ranges_clamp(const RangesClampOptions& options, Output& output) {
  refuse_output_over_input("--out", options.out, {options.ranges, options.in, options.model});
  const ranges::RangeTable table =
      table_for_model(options.ranges, body::load_model_argument(options.model), output);
  const std::int64_t P = 3 * table.joint_count();
  io::NpzArrays arrays = io::read_npz(options.in);
  const std::string where = options.in + ": pose";
  if (!arrays.contains("pose")) fail(options.in, "missing key 'pose'");
  const io::NdArray& array = arrays.at("pose");
  if (array.dtype != io::DType::kFloat32 && array.dtype != io::DType::kFloat64)
    fail(where, "expected float32 or float64, got " + std::string(io::to_string(array.dtype)));
  if (array.shape.size() != 2 || array.shape[1] != P)
    fail(where, "expected (B," + std::to_string(P) + ") (3 per joint of the model), got " +
                    array.shape_string());
  const std::int64_t N = array.shape[0];
  std::vector<float> pose = io::to_c_order<float>(array, where);
  for (std::size_t i = 0; i < pose.size(); ++i)
    if (!std::isfinite(pose[i]))
      fail(where, "pose " + std::to_string(i / P) + ", component " + std::to_string(i % P) +
                      ": expected a finite value");
  ranges::ClampStats stats;
  for (std::int64_t k = 0; k < N; ++k)
    ranges::clamp_pose(table, std::span<float>(pose.data() + k * P, std::size_t(P)), stats);
  arrays["pose"] = io::make_ndarray<float>(pose, {N, P});  // other keys pass through
  io::write_npz(options.out, arrays);
  if (!options.quiet) {
    constexpr double kDegrees = 180.0 / std::numbers::pi;
    output.out << std::fixed << std::setprecision(3) << "clamped " << stats.poses << " poses into '"
               << table.name << "': " << stats.poses_changed << " changed, "
               << stats.components_changed << " components moved; max change "
               << stats.max_change * kDegrees << " deg, mean " << stats.mean_change * kDegrees
               << " deg; wrote " << options.out << "\n";
  }
}

}  // namespace

void setup_ranges_clamp(CLI::App& ranges, Output& output) {
  auto options = std::make_shared<RangesClampOptions>();
  CLI::App* command = ranges.add_subcommand(
      "clamp", "Clamp the poses of an npz (pose (B,3J) axis-angle radians) into a table");
  command->add_option("--ranges", options->ranges, "pose-range table: a TOML file or a shipped table's name (npt-code, ...)")->required();
  command->add_option("--model", options->model,
                      "model whose joints the poses are: a file, default-body (SMPL's 24 joints) "
                      "or default-animal");
  command->add_option("--in", options->in, "input npz with pose (B,3J) float32 or float64")
      ->required();
  command
      ->add_option("--out", options->out, "output npz: the input's arrays, pose clamped (float32)")
      ->required();
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_ranges_clamp(*options, output); });
}

}  // namespace smplsynth::cli
