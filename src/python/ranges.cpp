// smplsynth.RangeTable and smplsynth.validate_table: pose-range tables as `smplsynth ranges`
// reads, samples, clamps and validates them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/ranges/clamp.hpp"
#include "smplsynth/ranges/sampler.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::python {
namespace {

// Poses clamped between two looks for Ctrl-C.
constexpr std::int64_t kPosesPerBlock = 65536;

// `ranges validate`'s report as data: ok (valid, warnings counting as errors when strict), the
// counts, and every finding in file order.
py::dict report_of(const ranges::Validation& validation, bool strict) {
  py::list findings;
  for (const ranges::Finding& f : validation.findings)
    findings.append(py::dict(py::arg("severity") = std::string(ranges::to_string(f.severity)),
                             py::arg("where") = text_of(f.where),
                             py::arg("message") = text_of(f.message),
                             py::arg("text") = text_of(ranges::to_string(f))));
  return py::dict(py::arg("ok") = validation.ok(strict),
                  py::arg("errors") = validation.count(ranges::Finding::Severity::kError),
                  py::arg("warnings") = validation.count(ranges::Finding::Severity::kWarning),
                  py::arg("findings") = findings);
}

// The table for the joints of `model` (a model file; None: the default body).
ranges::RangeTable load_range_table(const std::filesystem::path& table,
                                    const std::optional<std::filesystem::path>& model) {
  return run_released("RangeTable", "reading the table", [&] {
    const body::Model posed = body::load_model_argument(model ? model->string() : "");
    return ranges::resolve_table(ranges::load_table(table), posed.arrays().joint_names,
                                 posed.source())
        .table;
  });
}

py::dict stats_of(const ranges::ClampStats& stats) {
  return py::dict(py::arg("poses") = stats.poses, py::arg("poses_changed") = stats.poses_changed,
                  py::arg("components_changed") = stats.components_changed,
                  py::arg("max_change") = stats.max_change,
                  py::arg("mean_change") = stats.mean_change);
}

class PyRangeTable {
 public:
  PyRangeTable(const std::filesystem::path& table,
               const std::optional<std::filesystem::path>& model)
      : sampler_(load_range_table(table, model)) {}

  const ranges::RangeTable& table() const { return sampler_.table(); }

  // Draws 0..n−1 of (seed, stream), as `ranges sample` writes them.
  py::tuple sample(std::int64_t n, std::uint64_t seed, std::uint64_t stream) const {
    if (n < 1) fail("n", "expected at least 1, got " + std::to_string(n));
    ranges::SampledBodies bodies =
        run_released("RangeTable.sample", "drawing " + std::to_string(n) + " bodies",
                     [&] { return ranges::sample_bodies(sampler_, seed, stream, n); });
    const py::ssize_t K = bodies.betas.cols();
    auto [owner, drawn] = own(std::move(bodies));
    return py::make_tuple(array_over(drawn->betas.data(), {n, K}, owner),
                          array_over(drawn->pose.data(), {n, pose_size()}, owner));
  }

  py::ssize_t pose_size() const { return 3 * py::ssize_t{table().joint_count()}; }

  // A clamped copy of `pose`, (3J,) or (N, 3J); with the statistics when asked.
  py::object clamp(const py::handle& pose, bool return_stats) const {
    const py::ssize_t P = pose_size();
    const FloatArray given = float_array(pose, "pose");
    if (given.ndim() == 1)
      check_shape(given, "pose", {{P, ""}});
    else
      check_shape(given, "pose", {{-1, "N"}, {P, ""}});
    check_finite(given, "pose");
    py::array_t<float> clamped(
        std::vector<py::ssize_t>(given.shape(), given.shape() + given.ndim()), given.data());
    ranges::ClampStats stats;
    float* values = clamped.mutable_data();
    const std::int64_t N = clamped.size() / P;
    run_in_blocks("RangeTable.clamp", "clamping " + std::to_string(N) + " poses", N, kPosesPerBlock,
                  [&](std::int64_t first, std::int64_t count) {
                    for (std::int64_t k = first; k < first + count; ++k)
                      ranges::clamp_pose(
                          table(),
                          std::span<float>(values + k * P, std::size_t(P)),
                          stats);
                  });
    if (return_stats) return py::make_tuple(clamped, stats_of(stats));
    return clamped;
  }

  // (J, 3, 2) float64: [lo, hi] of each joint and axis, radians.
  py::array_t<double> bounds() const {
    const int J = table().joint_count();
    py::array_t<double> out({py::ssize_t{J}, py::ssize_t{3}, py::ssize_t{2}});
    auto view = out.mutable_unchecked<3>();
    for (int j = 0; j < J; ++j)
      for (int a = 0; a < 3; ++a) {
        view(j, a, 0) = table().bounds[j][a].lo;
        view(j, a, 1) = table().bounds[j][a].hi;
      }
    return out;
  }

  py::dict validate(bool strict) const {
    return report_of(
        run_released(
            "RangeTable.validate", "validating the table",
            [&] { return ranges::validate_table_text(table().text, table().source.string()); }),
        strict);
  }

 private:
  ranges::Sampler sampler_;
};

}  // namespace

void bind_ranges(py::module_& m) {
  py::class_<PyRangeTable>(m, "RangeTable", R"(A pose-range table (docs/ranges.md).

RangeTable(table, model=None): a TOML file, or the name of a shipped table ("npt-code",
"npt-table5", ...), as every `smplsynth` command takes it, for the joints of `model` (a model
file; None: the default body, SMPL's 24 joints). A table with errors raises smplsynth.Error with
the first ("file:line:column: message"); validate_table() reports them all.)")
      .def(py::init<const std::filesystem::path&, const std::optional<std::filesystem::path>&>(),
           py::arg("table"), py::arg("model") = py::none())
      .def("sample", &PyRangeTable::sample, py::arg("n"), py::arg("seed") = 0,
           py::arg("stream") = 0,
           R"((betas (n, K) float32, pose (n, 3J) float32 axis-angle radians): draws 0..n-1 of
(seed, stream), bit for bit what `smplsynth ranges sample` writes.)")
      .def("clamp", &PyRangeTable::clamp, py::arg("pose"), py::arg("return_stats") = false,
           R"(pose (3J,) or (N, 3J) axis-angle radians projected into the table (a new float32
array; `smplsynth ranges clamp`). With return_stats, (clamped, stats): poses, poses_changed,
components_changed, max_change and mean_change (radians).)")
      .def("validate", &PyRangeTable::validate, py::arg("strict") = false,
           "`smplsynth ranges validate`'s report of this table as a dict (see validate_table)")
      .def_property_readonly("name", [](const PyRangeTable& t) { return t.table().name; })
      .def_property_readonly("description",
                             [](const PyRangeTable& t) { return t.table().description; })
      .def_property_readonly("source", [](const PyRangeTable& t) { return t.table().source; })
      .def_property_readonly(
          "text", [](const PyRangeTable& t) { return t.table().text; }, "the file's TOML text")
      .def_property_readonly("num_betas",
                             [](const PyRangeTable& t) { return t.table().betas.count; })
      .def_property_readonly("bounds", &PyRangeTable::bounds,
                             "(J, 3, 2) float64 [lo, hi] per joint and axis, radians")
      .def_property_readonly(
          "joints", [](const PyRangeTable& t) { return t.table().joints; },
          "the J joint names the bounds and poses follow (the model's)");

  m.def(
      "validate_table",
      [](const std::filesystem::path& table, bool strict) {
        return report_of(run_released("validate_table", "validating the table",
                                      [&] { return ranges::validate_table_file(table); }),
                         strict);
      },
      py::arg("table"), py::arg("strict") = false,
      R"(`smplsynth ranges validate TABLE [--strict]` as data, without raising for an invalid
table: {"ok", "errors", "warnings", "findings": [{"severity", "where", "message", "text"}]}.)");
}

}  // namespace smplsynth::python
