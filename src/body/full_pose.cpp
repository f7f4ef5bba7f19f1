#include "smplsynth/body/full_pose.hpp"

#include <algorithm>
#include <array>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::body {
namespace {

constexpr int kHandJoints = kHandPoseSize / 3;
constexpr std::array<std::string_view, 10> kArgumentNames = {
    "global_orient",  "body_pose",       "jaw_pose",  "leye_pose", "reye_pose",
    "left_hand_pose", "right_hand_pose", "hand_pose", "betas",     "expression"};

std::string shape_of(const RowMatrixXf& value) {
  return io::shape_string(std::vector<std::int64_t>{value.rows(), value.cols()});
}

bool uses_pca(const PosePart& part, std::optional<ModelFamily> family,
              const HandPoseOptions& options) {
  const bool mano_axis_angle = family == ModelFamily::kMano && options.num_pca_comps == 45;
  return part.hand && options.use_pca && !mano_axis_angle;
}

// Arguments the model does not take are errors listing those it does.
void check_names(const Model& model, std::span<const PosePart> parts,
                 const PoseArguments& arguments, std::string_view where) {
  std::vector<std::string> known;
  for (const PosePart& part : parts)
    known.emplace_back(part.name);
  known.emplace_back("betas");
  if (model.arrays().expression_count > 0) known.emplace_back("expression");
  const std::optional<ModelFamily> family = model.family();
  const std::string kind =
      (family ? std::string(family_layout(*family).title) : std::string("custom-model")) +
      " argument";
  for (const auto& [name, value] : arguments)
    if (std::ranges::find(known, name) == known.end())
      fail(join_context(where, name), unknown_name(kind, name, known));
}

// B: every argument's rows, the first's (1 when none is given).
Eigen::Index batch_rows(const PoseArguments& arguments, std::string_view where) {
  if (arguments.empty()) return 1;
  const auto& [first, rows] = *arguments.begin();
  for (const auto& [name, value] : arguments)
    if (value.rows() != rows.rows())
      fail(join_context(where, name), "expected " + std::to_string(rows.rows()) + " rows (B, as " +
                                          first + "), got " + shape_of(value));
  return rows.rows();
}

// betas B×K' (K' ≤ K − E) and expression B×E' (E' ≤ E) as the forward pass's coefficients.
RowMatrixXf shape_coefficients(const Model& model, const PoseArguments& arguments, Eigen::Index B,
                               std::string_view where) {
  const int K = model.shape_count(), E = model.arrays().expression_count;
  const auto betas = arguments.find("betas"), expression = arguments.find("expression");
  const bool has_betas = betas != arguments.end(), has_expression = expression != arguments.end();
  if (has_betas && betas->second.cols() > K - E)
    fail(join_context(where, "betas"), "expected (B,K') with K' at most " + std::to_string(K - E) +
                                           " (the model's shape components), got " +
                                           shape_of(betas->second));
  if (has_expression && expression->second.cols() > E)
    fail(join_context(where, "expression"), "expected (B,E') with E' at most " + std::to_string(E) +
                                                " (the model's expression components), got " +
                                                shape_of(expression->second));
  const Eigen::Index columns = has_expression ? K : has_betas ? betas->second.cols() : 0;
  RowMatrixXf out(B, columns);
  if (columns == 0) return out;  // not a loop over B rows (a (B,0) betas may give any B)
  out.setZero();
  if (has_betas && betas->second.cols() > 0) out.leftCols(betas->second.cols()) = betas->second;
  if (has_expression) out.middleCols(K - E, expression->second.cols()) = expression->second;
  return out;
}

const RowMatrixXf& hand_components(const ModelArrays& a, Hand hand) {
  return hand == Hand::kLeft ? a.hands_components_left : a.hands_components_right;
}
const Eigen::VectorXf& hand_mean(const ModelArrays& a, Hand hand) {
  return hand == Hand::kLeft ? a.hands_mean_left : a.hands_mean_right;
}

// The part's B×3·joints axis-angles from its argument: as given, or PCA coefficients times the
// first num_pca_comps hand components.
RowMatrixXf part_pose(const Model& model, const PosePart& part, const RowMatrixXf& value,
                      const HandPoseOptions& options, std::string_view where) {
  const std::optional<ModelFamily> family = model.family();
  const int columns = part_columns(part, family, options);
  const bool pca = uses_pca(part, family, options);
  if (pca && (columns < 1 || columns > kHandPoseSize))
    fail(join_context(where, "num_pca_comps"), "expected 1..45, got " + std::to_string(columns));
  if (value.cols() != columns)
    fail(join_context(where, part.name),
         "expected (B," + std::to_string(columns) + ") " +
             (pca ? "PCA coefficients (num_pca_comps = " + std::to_string(columns) + ")"
                  : "axis-angle radians (" + std::to_string(part.joints) + " joints)") +
             ", got " + shape_of(value));
  if (!pca) return value;
  const RowMatrixXf& components = hand_components(model.arrays(), *part.hand);
  if (components.size() == 0)
    fail(join_context(where, part.name),
         "PCA coefficients (`use_pca`) need the model's hand components, which " + model.source() +
             " lacks; give (B,45) axis-angles with `use_pca` false");
  return value * components.topRows(columns);
}

}  // namespace

std::vector<PosePart> pose_parts(std::optional<ModelFamily> family, int joints) {
  const PosePart root{"global_orient", 0, 1, std::nullopt};
  const auto body = [](int count) { return PosePart{"body_pose", 1, count, std::nullopt}; };
  const auto hand = [](std::string_view name, int first, Hand side) {
    return PosePart{name, first, kHandJoints, side};
  };
  switch (family.value_or(ModelFamily::kSmal)) {
    case ModelFamily::kSmplh:
      return {root, body(21), hand("left_hand_pose", 22, Hand::kLeft),
              hand("right_hand_pose", 37, Hand::kRight)};
    case ModelFamily::kSmplx:
      return {root,
              body(21),
              {"jaw_pose", 22, 1, std::nullopt},
              {"leye_pose", 23, 1, std::nullopt},
              {"reye_pose", 24, 1, std::nullopt},
              hand("left_hand_pose", 25, Hand::kLeft),
              hand("right_hand_pose", 40, Hand::kRight)};
    case ModelFamily::kMano:
      return {root, hand("hand_pose", 1, Hand::kRight)};
    case ModelFamily::kSmpl:
    case ModelFamily::kSmal:
      break;
  }
  if (joints == 1) return {root};
  return {root, body(joints - 1)};
}

std::span<const std::string_view> smplx_argument_names() {
  return kArgumentNames;
}

int part_columns(const PosePart& part, std::optional<ModelFamily> family,
                 const HandPoseOptions& options) {
  return uses_pca(part, family, options) ? options.num_pca_comps : 3 * part.joints;
}

FullPose full_pose(const Model& model, const PoseArguments& arguments,
                   const HandPoseOptions& options, std::string_view where) {
  const std::vector<PosePart> parts = pose_parts(model.family(), model.joint_count());
  check_names(model, parts, arguments, where);
  const Eigen::Index B = batch_rows(arguments, where);
  FullPose out{shape_coefficients(model, arguments, B, where),
               RowMatrixXf::Zero(B, 3 * model.joint_count())};
  for (const PosePart& part : parts) {
    auto columns = out.pose.middleCols(3 * part.first_joint, 3 * part.joints);
    if (const auto given = arguments.find(part.name); given != arguments.end())
      columns = part_pose(model, part, given->second, options, where);
    if (part.hand && !options.flat_hand_mean && hand_mean(model.arrays(), *part.hand).size() != 0)
      columns.rowwise() += hand_mean(model.arrays(), *part.hand).transpose();
  }
  return out;
}

}  // namespace smplsynth::body
