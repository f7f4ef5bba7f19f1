// smplsynth.Triplets: the triplets of a dataset plan, made on demand, each holding exactly the
// arrays `smplsynth generate` writes for it.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <mutex>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/samples.hpp"

namespace smplsynth::python {
namespace {

// generate's plan options that decide the data (storage options — layout, shard size,
// compression — do not change a triplet's arrays). None stands for generate's default.
struct TripletsOptions {
  std::string preset;
  std::string protocol;
  std::optional<std::filesystem::path> model;
  std::vector<std::string> ranges;
  std::optional<std::int64_t> identities, poses, triplets;
  std::uint64_t seed = 0;
  bool shuffle_vertices = false;
  double pose_noise = 0.0;
  std::optional<std::filesystem::path> smal_data;
};

// A count option: None (generate's default, which the request spells -1) or a positive integer.
std::int64_t count_option(std::optional<std::int64_t> value, std::string_view name) {
  if (!value) return -1;
  if (*value < 1) fail(name, "expected a positive integer, got " + std::to_string(*value));
  return *value;
}

// `ranges` as given: None, one "TABLE[:COUNT]" string, or a sequence of them.
std::vector<std::string> range_arguments(const py::object& ranges) {
  if (ranges.is_none()) return {};
  if (py::isinstance<py::str>(ranges)) return {ranges.cast<std::string>()};
  return ranges.cast<std::vector<std::string>>();
}

// make_plan's checks, whose errors name the option ("shard_size: ..."), then the model's
// fields as generate records them.
dataset::Plan plan_of(const TripletsOptions& options, const std::filesystem::path& model_path) {
  dataset::PlanRequest request;
  request.preset = parse_named(dataset::kPresetNames, options.preset, "preset");
  request.protocol = options.protocol;
  request.ranges = options.ranges;
  request.identities = count_option(options.identities, "identities");
  request.poses = count_option(options.poses, "poses");
  request.triplets = count_option(options.triplets, "triplets");
  request.seed = options.seed;
  request.shuffle_vertices = options.shuffle_vertices;
  request.pose_noise = options.pose_noise;
  request.smal_data = options.smal_data ? options.smal_data->string() : "";
  dataset::Plan plan = dataset::make_plan(request);
  plan.model_name = options.model ? options.model->string() : "";
  plan.model_sha256 = sha256_file(model_path);
  return plan;
}

// One mesh of a sample block as generate's datasets of group `role` hold it for sample n:
// vertices (V,3), joints (J,3), index (2,), and for identity and pose betas (K,), pose (3J,) and,
// when shuffled, permutation (V,).
py::dict mesh_arrays(const dataset::SampleBlock::Meshes& meshes, py::ssize_t V, py::ssize_t J,
                     py::ssize_t K, const py::handle& owner) {
  py::dict arrays;
  arrays["vertices"] = array_over(meshes.vertices.data(), {V, 3}, owner);
  arrays["joints"] = array_over(meshes.joints.data(), {J, 3}, owner);
  arrays["index"] = array_over(meshes.index.data(), {2}, owner);
  if (!meshes.betas.empty()) arrays["betas"] = array_over(meshes.betas.data(), {K}, owner);
  if (!meshes.pose.empty()) arrays["pose"] = array_over(meshes.pose.data(), {3 * J}, owner);
  if (!meshes.permutation.empty())
    arrays["permutation"] = array_over(meshes.permutation.data(), {V}, owner);
  return arrays;
}

class PyTriplets {
 public:
  PyTriplets(const TripletsOptions& options, const std::string& split) {
    run_released("Triplets", "making the plan", [&] {
      const std::filesystem::path model_path =
          body::model_argument_path(options.model ? options.model->string() : "");
      model_ = std::make_unique<body::Model>(body::load_model(model_path));
      plan_ = plan_of(options, model_path);
      split_ = &plan_.split(split);
      maker_ = std::make_unique<dataset::SampleMaker>(plan_, *model_);
    });
  }
  // The maker keeps a reference to plan_.
  PyTriplets(const PyTriplets&) = delete;
  PyTriplets& operator=(const PyTriplets&) = delete;

  std::int64_t size() const { return split_->triplets; }

  // Triplet k (negative k counts from the end): {"identity": {...}, "pose": {...}, "target":
  // {...}}. Out of range, the error names k as the caller wrote it.
  py::dict item(std::int64_t k) {
    const std::int64_t row = k < 0 ? k + size() : k;
    if (row < 0 || row >= size())
      throw py::index_error("triplet " + std::to_string(k) + " out of range for split '" +
                            split_->name + "' of " + std::to_string(size()) + " triplets");
    dataset::SampleBlock block;
    run_released("Triplets", "making triplet " + std::to_string(k), [&] {
      const std::lock_guard lock(mutex_);
      maker_->make(*split_, row, 1, block);
    });
    auto [owner, made] = own(std::move(block));
    py::dict item;
    for (const dataset::Role role : dataset::kRoles)
      item[py::str(std::string(dataset::role_name(role)))] =
          mesh_arrays((*made)[role], maker_->vertex_count(), maker_->joint_count(),
                      maker_->beta_count(), owner);
    return item;
  }

  py::array_t<std::int32_t> faces() const {
    const FaceMatrix& faces = model_->arrays().faces;
    return py::array_t<std::int32_t>({static_cast<py::ssize_t>(faces.rows()), py::ssize_t{3}},
                                     faces.data());
  }

  const dataset::Plan& plan() const { return plan_; }
  const dataset::SplitPlan& split() const { return *split_; }

 private:
  std::unique_ptr<body::Model> model_;
  dataset::Plan plan_;
  const dataset::SplitPlan* split_ = nullptr;
  std::unique_ptr<dataset::SampleMaker> maker_;
  std::mutex mutex_;  // the maker keeps scratch: one call at a time
};

std::unique_ptr<PyTriplets> make_triplets(const std::optional<std::string>& preset,
                                          const std::string& split,
                                          const std::optional<std::filesystem::path>& model,
                                          const py::object& ranges,
                                          std::optional<std::int64_t> identities,
                                          std::optional<std::int64_t> poses,
                                          std::optional<std::int64_t> triplets, std::uint64_t seed,
                                          bool shuffle_vertices, double pose_noise,
                                          const std::optional<std::string>& protocol,
                                          const std::optional<std::filesystem::path>& smal_data) {
  TripletsOptions options{preset.value_or(""), protocol.value_or(""), model,
                          range_arguments(ranges), identities, poses, triplets, seed,
                          shuffle_vertices, pose_noise, smal_data};
  return std::make_unique<PyTriplets>(options, split);
}

}  // namespace

void bind_triplets(py::module_& m) {
  py::class_<PyTriplets>(m, "Triplets",
                         R"(The triplets of one split of a dataset plan, made on demand.

Triplets(preset=None, split="train", *, model=None, ranges=None, identities=None, poses=None,
         triplets=None, seed=0, shuffle_vertices=False, pose_noise=0.0, protocol=None,
         smal_data=None)
takes `smplsynth generate`'s options of the same names (None: generate's default; ranges is one
"TABLE[:COUNT]" or a list of them). Item k is the dict generate's datasets /SPLIT/ROLE/NAME hold
at row k, bit for bit:
  {"identity": {"vertices" (V,3), "joints" (J,3), "index" (2,), "betas" (K,), "pose" (72,),
                "permutation" (V,) with shuffle_vertices},
   "pose":     {the same},
   "target":   {"vertices", "joints", "index"}}
float32 metres and radians, int32 index (identity id, pose id) and permutation. Invalid options
raise smplsynth.Error naming the option. Not picklable: a DataLoader worker builds its own
(examples/torch_triplets.py).)")
      .def(py::init(&make_triplets), py::arg("preset") = py::none(), py::arg("split") = "train",
           py::kw_only(), py::arg("model") = py::none(), py::arg("ranges") = py::none(),
           py::arg("identities") = py::none(), py::arg("poses") = py::none(),
           py::arg("triplets") = py::none(), py::arg("seed") = 0,
           py::arg("shuffle_vertices") = false, py::arg("pose_noise") = 0.0,
           py::arg("protocol") = py::none(), py::arg("smal_data") = py::none())
      .def("__len__", &PyTriplets::size)
      .def("__getitem__", &PyTriplets::item, py::arg("k"))
      .def_property_readonly("faces", &PyTriplets::faces,
                             "(F, 3) int32: the model's faces, model vertex order (as /faces)")
      .def_property_readonly(
          "split", [](const PyTriplets& t) { return t.split().name; }, "the split's name")
      .def_property_readonly(
          "splits",
          [](const PyTriplets& t) {
            std::vector<std::string> names;
            for (const dataset::SplitPlan& split : t.plan().splits)
              names.push_back(split.name);
            return names;
          },
          "the plan's split names")
      .def_property_readonly(
          "plan", [](const PyTriplets& t) { return dataset::plan_json(t.plan()); },
          "the plan as the manifest's canonical JSON (with generate's default storage options)");
}

}  // namespace smplsynth::python
