// The SMPL family's layouts: for each published model (SMPL, SMPL+H, SMPL-X, MANO, SMAL), the
// sizes of its arrays and its kinematic tree — joint names in file order and parents. The model
// files carry the tree (kintree_table) but not the names; these tables name the joints of an
// official file and let range tables, renderers and smplx-style arguments address joints by name.
// Sources: docs/design.md §4 (SMPL), smplx's joint_names.py (SMPL+H, SMPL-X, MANO), SMALify's
// name2id33 and SMAL's kintree (SMAL).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::body {

enum class ModelFamily { kSmpl, kSmplh, kSmplx, kMano, kSmal };
inline constexpr std::array<NamedValue<ModelFamily>, 5> kModelFamilyNames{
    {{ModelFamily::kSmpl, "smpl"},
     {ModelFamily::kSmplh, "smplh"},
     {ModelFamily::kSmplx, "smplx"},
     {ModelFamily::kMano, "mano"},
     {ModelFamily::kSmal, "smal"}}};
inline std::string_view to_string(ModelFamily family) { return name_of(kModelFamilyNames, family); }

// One family's published layout. Symbols as in model.hpp: V, F, J, K, P = 9(J−1).
struct FamilyLayout {
  ModelFamily family;
  std::string_view title;     // "SMPL+H", for people
  int vertices;               // V
  int faces;                  // F
  int joints;                 // J
  int shape;                  // K of the official file's shapedirs (shape part only)
  int expression;             // expression components after the shape part (SMPL-X), else 0
  std::span<const std::string> joint_names;  // J, file order, root first
  std::span<const int> parents;              // J; −1 for the root, parents[j] < j
};

const FamilyLayout& family_layout(ModelFamily family);
std::span<const FamilyLayout> family_layouts();  // all five, in the order of ModelFamily

// The family whose kinematic tree (joint count and parents) this is; nullopt when none matches
// (a custom model). SMPL+H and SMPL-X are told apart by J (52, 55); MANO by J = 16.
std::optional<ModelFamily> family_of_tree(std::span<const int> parents);

// Every joint name of the five trees, each once, in family order (SMPL's first): the names a
// range table may use.
std::span<const std::string> family_joint_names();

// How a model's body lies along its axes: the axis (0 x, 1 y, 2 z) it faces along, the one to its
// left and the one up, each in its positive direction.
struct BodyAxes {
  int forward, left, up;
  bool operator==(const BodyAxes&) const = default;
};
inline constexpr BodyAxes kSmplAxes{2, 0, 1};  // SMPL's: faces +z, left +x, y up (design.md §3)
inline constexpr BodyAxes kSmalAxes{0, 1, 2};  // SMAL's: head at +x, left +y, z up
// SMAL's axes for kSmal; SMPL's for the other families and for a custom model (nullopt).
BodyAxes body_axes(std::optional<ModelFamily> family);

// SMPL-X v1.0's shapedirs columns: 10 shape, then 10 expression (v1.1 has 300 + 100).
inline constexpr int kSmplxV10ShapeColumns = 20;

// E, the expression components among a model's K shapedirs columns, split as smplx splits them:
// an SMPL-X file of more than 300 columns has 300 shape ones, then K − 300 expression (v1.1: 400);
// v1.0's 20 are 10 + 10. 0 for every other family and K.
int expression_count_of(std::optional<ModelFamily> family, int shape_columns);

}  // namespace smplsynth::body
