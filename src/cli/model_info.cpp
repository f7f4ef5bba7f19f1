// smplsynth model info [FILE | default-body | default-animal] — what a model file holds.
#include <algorithm>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/sha256.hpp"

namespace smplsynth::cli {
namespace {

struct ModelInfoOptions {
  std::string file;
};

void print_vector(std::ostream& out, const Eigen::RowVector3f& v) {
  out << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
}

// What the argument named, when it was no file name.
std::string built_in_note(const std::string& argument) {
  if (argument.empty()) return "  (the default body: no --model given)";
  if (argument == "default-body") return "  (the default body)";
  if (argument == "default-animal") return "  (the default animal)";
  return "";
}

void print_identities(std::ostream& out, const body::AnimalIdentities& identities) {
  out << "identities:  toys_betas " << identities.toys_betas.rows() << " toys, cluster_means "
      << identities.cluster_means.rows() << " families (";
  for (std::size_t f = 0; f < body::kAnimalFamilyNames.size(); ++f)
    out << (f ? ", " : "") << body::kAnimalFamilyNames[f];
  out << ")\n";
}

std::string family_line(const body::Model& model) {
  const std::optional<body::ModelFamily> family = model.family();
  if (!family) return "custom (a kinematic tree of none of SMPL, SMPL+H, SMPL-X, MANO, SMAL)";
  return std::string(body::family_layout(*family).title) + " (" +
         std::string(body::to_string(*family)) + ")";
}

std::string expression_line(const body::Model& model) {
  const int E = model.arrays().expression_count, K = model.shape_count();
  if (E == 0) return "none";
  return std::to_string(E) + " of the " + std::to_string(K) + " components (columns " +
         std::to_string(K - E) + ".." + std::to_string(K - 1) + ")";
}

std::string hands_line(const body::ModelArrays& a) {
  const bool left = a.hands_components_left.size() != 0,
             right = a.hands_components_right.size() != 0;
  const bool means = a.hands_mean_left.size() != 0 || a.hands_mean_right.size() != 0;
  if (!left && !right) return "absent";
  return std::string(left && right ? "left and right"
                     : left        ? "left"
                                   : "one hand") +
         ": 45 components" + (means ? " and a mean pose" : "");
}

void run_model_info(const ModelInfoOptions& options, Output& output) {
  const std::string file = body::model_argument_path(options.file).string();
  const body::Model model = body::load_model(file);
  const body::ModelArrays& a = model.arrays();
  std::ostream& out = output.out;
  out << std::fixed << std::setprecision(4);
  out << "file:        " << file << built_in_note(options.file) << "\n";
  out << "format:      " << body::to_string(body::detect_model_format(file)) << "\n";
  out << "sha256:      " << sha256_file(file) << "\n";
  out << "vertices:    " << model.vertex_count() << "\n";
  out << "faces:       " << model.face_count() << "\n";
  out << "joints:      " << model.joint_count() << "\n";
  out << "family:      " << family_line(model) << "\n";
  out << "betas:       " << model.shape_count() << " shape components\n";
  out << "expression:  " << expression_line(model) << "\n";
  out << "hand PCA:    " << hands_line(a) << "\n";
  out << "posedirs:    "
      << (a.posedirs.cols() == 0 ? "absent (no pose correctives)"
          : model.has_pose_blend()
              ? "present (" + std::to_string(a.posedirs.cols()) + " pose features)"
              : "present, all zero (the pose blend is skipped)")
      << "\n";
  int most = 0;
  for (Eigen::Index v = 0; v < a.weights.outerSize(); ++v)
    most = std::max(most, a.weights.outerIndexPtr()[v + 1] - a.weights.outerIndexPtr()[v]);
  out << "weights:     " << a.weights.nonZeros() << " nonzeros, at most " << most
      << " per vertex\n";
  out << "bbox:        min ";
  print_vector(out, a.v_template.colwise().minCoeff());
  out << " max ";
  print_vector(out, a.v_template.colwise().maxCoeff());
  out << " metres (rest pose, betas 0)\n";
  if (const auto identities = body::load_animal_identities(file))
    print_identities(out, *identities);
  out << "skeleton:\n";
  for (int j = 0; j < model.joint_count(); ++j)
    out << "  " << std::setw(2) << j << "  " << std::left << std::setw(16) << a.joint_names[j]
        << std::right << " parent " << std::setw(2) << a.parents[j]
        << (a.parents[j] >= 0 ? "  (" + a.joint_names[a.parents[j]] + ")" : std::string()) << "\n";
}

}  // namespace

void setup_model_info(CLI::App& model, Output& output) {
  auto options = std::make_shared<ModelInfoOptions>();
  CLI::App* command =
      model.add_subcommand("info", "Print a model file's sizes, family, skeleton and SHA-256");
  command->add_option("file", options->file,
                      "SMPL-family model file (.pkl or .npz), or default-body or default-animal; "
                      "the built-in default body when absent");
  command->callback([options, &output] { run_model_info(*options, output); });
}

}  // namespace smplsynth::cli
