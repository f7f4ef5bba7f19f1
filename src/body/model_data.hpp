// What a Model holds beyond its arrays: the layouts the forward pass runs on.
#pragma once

#include <string>

#include "blend_basis.hpp"
#include "skinning.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/core/aligned_buffer.hpp"

namespace smplsynth::body::detail {

struct ModelData {
  ModelArrays arrays;
  std::string source;
  bool has_pose_blend = false;

  BlendBasis shape_basis;       // shapedirs, 3V×D with D = K
  BlendBasis pose_basis;        // posedirs, 3V×D with D = P = 9(J−1); empty without pose blend
  AlignedFloats template_flat;  // v_template as 3V floats, zero-padded to the tile length

  SkinningWeights skinning;  // weights in the skinning kernel's layouts
};

}  // namespace smplsynth::body::detail
