// smplsynth render — G-buffer passes (depth, normal, part, vertex, object) of meshes, one EXR file
// and one PNG preview per view (docs/render.md); `render --check FILE.exr` prints an EXR file's
// channels and their statistics.
#include <filesystem>
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "mesh_inputs.hpp"
#include "scene_views.hpp"
#include "smplsynth/body/vertex_parts.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/exr_file.hpp"
#include "smplsynth/render/pass_file.hpp"
#include "smplsynth/render/passes.hpp"

namespace smplsynth::cli {
namespace {

struct RenderOptions {
  MeshInputOptions input;
  ViewOptions views;
  std::string out;
  std::string check;
  int threads = 0;
  bool quiet = false;
};

// What the output files of the command start with.
std::string scene_name(const RenderOptions& options, const std::vector<NamedMesh>& meshes) {
  if (meshes.size() == 1) return meshes.front().name;
  if (!options.input.from.empty()) {
    const std::string& first = meshes.front().name;  // "SPLIT-000012-identity"
    return first.substr(0, first.rfind('-'));
  }
  if (!options.input.params.empty())
    return std::filesystem::path(options.input.params).stem().string();
  if (!options.input.ranges.empty()) return "sample";
  return "meshes";
}

void print_check(const std::string& file, Output& output) {
  const io::ExrImage image = io::read_exr(file);
  output.out << file << ": " << image.width << "x" << image.height << ", " << image.channels.size()
             << " channels\n";
  output.out << std::left << std::setw(12) << "channel" << std::setw(9) << "type" << std::right
             << std::setw(14) << "min" << std::setw(14) << "max" << std::setw(14) << "mean"
             << std::setw(10) << "finite" << std::setw(10) << "inf" << std::setw(8) << "nan"
             << "\n";
  for (const render::ChannelStatistics& s : render::channel_statistics(image))
    output.out << std::left << std::setw(12) << s.name << std::setw(9) << io::to_string(s.stored)
               << std::right << std::setprecision(6) << std::setw(14) << s.min << std::setw(14)
               << s.max << std::setw(14) << s.mean << std::setw(10) << s.finite << std::setw(10)
               << s.infinite << std::setw(8) << s.nan << "\n";
}

void run_render(const RenderOptions& options, Output& output) {
  if (!options.check.empty()) return print_check(options.check, output);
  if (options.out.empty()) fail_usage("--out", "required (or --check FILE.exr)");
  set_thread_count(options.threads);
  const Views views =  // checked before any work is done
      parsing_options([&] { return parse_views(options.views); });

  const body::Model model = load_input_model(options.input);
  const std::vector<NamedMesh> meshes = load_input_meshes(options.input, model, output.err);
  std::error_code error;
  std::filesystem::create_directories(options.out, error);
  if (error) fail(options.out, "cannot create the output folder (" + error.message() + ")");

  const std::vector<std::filesystem::path> written =
      render_views(views, meshes, body::vertex_parts(model.arrays().weights),
                   body::body_axes(model.family()), options.out, scene_name(options, meshes), true);
  if (!options.quiet)
    for (std::size_t view = 0; view < written.size(); ++view)
      output.out << "wrote " << written[view].string() << " and .png (" << views.width << "x"
                 << views.height << ", " << views.names[view] << ", "
                 << render::to_string(views.projection) << ", " << meshes.size() << " mesh"
                 << (meshes.size() == 1 ? "" : "es") << ")\n";
}

}  // namespace

void setup_render(CLI::App& app, Output& output) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command = app.add_subcommand(
      "render",
      "G-buffer passes (depth, normal, part, vertex, object) in one EXR file per view, and a "
      "PNG preview; --check FILE.exr prints an EXR file's channels (docs/render.md)");
  add_mesh_input_options(*command, options->input, true);
  add_view_options(*command, options->views);
  command->add_option("--out", options->out, "output folder: NAME-VIEW.exr and NAME-VIEW.png");
  command->add_option("--check", options->check,
                      "print the channels of FILE.exr and their statistics, and render nothing");
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_render(*options, output); });
}

}  // namespace smplsynth::cli
