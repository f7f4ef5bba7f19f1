// smplsynth export — sample meshes written with OpenMesh (obj, ply, off, stl), with vertex normals
// and optional per-vertex colours (body parts, or vertex order as in the seed's Fig. 3); a
// dataset triplet is written as NAME-identity, NAME-pose, NAME-target (and NAME-prediction with
// --weights) side by side in one folder (docs/render.md). With --format gltf or glb, each body
// is a skinned glTF mesh instead, a parameter file's B poses its animation (gltf_export.hpp),
// and with --viewer each .glb gets a page that plays it (glb_player.hpp).
#include <filesystem>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "glb_player.hpp"
#include "gltf_export.hpp"
#include "mesh_inputs.hpp"
#include "named_option.hpp"
#include "smplsynth/body/vertex_normals.hpp"
#include "smplsynth/body/vertex_parts.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "smplsynth/render/passes.hpp"
#include "smplsynth/render/vertex_colours.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

struct ExportOptions {
  MeshInputOptions input;
  std::string out;
  std::string format;  // empty: ply with colours, obj without
  std::string color = "none";
  std::string weights;
  int threads = 0;
  bool viewer = false;  // with --format glb: a page beside each file that plays it
  bool quiet = false;
};

void create_output_folder(const std::string& out) {
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error) fail(out, "cannot create the output folder (" + error.message() + ")");
}

// The network's prediction for a triplet (identity in the pose mesh's pose), named after it.
NamedMesh prediction(const ExportOptions& options, const std::vector<NamedMesh>& triplet) {
  transfer::NptNetwork network(transfer::load_npt_weights(options.weights),
                               transfer::NptVariant::kOriginal);
  const NamedMesh& identity = triplet[0];
  const std::string stem = identity.name.substr(0, identity.name.rfind('-'));
  return {stem + "-prediction", network.transfer(identity.vertices, triplet[1].vertices),
          identity.faces, identity.model_topology};
}

io::VertexAttributes attributes_of(const ExportOptions& options, const NamedMesh& mesh,
                                   const std::vector<std::int32_t>& model_parts,
                                   io::ExportFormat format) {
  io::VertexAttributes attributes;
  if (format != io::ExportFormat::kStl)
    attributes.normals = body::vertex_normals(mesh.vertices, mesh.faces).cast<float>();
  if (options.color == "parts") {
    if (!mesh.model_topology)
      fail(mesh.name, "--color parts: needs the model's topology (" +
                          std::to_string(model_parts.size()) + " vertices and its faces), got " +
                          std::to_string(mesh.vertices.rows()) + " vertices");
    attributes.colours = render::part_colours(model_parts);
  } else if (options.color == "order") {
    attributes.colours = render::order_colours(mesh.vertices.rows());
  }
  return attributes;
}

// The skinned bodies behind the inputs, one .gltf or .glb file each, with what the four-weight
// skinning and the correctives cost in a summary line.
void export_gltf_bodies(const ExportOptions& options, const std::string& format_name,
                        Output& output) {
  if (!options.weights.empty())
    fail("--weights", "the prediction is a mesh without body parameters to skin; use --format ply");
  const body::Model model = load_input_model(options.input);
  const std::vector<NamedBodyParams> bodies = load_input_params(options.input, model);
  create_output_folder(options.out);
  const bool pages = options.viewer && write_player_scripts(options.out);
  if (options.viewer && !pages) output.err << "warning: " << kPlayerMissing << "\n";
  for (const NamedBodyParams& body : bodies) {
    const std::filesystem::path path =
        std::filesystem::path(options.out) / (body.name + "." + format_name);
    const GltfExportSummary summary = export_gltf_body(path, model, body, options.color);
    const std::filesystem::path page = pages ? write_glb_player(path) : std::filesystem::path();
    if (options.quiet) continue;
    output.out << "wrote " << path.string() << " (" << summary.keyframes << " keyframes; "
               << (summary.morph_targets ? "pose correctives as one morph target per keyframe"
                                         : "no pose correctives: the model has none")
               << "; 4 weights per vertex move " << summary.truncation_moved << " of "
               << summary.vertices << " vertices by more than 1 mm)\n";
    if (pages) output.out << "wrote " << page.string() << " (plays it in a browser)\n";
  }
}

void run_export(const ExportOptions& options, Output& output) {
  set_thread_count(options.threads);
  const std::string format_name =
      !options.format.empty() ? options.format : (options.color == "none" ? "obj" : "ply");
  const io::ExportFormat format = parse_named(io::kExportFormatNames, format_name, "--format");
  if (options.color != "none" &&
      (format == io::ExportFormat::kObj || format == io::ExportFormat::kStl))
    fail("--color", options.color + ": ." + format_name +
                        " files hold no vertex colours; use --format ply or off");
  if (options.viewer && format != io::ExportFormat::kGlb)
    fail("--viewer", "writes a page that plays a .glb file; needs --format glb");
  if (!options.weights.empty() && options.input.from.empty())
    fail("--weights", "adds the network's prediction to a dataset triplet; needs --from");
  if (io::is_gltf(format)) return export_gltf_bodies(options, format_name, output);

  const body::Model model = load_input_model(options.input);
  std::vector<NamedMesh> meshes = load_input_meshes(options.input, model, output.err);
  if (!options.weights.empty()) meshes.push_back(prediction(options, meshes));
  create_output_folder(options.out);

  const std::vector<std::int32_t> parts = body::vertex_parts(model.arrays().weights);
  for (const NamedMesh& mesh : meshes) {
    const std::filesystem::path path =
        std::filesystem::path(options.out) / (mesh.name + "." + format_name);
    io::export_mesh(path, {mesh.vertices, mesh.faces}, attributes_of(options, mesh, parts, format));
    if (!options.quiet) output.out << "wrote " << path.string() << "\n";
  }
}

}  // namespace

void setup_export(CLI::App& app, Output& output) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* command = app.add_subcommand(
      "export",
      "Sample meshes with vertex normals and optional colours (obj, ply, off, stl), or skinned "
      "and animated bodies (gltf, glb); a dataset triplet side by side as "
      "NAME-identity/-pose/-target (docs/render.md)");
  add_mesh_input_options(*command, options->input, false);
  command->add_option("--out", options->out, "output folder")->required();
  command
      ->add_option("--format", options->format,
                   "obj, ply (binary), off, stl, or gltf/glb (a skinned body; --params: its B "
                   "poses as one animation); default: ply with --color, obj without")
      ->check(one_of(io::kExportFormatNames));
  command
      ->add_option("--color", options->color,
                   "per-vertex colours: none, parts (body part, 24 colours) or order (vertex "
                   "index on a hue ramp)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "parts", "order"}));
  command->add_option("--weights", options->weights,
                      "with --from: NPT weights; adds NAME-prediction (the original variant)");
  command->add_flag("--viewer", options->viewer,
                    "with --format glb: beside each NAME.glb, NAME.html, a page that plays its "
                    "animation (three.js, copied into viewer/)");
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_export(*options, output); });
}

}  // namespace smplsynth::cli
