#include "smplsynth/transfer/npt_network.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "norm_passes.hpp"
#include "packed_gemm.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/simd.hpp"

namespace smplsynth::transfer {
namespace {

using detail::IdentityRows;
using detail::Modulation;
using detail::PackedMatrix;

using simd::padded;

std::vector<Modulation> modulations(const SpadainWeights& unit) {
  std::vector<Modulation> out(unit.gamma.weight.rows());
  for (std::size_t c = 0; c < out.size(); ++c) {
    const auto row = static_cast<Eigen::Index>(c);
    for (int k = 0; k < 3; ++k) {
      out[c].gamma[k] = unit.gamma.weight(row, k);
      out[c].beta[k] = unit.beta.weight(row, k);
    }
    out[c].gamma[3] = unit.gamma.bias[row];
    out[c].beta[3] = unit.beta.bias[row];
  }
  return out;
}

// One SPAdaIN block, with the convolution that follows it folded into its two output branches:
//   next · (conv2·h + b2 + conv_res·r + b_res) + b_next
//     = [next·conv2 | next·conv_res] · [h; r] + next·(b2 + b_res) + b_next,
// one product of depth 2C instead of two of C×C and one of C_next×C (exact in real arithmetic;
// the folded matrix is formed in double).
struct Block {
  int channels = 0;
  bool normalize = true;
  std::vector<Modulation> spadain1, spadain2, spadain_res;
  PackedMatrix conv1;   // C × C
  PackedMatrix folded;  // C_next × 2C

  Block(const ResBlockWeights& w, const Conv1x1& next, bool normalize_)
      : channels(static_cast<int>(w.conv1.weight.rows())),
        normalize(normalize_),
        spadain1(modulations(w.spadain1)),
        spadain2(modulations(w.spadain2)),
        spadain_res(modulations(w.spadain_res)),
        conv1(w.conv1.weight, w.conv1.bias) {
    const Eigen::MatrixXd n = next.weight.cast<double>();
    Eigen::MatrixXd both(channels, 2 * channels);
    both << w.conv2.weight.cast<double>(), w.conv_res.weight.cast<double>();
    const RowMatrixXf weight = (n * both).cast<float>();
    const Eigen::VectorXf bias =
        (n * (w.conv2.bias.cast<double>() + w.conv_res.bias.cast<double>()) +
         next.bias.cast<double>())
            .cast<float>();
    folded = PackedMatrix(weight, bias);
  }
};

// The bounding-box centre of V×3 vertices given as 3V interleaved floats.
Eigen::Vector3f bbox_centre(const float* xyz, int count) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = -lo;
  for (int v = 0; v < count; ++v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz[3 * v + k]);
      hi[k] = std::max(hi[k], xyz[3 * v + k]);
    }
  return (lo + hi) / 2;
}

// Centred coordinates as 3 rows of `count` floats at stride ld, zero padding.
void centred_rows(const float* xyz, int count, const Eigen::Vector3f& centre, float* rows,
                  std::ptrdiff_t ld) {
  std::fill(rows, rows + 3 * ld, 0.0f);
  for (int v = 0; v < count; ++v)
    for (int k = 0; k < 3; ++k)
      rows[k * ld + v] = xyz[3 * v + k] - centre[k];
}

void check_meshes(const Eigen::Ref<const RowMatrixXf>& identity,
                  const Eigen::Ref<const RowMatrixXf>& pose, NptVariant variant) {
  const auto check = [](const Eigen::Ref<const RowMatrixXf>& m, const char* what) {
    if (m.cols() % 3 != 0 || m.cols() == 0)
      fail(what, "expected B×3V coordinates (V ≥ 1), got " + std::to_string(m.cols()) + " columns");
    for (Eigen::Index b = 0; b < m.rows(); ++b)
      for (Eigen::Index i = 0; i < m.cols(); ++i)
        if (!std::isfinite(m(b, i)))
          fail(what, "pair " + std::to_string(b) + ": vertex " + std::to_string(i / 3) +
                         " has a non-finite coordinate");
  };
  check(identity, "identity");
  check(pose, "pose");
  if (identity.rows() != pose.rows())
    fail("transfer", std::to_string(identity.rows()) + " identity meshes but " +
                         std::to_string(pose.rows()) + " pose meshes");
  if (variant == NptVariant::kOriginal && identity.cols() != pose.cols())
    fail("transfer",
         "the original variant needs identity and pose meshes with the same vertex "
         "count (identity " +
             std::to_string(identity.cols() / 3) + ", pose " + std::to_string(pose.cols() / 3) +
             "); `variant` maxpool accepts different counts");
}

}  // namespace

struct NptNetwork::Impl {
  NptVariant variant;
  NptWidths widths;
  std::array<PackedMatrix, 3> encoder;
  PackedMatrix decoder1;  // original: D1 × (E3 + 3), on [pose features; identity coordinates]
  // Max-pool variant: decoder.conv1 split into its pose part (applied once to the pooled
  // feature) and its identity part (D1×3, applied per vertex).
  RowMatrixXf decoder1_pose;
  Eigen::VectorXf decoder1_bias;
  std::vector<float> decoder1_identity;
  std::vector<Block> blocks;

  // Scratch, reused: rows of padded(V) or padded(Vp) floats.
  AlignedFloats identity_rows, pose_rows, encoded1, encoded2, x, a, s;
  std::vector<float> pooled, base;
  detail::GemmScratch gemm;

  Impl(const NptWeights& w, NptVariant variant_) : variant(variant_), widths(w.widths()) {
    for (int i = 0; i < 3; ++i)
      encoder[i] = PackedMatrix(w.encoder[i].weight, w.encoder[i].bias);
    if (variant == NptVariant::kOriginal) {
      decoder1 = PackedMatrix(w.decoder[0].weight, w.decoder[0].bias);
    } else {
      const int e3 = widths.encoder[2];
      decoder1_pose = w.decoder[0].weight.leftCols(e3);
      decoder1_bias = w.decoder[0].bias;
      const RowMatrixXf identity_part = w.decoder[0].weight.rightCols(3);
      decoder1_identity.assign(identity_part.data(), identity_part.data() + identity_part.size());
    }
    for (int b = 0; b < 3; ++b)
      blocks.emplace_back(w.blocks[b], w.decoder[b + 1],
                          !(variant == NptVariant::kMaxPool && b == 0));
  }

  // One pair: identity V×3 and pose Vp×3 as interleaved floats → out V×3 interleaved.
  void run_pair(const float* identity, int V, const float* pose, int Vp, float* out) {
    const std::ptrdiff_t ld = padded(V), ldp = padded(Vp);
    const auto [e1, e2, e3] = widths.encoder;
    const int d1 = widths.decoder[0];
    const int widest = std::max({e3 + 3, d1, widths.decoder[1], widths.decoder[2]});
    identity_rows.resize(3 * ld);
    pose_rows.resize(3 * ldp);
    encoded1.resize(e1 * ldp);
    encoded2.resize(e2 * ldp);
    x.resize(widest * ld);
    a.resize(std::max(widest * ld, (e3 + 3) * ldp));
    s.resize(std::max(2 * widest * ld, e3 * ldp));

    // 1. Centre both meshes (bounding boxes), as channel rows.
    const Eigen::Vector3f centre = bbox_centre(identity, V);
    centred_rows(identity, V, centre, identity_rows.data(), ld);
    centred_rows(pose, Vp, bbox_centre(pose, Vp), pose_rows.data(), ldp);
    const IdentityRows id{identity_rows.data(), identity_rows.data() + ld,
                          identity_rows.data() + 2 * ld, V};

    // 2. Encoder: conv → IN → ReLU, three times.
    encoder[0].multiply(pose_rows.data(), ldp, Vp, encoded1.data(), ldp, gemm);
    detail::instance_norm_relu(encoded1.data(), ldp, e1, Vp);
    encoder[1].multiply(encoded1.data(), ldp, Vp, encoded2.data(), ldp, gemm);
    detail::instance_norm_relu(encoded2.data(), ldp, e2, Vp);

    // 3.–4. Concatenation and decoder.conv1 → x (D1 × V).
    if (variant == NptVariant::kOriginal) {
      encoder[2].multiply(encoded2.data(), ldp, Vp, a.data(), ld, gemm);
      detail::instance_norm_relu(a.data(), ld, e3, V);
      std::copy(identity_rows.data(), identity_rows.data() + 3 * ld, a.data() + e3 * ld);
      decoder1.multiply(a.data(), ld, V, x.data(), ld, gemm);
    } else {
      encoder[2].multiply(encoded2.data(), ldp, Vp, s.data(), ldp, gemm);
      pooled.resize(e3);
      detail::instance_norm_relu_max(s.data(), ldp, e3, Vp, pooled.data());
      base.resize(d1);
      Eigen::Map<Eigen::VectorXf>(base.data(), d1) =
          decoder1_pose * Eigen::Map<const Eigen::VectorXf>(pooled.data(), e3) + decoder1_bias;
      detail::affine_in_identity(base.data(), decoder1_identity.data(), id, d1, x.data(), ld);
    }

    // 5. The three blocks, each ending in the next convolution (folded): x ← block(x).
    for (Block& block : blocks) {
      const int C = block.channels;
      float* first = a.data();
      float* middle = s.data();             // top half of [h; r]
      float* residual = s.data() + C * ld;  // bottom half
      detail::spadain_relu_pair(x.data(), ld, C, id, block.spadain1.data(),
                                block.spadain_res.data(), block.normalize, first, residual);
      block.conv1.multiply(first, ld, V, middle, ld, gemm);
      detail::spadain_relu(middle, ld, C, id, block.spadain2.data(), block.normalize);
      block.folded.multiply(s.data(), ld, V, x.data(), ld, gemm);
    }

    // 6. 2·tanh, back to the identity's place, vertex-major.
    for (int v = 0; v < V; ++v)
      for (int k = 0; k < 3; ++k)
        out[3 * v + k] = 2.0f * std::tanh(x.data()[k * ld + v]) + centre[k];
  }
};

NptNetwork::NptNetwork(const NptWeights& weights, NptVariant variant)
    : impl_(std::make_unique<Impl>(weights, variant)) {}
NptNetwork::~NptNetwork() = default;
NptNetwork::NptNetwork(NptNetwork&&) noexcept = default;
NptNetwork& NptNetwork::operator=(NptNetwork&&) noexcept = default;

NptVariant NptNetwork::variant() const {
  return impl_->variant;
}
const NptWidths& NptNetwork::widths() const {
  return impl_->widths;
}

void NptNetwork::run(const Eigen::Ref<const RowMatrixXf>& identity,
                     const Eigen::Ref<const RowMatrixXf>& pose, RowMatrixXf& out) {
  check_meshes(identity, pose, impl_->variant);
  const int V = static_cast<int>(identity.cols() / 3), Vp = static_cast<int>(pose.cols() / 3);
  out.resize(identity.rows(), identity.cols());
  // A Ref to a row-major matrix has contiguous rows: each pair is read where it lies.
  for (Eigen::Index b = 0; b < identity.rows(); ++b)
    impl_->run_pair(identity.row(b).data(), V, pose.row(b).data(), Vp, out.row(b).data());
}

RowMatrixXf NptNetwork::transfer(const Eigen::Ref<const RowMatrixXf>& identity,
                                 const Eigen::Ref<const RowMatrixXf>& pose) {
  if (identity.cols() != 3 || pose.cols() != 3)
    fail("transfer", "expected V×3 vertex arrays, got " + std::to_string(identity.cols()) +
                         " and " + std::to_string(pose.cols()) + " columns");
  // V×3 row-major is already the 1×3V row that run() takes: only the shape changes.
  RowMatrixXf identity_flat = identity, pose_flat = pose;
  identity_flat.resize(1, identity.size());
  pose_flat.resize(1, pose.size());
  RowMatrixXf out;
  run(identity_flat, pose_flat, out);
  out.resize(identity.rows(), 3);
  return out;
}

}  // namespace smplsynth::transfer
