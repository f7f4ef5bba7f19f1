#include "smplsynth/body/family.hpp"

#include <algorithm>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {
namespace {

// SMPL's 22 body joints, shared by SMPL+H and SMPL-X (smplx's joint_names.py).
constexpr std::array<std::string_view, 22> kBodyJoints = {
    "pelvis",     "left_hip",    "right_hip",    "spine1",      "left_knee",     "right_knee",
    "spine2",     "left_ankle",  "right_ankle",  "spine3",      "left_foot",     "right_foot",
    "neck",       "left_collar", "right_collar", "head",        "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist",   "right_wrist"};
// The 15 joints of a hand, in MANO's order (each finger from the palm out).
constexpr std::array<std::string_view, 15> kHandJoints = {
    "index1", "index2", "index3", "middle1", "middle2", "middle3", "pinky1", "pinky2",
    "pinky3", "ring1",  "ring2",  "ring3",   "thumb1",  "thumb2",  "thumb3"};
// SMAL's 33 joints (SMALify's name2id33).
constexpr std::array<std::string_view, 33> kSmalJoints = {
    "root",      "pelvis0",   "spine",     "spine0",    "spine1",    "spine2",    "spine3",
    "LLeg1",     "LLeg2",     "LLeg3",     "LFoot",     "RLeg1",     "RLeg2",     "RLeg3",
    "RFoot",     "Neck",      "Head",      "LLegBack1", "LLegBack2", "LLegBack3", "LFootBack",
    "RLegBack1", "RLegBack2", "RLegBack3", "RFootBack", "Tail1",     "Tail2",     "Tail3",
    "Tail4",     "Tail5",     "Tail6",     "Tail7",     "Mouth"};

constexpr std::array<int, 24> kSmplParents = {-1, 0, 0,  0,  1,  2,  3,  4,  5,  6,  7,  8,
                                              9,  9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21};
constexpr std::array<int, 33> kSmalParents = {-1, 0,  1,  2,  3,  4,  5,  6,  7,  8,  9,
                                              6,  11, 12, 13, 6,  15, 0,  17, 18, 19, 0,
                                              21, 22, 23, 0,  25, 26, 27, 28, 29, 30, 16};

// A hand's parents: each finger's first joint hangs from the wrist, the others from the joint
// before. `first` is the hand's first finger joint in the model, `wrist` its wrist joint.
void append_hand(std::vector<std::string>& names, std::vector<int>& parents,
                 std::string_view prefix, int wrist) {
  const int first = static_cast<int>(names.size());
  for (int k = 0; k < 15; ++k) {
    names.push_back(std::string(prefix) + std::string(kHandJoints[k]));
    parents.push_back(k % 3 == 0 ? wrist : first + k - 1);
  }
}

struct Tree {
  std::vector<std::string> names;
  std::vector<int> parents;
};

Tree body_tree() {
  Tree tree;
  tree.names.assign(kBodyJoints.begin(), kBodyJoints.end());
  tree.parents.assign(kSmplParents.begin(), kSmplParents.begin() + 22);
  return tree;
}

Tree smpl_tree() {
  Tree tree = body_tree();
  tree.names.insert(tree.names.end(), {"left_hand", "right_hand"});
  tree.parents.insert(tree.parents.end(), {20, 21});
  return tree;
}

Tree smplh_tree() {
  Tree tree = body_tree();
  append_hand(tree.names, tree.parents, "left_", 20);
  append_hand(tree.names, tree.parents, "right_", 21);
  return tree;
}

Tree smplx_tree() {
  Tree tree = body_tree();
  tree.names.insert(tree.names.end(), {"jaw", "left_eye_smplhf", "right_eye_smplhf"});
  tree.parents.insert(tree.parents.end(), {15, 15, 15});
  append_hand(tree.names, tree.parents, "left_", 20);
  append_hand(tree.names, tree.parents, "right_", 21);
  return tree;
}

Tree mano_tree() {
  Tree tree{{"wrist"}, {-1}};
  append_hand(tree.names, tree.parents, "", 0);
  return tree;
}

Tree smal_tree() {
  return {{kSmalJoints.begin(), kSmalJoints.end()}, {kSmalParents.begin(), kSmalParents.end()}};
}

struct Families {
  std::array<Tree, 5> trees{smpl_tree(), smplh_tree(), smplx_tree(), mano_tree(), smal_tree()};
  std::array<FamilyLayout, 5> layouts;
  std::vector<std::string> all_names;
  Families() {
    for (const Tree& tree : trees)
      for (const std::string& name : tree.names)
        if (std::ranges::find(all_names, name) == all_names.end()) all_names.push_back(name);
    const auto layout = [this](ModelFamily family, std::string_view title, int V, int F, int K,
                               int expression) {
      const Tree& tree = trees[static_cast<int>(family)];
      return FamilyLayout{family, title, V, F, static_cast<int>(tree.names.size()), K, expression,
                          tree.names, tree.parents};
    };
    layouts = {layout(ModelFamily::kSmpl, "SMPL", 6890, 13776, 10, 0),
               layout(ModelFamily::kSmplh, "SMPL+H", 6890, 13776, 16, 0),
               layout(ModelFamily::kSmplx, "SMPL-X", 10475, 20908, 300, 100),
               layout(ModelFamily::kMano, "MANO", 778, 1538, 10, 0),
               layout(ModelFamily::kSmal, "SMAL", 3889, 7774, 41, 0)};
  }
};

const Families& families() {
  static const Families instance;
  return instance;
}

}  // namespace

const FamilyLayout& family_layout(ModelFamily family) {
  return families().layouts[static_cast<int>(family)];
}

std::span<const FamilyLayout> family_layouts() {
  return families().layouts;
}

std::optional<ModelFamily> family_of_tree(std::span<const int> parents) {
  for (const FamilyLayout& layout : family_layouts())
    if (std::ranges::equal(layout.parents, parents)) return layout.family;
  return std::nullopt;
}

std::span<const std::string> family_joint_names() {
  return families().all_names;
}

int expression_count_of(std::optional<ModelFamily> family, int shape_columns) {
  const int shape = family_layout(ModelFamily::kSmplx).shape;  // 300
  if (family != ModelFamily::kSmplx) return 0;
  if (shape_columns > shape) return shape_columns - shape;
  return shape_columns == kSmplxV10ShapeColumns ? kSmplxV10ShapeColumns / 2 : 0;
}

std::span<const std::string> smpl_joint_names() {
  return family_layout(ModelFamily::kSmpl).joint_names;
}
std::span<const int> smpl_parents() {
  return family_layout(ModelFamily::kSmpl).parents;
}

BodyAxes body_axes(std::optional<ModelFamily> family) {
  return family == ModelFamily::kSmal ? kSmalAxes : kSmplAxes;
}

}  // namespace smplsynth::body
