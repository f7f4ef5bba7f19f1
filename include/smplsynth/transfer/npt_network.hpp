// The NPT pose-transfer network (Wang et al., CVPR 2020): given an identity mesh and a pose mesh,
// the identity's body in the pose mesh's pose. Inference only, float32, on the CPU.
//
// Architecture (seed Tables 1–3 with the released code's details, docs/design.md §5). Symbols: B
// pairs, V identity vertices, Vp pose vertices, C a block's channels.
//   1. Centre both meshes on their bounding-box centres (no scaling).
//   2. Encoder on the pose mesh: three 1×1 convolutions 3 → E1 → E2 → E3, each followed by
//      instance norm (eps 1e-5, no affine) and ReLU. Max-pool variant (seed C.2): the E3 features
//      are max-pooled over the pose mesh's vertices and repeated for every identity vertex.
//   3. Concatenate with the identity's centred coordinates: (E3 + 3) × V.
//   4. Decoder: conv1 → SPAdaIN block 1 → conv2 → block 2 → conv3 → block 3 → conv4 → 2·tanh.
//      A block (C channels): spadain1 → relu → conv1 → spadain2 → relu → conv2, plus
//      spadain_res → relu → conv_res, added; SPAdaIN(x, id) = γ(id) ⊙ IN(x) + β(id). In the
//      max-pool variant block 1's SPAdaIN units skip the instance norm.
//   5. Move the result back to the identity's bounding-box centre; rows in identity vertex order.
//
// How it runs: the 1×1 convolutions are matrix products over (C × V) blocks with an AVX-512
// kernel (src/transfer/packed_gemm.hpp); instance norm, SPAdaIN and ReLU are one pass per channel
// (norm_passes.hpp); each block's conv2 and conv_res are folded with the decoder convolution that
// follows them into one product (they are linear and nothing lies between), which removes a third
// of the arithmetic without changing the function. Buffers are reused across pairs and calls.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string_view>

#include "smplsynth/body/model.hpp"
#include "smplsynth/core/named_values.hpp"
#include "smplsynth/transfer/npt_weights.hpp"

namespace smplsynth::transfer {

enum class NptVariant {
  kOriginal,  // per-vertex pose features: V must equal Vp
  kMaxPool,   // seed C.2: a global pose feature; V and Vp may differ
};
inline constexpr std::array<NamedValue<NptVariant>, 2> kNptVariantNames{
    {{NptVariant::kOriginal, "original"}, {NptVariant::kMaxPool, "maxpool"}}};
inline std::string_view to_string(NptVariant variant) {
  return name_of(kNptVariantNames, variant);
}
// Error naming `field` for an unknown name, with a suggestion.
inline NptVariant parse_npt_variant(std::string_view name, std::string_view field) {
  return parse_named(kNptVariantNames, name, field);
}

// A network ready to run: weights packed and folded, scratch buffers kept between calls. Not
// thread-safe (one per thread); each call is itself parallel (OpenMP, the current thread count).
class NptNetwork {
 public:
  // The same weights serve both variants (the checkpoints have the same keys): say which.
  NptNetwork(const NptWeights& weights, NptVariant variant);
  ~NptNetwork();
  NptNetwork(NptNetwork&&) noexcept;
  NptNetwork& operator=(NptNetwork&&) noexcept;

  NptVariant variant() const;
  const NptWidths& widths() const;

  // B pairs in one call.
  //   identity: B×3V, metres; row b holds pair b's identity mesh as (x,y,z) triples
  //   pose:     B×3Vp, metres; the pose meshes, likewise (Vp = V for kOriginal)
  //   out:      resized to B×3V, metres; the identity in the pose, identity vertex order
  // Errors: non-finite coordinates, empty meshes, V ≠ Vp for kOriginal (names both counts).
  void run(const Eigen::Ref<const RowMatrixXf>& identity, const Eigen::Ref<const RowMatrixXf>& pose,
           RowMatrixXf& out);

  // One pair: identity V×3 and pose Vp×3, metres → V×3, metres.
  RowMatrixXf transfer(const Eigen::Ref<const RowMatrixXf>& identity,
                       const Eigen::Ref<const RowMatrixXf>& pose);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace smplsynth::transfer
