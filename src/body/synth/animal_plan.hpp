// The default animal's blueprint: SMAL's 33-joint quadruped skeleton (family.hpp's
// family_layout(ModelFamily::kSmal)) and the primitives of its skin, as functions of sixteen
// shape parameters, with the five SMAL families (cats, dogs, horses, cows, hippos) as points of
// that space. Axes: x forward (the head at +x), y to the animal's left (SMAL's lateral axis), z up;
// the root joint at the origin (docs/default-animal.md).
#pragma once

#include <array>

#include "body_plan.hpp"

namespace smplsynth::body::synth {

inline constexpr int kAnimalShapeParameters = 16;

// One unit of each parameter is about one standard deviation across the five families
// (docs/default-animal.md lists what each does and by how much).
enum AnimalParameter {
  kAnimalSize,
  kLegLength,
  kBodyLength,
  kGirth,
  kBodyWidth,
  kLegThickness,
  kAnimalNeckLength,
  kNeckThickness,
  kNeckRaise,
  kAnimalHeadSize,
  kSnoutLength,
  kTailLength,
  kTailThickness,
  kFrontHindRatio,
  kChestDepth,
  kPawSize,
};

using AnimalShape = std::array<double, kAnimalShapeParameters>;

// SMAL's families, in the order of its cluster_means: 0 cats, 1 dogs, 2 horses, 3 cows, 4 hippos.
inline constexpr int kAnimalFamilies = 5;

// The centre of each family in the parameter space (units as above).
const std::array<AnimalShape, kAnimalFamilies>& animal_family_means();

// The default animal's blueprint at the given shape parameters (33 joints in SMAL's order).
BodyPlan build_animal_plan(const AnimalShape& shape);

}  // namespace smplsynth::body::synth
