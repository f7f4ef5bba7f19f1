// libFuzzer target: the restricted unpickler with the SMPL policy, then the numpy/chumpy/scipy
// decoders on every value of a root dict (what a .pkl model loader does), and the reader of SMAL's
// data file (body/smal_data.hpp) on the same bytes.
//
// Contract under test (pickle.hpp, numpy_pickle.hpp): any input either decodes or throws
// smplsynth::Error; nothing else may escape (std::out_of_range from PickleGraph::at would mean a
// dangling ref, std::bad_alloc an unbounded allocation: both are bugs and must crash here).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "smplsynth/body/smal_data.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/numpy_pickle.hpp"
#include "smplsynth/io/pickle.hpp"

namespace {

using namespace smplsynth::io;

void use_array(const NdArray& array, const std::string& where) {
  if (array.element_count() < 0) std::abort();
  (void)to_c_order<double>(array, where);
}

void decode_value(const PickleGraph& graph, PickleRef ref, const std::string& where) {
  try {
    if (const auto array = decode_ndarray(graph, ref, where)) {
      use_array(*array, where);
    } else if (const auto sparse = decode_sparse(graph, ref, where)) {
      use_array(sparse->data, where);
      use_array(sparse->indices, where);
      use_array(sparse->indptr, where);
    }
  } catch (const smplsynth::Error&) {
    // One malformed value must not hide the others: keep decoding.
  }
}

const UnpicklePolicy& policy() {
  static const UnpicklePolicy smpl = smpl_pickle_policy();
  return smpl;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const PickleGraph graph = unpickle(bytes, policy(), "fuzz.pkl");
    const PickleRef root = graph.root();
    decode_value(graph, root, "fuzz.pkl");
    const PickleObject& object = graph.at(root);
    if (object.kind == PickleKind::kDict) {
      for (const std::string& key : graph.string_keys(root))
        (void)graph.find(root, key);
      for (std::size_t i = 0; i + 1 < object.items.size(); i += 2) {
        const auto key = graph.string_value(object.items[i]);
        decode_value(graph, object.items[i + 1], "fuzz.pkl: " + std::string(key.value_or("?")));
      }
    }
  } catch (const smplsynth::Error&) {
  }
  try {
    const smplsynth::body::AnimalIdentities toys = smplsynth::body::parse_smal_data(bytes, "fuzz.pkl");
    if (toys.toys_betas.rows() < 1 || toys.cluster_means.cols() != toys.toys_betas.cols()) std::abort();
  } catch (const smplsynth::Error&) {
  }
  return 0;
}
