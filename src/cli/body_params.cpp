#include "body_params.hpp"

#include <cmath>
#include <optional>
#include <vector>

#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/full_pose.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/npz.hpp"

namespace smplsynth::cli {
namespace {

// A (B, columns) parameter array from P.npz as a float matrix.
RowMatrixXf read_parameter(const io::NpzArrays& arrays, const std::string& file,
                           const std::string& key, std::int64_t rows, std::int64_t columns) {
  const std::string where = file + ": " + key;
  const io::NdArray& array = arrays.at(key);
  if (array.dtype != io::DType::kFloat32 && array.dtype != io::DType::kFloat64)
    fail(where, "expected float32 or float64, got " + std::string(io::to_string(array.dtype)));
  const bool ok = array.shape.size() == 2 && (rows < 0 || array.shape[0] == rows) &&
                  (columns < 0 || array.shape[1] == columns);
  if (!ok)
    fail(where, "expected (" + (rows < 0 ? std::string("B") : std::to_string(rows)) + "," +
                    (columns < 0 ? std::string("K") : std::to_string(columns)) + "), got " +
                    array.shape_string());
  const std::vector<float> values = io::to_c_order<float>(array, where);
  // NaN or inf poses every vertex at NaN; `ranges clamp` refuses the same files.
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))
      fail(where, "row " + std::to_string(k / array.shape[1]) + ", column " +
                      std::to_string(k % array.shape[1]) + ": expected a finite number, got " +
                      (std::isnan(values[k]) ? "NaN" : "inf"));
  return Eigen::Map<const RowMatrixXf>(values.data(), array.shape[0], array.shape[1]);
}

// betas and the full pose (B,3J), every joint root first.
body::FullPose read_full_pose(const io::NpzArrays& params, const std::string& path,
                              const body::Model& model) {
  if (!params.contains("betas")) fail(path, "missing key 'betas'");
  RowMatrixXf pose = read_parameter(params, path, "pose", -1, 3 * model.joint_count());
  RowMatrixXf betas = read_parameter(params, path, "betas", pose.rows(), -1);
  if (betas.cols() > model.shape_count())
    fail(path + ": betas", "has " + std::to_string(betas.cols()) + " components, the model only " +
                               std::to_string(model.shape_count()));
  return {std::move(betas), std::move(pose)};
}

// A 0-d integer or bool scalar of the file (use_pca = False, num_pca_comps = 6), or `fallback`.
int read_scalar(const io::NpzArrays& params, const std::string& path, const std::string& key,
                int fallback) {
  const auto found = params.find(key);
  if (found == params.end()) return fallback;
  const std::string where = path + ": " + key;
  if (found->second.element_count() != 1)
    fail(where, "expected a scalar, got " + found->second.shape_string());
  return static_cast<int>(io::to_c_order<std::int64_t>(found->second, where)[0]);
}

// smplx's named arguments (body/full_pose.hpp) and its hand options, as scalars of the file.
body::FullPose read_smplx_pose(const io::NpzArrays& params, const std::string& path,
                               const body::Model& model) {
  body::PoseArguments arguments;
  for (const std::string_view name : body::smplx_argument_names())
    if (params.contains(std::string(name)))
      arguments.emplace(name, read_parameter(params, path, std::string(name), -1, -1));
  body::HandPoseOptions hands;
  hands.use_pca = read_scalar(params, path, "use_pca", hands.use_pca) != 0;
  hands.num_pca_comps = read_scalar(params, path, "num_pca_comps", hands.num_pca_comps);
  hands.flat_hand_mean = read_scalar(params, path, "flat_hand_mean", hands.flat_hand_mean) != 0;
  return body::full_pose(model, arguments, hands, path);
}

// The first of smplx's arguments other than betas in the file, if any.
std::optional<std::string> smplx_argument_in(const io::NpzArrays& params) {
  for (const std::string_view name : body::smplx_argument_names())
    if (name != "betas" && params.contains(std::string(name))) return std::string(name);
  return std::nullopt;
}

}  // namespace

BodyParams read_body_params(const std::string& path, const body::Model& model) {
  const io::NpzArrays params = io::read_npz(path);
  const std::optional<std::string> smplx = smplx_argument_in(params);
  if (params.contains("pose") && smplx)
    fail(path + ": " + *smplx,
         "smplx's arguments are an alternative to pose: give one or the other");
  if (!params.contains("pose") && !smplx)
    fail(path, "missing key 'pose' (or smplx's global_orient, body_pose, ...)");
  auto [betas, pose] = params.contains("pose") ? read_full_pose(params, path, model)
                                               : read_smplx_pose(params, path, model);
  const std::int64_t K = pose.rows();
  RowMatrixXf transl = params.contains("transl") ? read_parameter(params, path, "transl", K, 3)
                                                 : RowMatrixXf::Zero(K, 3);
  return {std::move(betas), std::move(pose), std::move(transl)};
}

std::vector<RowMatrixXf> pose_bodies(const body::Model& model, const BodyParams& params) {
  std::vector<RowMatrixXf> bodies;
  for (Eigen::Index k = 0; k < params.pose.rows(); ++k) {
    bodies.push_back(body::forward_body(model, params.betas.row(k).transpose(),
                                        params.pose.row(k).transpose(),
                                        params.transl.row(k).transpose())
                         .vertices);
  }
  return bodies;
}

}  // namespace smplsynth::cli
