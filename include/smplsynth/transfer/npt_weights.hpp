// The parameters of the NPT pose-transfer network (Wang et al. 2020; seed Tables 1–3,
// docs/design.md §5), under the official PyTorch names, with widths taken from the tensors' shapes.
//
// State_dict keys (C = channels of a decoder block; every convolution has .weight and .bias):
//   encoder.conv1/2/3                            Conv1d 3 → E1 → E2 → E3     (full: 64, 128, 1024)
//   decoder.conv1                                Conv1d E3+3 → D1            (full: 1027)
//   decoder.conv2, decoder.conv3, decoder.conv4  Conv1d D1 → D2 → D3 → 3     (full: 513, 256)
//   decoder.spadain_block{1,2,3}.conv1/conv2/conv_res                  Conv1d C → C
//   decoder.spadain_block{1,2,3}.spadain1/spadain2/spadain_res.conv_weight/conv_bias   Conv1d 3 → C
// PyTorch stores a Conv1d weight as (Cout, Cin, 1). The instance norms have no parameters.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "smplsynth/body/model.hpp"
#include "smplsynth/io/state_dict.hpp"

namespace smplsynth::transfer {

// A 1×1 convolution: y_v = weight · x_v + bias for every vertex v.
struct Conv1x1 {
  RowMatrixXf weight;        // Cout×Cin
  Eigen::VectorXf bias;      // Cout
};

// SPAdaIN(x, id) = γ(id) ⊙ IN(x) + β(id) (seed Table 2); γ and β map the identity's 3 coordinates
// to C channels. Official names: conv_weight (γ) and conv_bias (β).
struct SpadainWeights {
  Conv1x1 gamma;  // conv_weight: C×3
  Conv1x1 beta;   // conv_bias:   C×3
};

// One SPAdaIN residual block (seed Table 1): spadain1 → relu → conv1 → spadain2 → relu → conv2,
// plus spadain_res → relu → conv_res, added.
struct ResBlockWeights {
  SpadainWeights spadain1, spadain2, spadain_res;
  Conv1x1 conv1, conv2, conv_res;  // C×C
};

// The channel counts, as read from the tensors' shapes.
struct NptWidths {
  std::array<int, 3> encoder{64, 128, 1024};   // E1, E2, E3: encoder.conv1..3 outputs
  std::array<int, 3> decoder{1027, 513, 256};  // D1, D2, D3: decoder.conv1..3 outputs (blocks' C)
  // "encoder 3→64→128→1024, decoder 1027→1027→513→256→3".
  std::string to_string() const;
  bool operator==(const NptWidths&) const = default;
};

struct NptWeights {
  std::array<Conv1x1, 3> encoder;         // encoder.conv1..3
  std::array<Conv1x1, 4> decoder;         // decoder.conv1..4
  std::array<ResBlockWeights, 3> blocks;  // decoder.spadain_block1..3

  NptWidths widths() const;
  std::int64_t parameter_count() const;  // 6,054,941 at full width
};

// The parameters in a state_dict. Widths come from encoder.conv1..3 and decoder.conv1..3; every
// other tensor must have the shape they imply. The dict must hold exactly the network's keys
// (a common "module." prefix, from torch.nn.DataParallel, is dropped first), all float32.
// Errors name `where` and the key:
//   "ckpt.model: missing key 'decoder.conv4.bias' (expected shape (3,))"
//   "ckpt.model: decoder.conv2.weight: expected shape (513,1027,1), got (512,1027,1)"
//   "ckpt.model: encoder.conv1.weight: expected float32, got float64"
//   "ckpt.model: unexpected key 'fc.weight': not a parameter of the NPT network"
NptWeights npt_weights_from_state_dict(const io::StateDict& dict, std::string_view where);

// The inverse: every parameter under its official key, in PyTorch's module order.
io::StateDict to_state_dict(const NptWeights& weights);

// Random weights of the given widths: every parameter N(0, 0.02²), as the authors initialise
// convolutions for training. Deterministic in `seed`. For benchmarks and tests.
NptWeights random_npt_weights(const NptWidths& widths, std::uint64_t seed);

}  // namespace smplsynth::transfer
