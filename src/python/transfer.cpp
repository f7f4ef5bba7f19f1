// smplsynth.Transfer and smplsynth.pmd: the NPT network as `smplsynth transfer` runs it, and the
// metric `smplsynth check` reports.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <mutex>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/transfer/metrics.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::python {
namespace {

// A mesh argument: (V, 3) for one, (B, V, 3) for a batch; its ndim says which.
FloatArray checked_meshes(const py::handle& value, std::string_view name) {
  const FloatArray array = float_array(value, name);
  if (array.ndim() == 2)
    check_shape(array, name, {{-1, "V"}, {3, ""}});
  else
    check_shape(array, name, {{-1, "B"}, {-1, "V"}, {3, ""}});
  check_finite(array, name);
  return array;
}

transfer::NptNetwork load_network(const std::filesystem::path& weights,
                                  const std::string& variant) {
  const transfer::NptVariant parsed = transfer::parse_npt_variant(variant, "variant");
  return run_released("Transfer", "loading the weights", [&] {
    return transfer::NptNetwork(transfer::load_npt_weights(weights), parsed);
  });
}

class PyTransfer {
 public:
  PyTransfer(const std::filesystem::path& weights, const std::string& variant)
      : network_(load_network(weights, variant)) {}

  // The identity in the pose: (V, 3) for one pair, (B, V, 3) for B pairs.
  py::array_t<float> run(const py::handle& identity, const py::handle& pose) {
    const FloatArray identities = checked_meshes(identity, "identity");
    const FloatArray poses = checked_meshes(pose, "pose");
    if (identities.ndim() != poses.ndim() ||
        (identities.ndim() == 3 && identities.shape(0) != poses.shape(0)))
      fail("pose", "expected as many meshes as identity " + shape_string(identities) + ", got " +
                       shape_string(poses));
    const bool single = identities.ndim() == 2;
    // One pair is a batch of one: the network's rows are meshes of (x,y,z) triples.
    const py::ssize_t B = single ? 1 : identities.shape(0);
    const py::ssize_t V = identities.shape(identities.ndim() - 2);
    const Eigen::Map<const RowMatrixXf> identity_rows(identities.data(), B, 3 * V);
    const Eigen::Map<const RowMatrixXf> pose_rows(poses.data(), B,
                                                  3 * poses.shape(poses.ndim() - 2));
    auto [owner, result] = own(transferred(identity_rows, pose_rows));
    if (single) return array_over(result->data(), {V, 3}, owner);
    return array_over(result->data(), {B, V, 3}, owner);
  }

  const transfer::NptNetwork& network() const { return network_; }

 private:
  // The network over the pairs one at a time (up to 0.2 s each at the default body's size on 2
  // cores), with Ctrl-C seen between them; one pair at a time across callers, since the network
  // keeps scratch.
  RowMatrixXf transferred(const Eigen::Ref<const RowMatrixXf>& identities,
                          const Eigen::Ref<const RowMatrixXf>& poses) {
    const std::int64_t B = identities.rows();
    RowMatrixXf out, pair;
    run_in_blocks("Transfer.run", "transferring " + std::to_string(B) + " pairs", B, 1,
                  [&](std::int64_t first, std::int64_t count) {
                    const std::lock_guard lock(mutex_);
                    if (count == B) return network_.run(identities, poses, out);
                    network_.run(identities.middleRows(first, count),
                                 poses.middleRows(first, count), pair);
                    if (first == 0) out.resize(B, pair.cols());
                    out.middleRows(first, count) = pair;
                  });
    return out;
  }

  transfer::NptNetwork network_;
  std::mutex mutex_;  // the network keeps scratch buffers: one call at a time
};

// PMD of one pair (a float) or of B pairs ((B,) float64), m².
py::object pmd_of(const py::handle& prediction, const py::handle& target) {
  const FloatArray predicted = checked_meshes(prediction, "prediction");
  const FloatArray truth = checked_meshes(target, "target");
  if (shape_string(predicted) != shape_string(truth))
    fail("target", "expected the prediction's shape " + shape_string(predicted) + ", got " +
                       shape_string(truth));
  // Both as B rows of (x,y,z) triples, one pair being a batch of one.
  const bool single = predicted.ndim() == 2;
  const py::ssize_t B = single ? 1 : predicted.shape(0), V = predicted.shape(predicted.ndim() - 2);
  const std::vector<double> values =
      run_released("pmd", "measuring " + std::to_string(B) + " pairs", [&] {
        return transfer::pmd_per_row(Eigen::Map<const RowMatrixXf>(predicted.data(), B, 3 * V),
                                     Eigen::Map<const RowMatrixXf>(truth.data(), B, 3 * V));
      });
  if (single) return py::float_(values.front());
  return py::array_t<double>(B, values.data());
}

}  // namespace

void bind_transfer(py::module_& m) {
  py::class_<PyTransfer>(m, "Transfer", R"(The NPT pose-transfer network (docs/transfer.md).

Transfer(weights, variant="original"): weights as `smplsynth transfer --weights` reads them (a
PyTorch checkpoint, legacy or zip, or smplsynth HDF5 weights); variant "original" or "maxpool".)")
      .def(py::init<const std::filesystem::path&, const std::string&>(), py::arg("weights"),
           py::arg("variant") = std::string(transfer::to_string(transfer::NptVariant::kOriginal)))
      .def("run", &PyTransfer::run, py::arg("identity"), py::arg("pose"),
           R"(The identity's body in the pose mesh's pose, as `smplsynth transfer` computes it.

identity  (V, 3) or (B, V, 3) metres
pose      (Vp, 3) or (B, Vp, 3) metres; Vp = V for the original variant
returns   (V, 3) or (B, V, 3) float32 metres, identity vertex order)")
      .def_property_readonly("variant", [](const PyTransfer& t) {
        return std::string(transfer::to_string(t.network().variant()));
      });

  m.def("pmd", &pmd_of, py::arg("prediction"), py::arg("target"),
        R"(NPT's point-wise mesh distance as `smplsynth check` reports it: the mean over vertices
and coordinates of (prediction - target)^2, each mesh centred on its own bounding box, in m^2
(papers print it x 10^4). (V, 3) pairs give a float, (B, V, 3) batches a (B,) float64 array.)");
}

}  // namespace smplsynth::python
