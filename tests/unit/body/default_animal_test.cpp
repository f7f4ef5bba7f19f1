// The built-in default animal (issue 28, item 1): a procedural quadruped in SMAL's layout. Uses the
// file the build made (build/<preset>/share/smplsynth/default_animal.npz) and, once, a fresh
// synthesis.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/family.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/mesh_topology.hpp"
#include "smplsynth/body/self_intersection.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/io/file.hpp"
#include "support/model_checks.hpp"
#include "support/npt_table5.hpp"
#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

constexpr int kAnimalJoints = 33, kAnimalVertices = 3889, kAnimalBetas = 41;
constexpr int kMeaningfulAnimalBetas = 16;  // docs/default-animal.md: the rest are zero

const Model& the_default_animal() {
  static const Model model = load_default_animal();
  return model;
}

const AnimalIdentities& the_animal_identities() {
  static const AnimalIdentities identities = default_animal_identities();
  return identities;
}

RowMatrixXf animal_shaped(const Eigen::VectorXf& betas) {
  return smplsynth::testing::shaped_rest(the_default_animal(), betas);
}

Eigen::VectorXf family_betas(int family) {
  return the_animal_identities().cluster_means.row(family).transpose();
}

// Uniform in [−2, 2] on the meaningful components.
Eigen::VectorXf random_animal_betas(std::uint64_t index) {
  RandomStream random(11, "default-animal-test-betas", index);
  Eigen::VectorXf betas = Eigen::VectorXf::Zero(kAnimalBetas);
  for (int k = 0; k < kMeaningfulAnimalBetas; ++k)
    betas[k] = static_cast<float>(random.uniform(-2, 2));
  return betas;
}

// The joints J_regressor puts in a shaped mesh, J×3 in double.
Eigen::MatrixXd regressed_joints(const RowMatrixXf& vertices) {
  return Eigen::SparseMatrix<double, Eigen::RowMajor>(
             the_default_animal().arrays().j_regressor.cast<double>()) *
         vertices.cast<double>();
}

bool is_leg_joint(int j) {
  return (j >= 7 && j <= 14) || (j >= 17 && j <= 24);
}

TEST(DefaultAnimal, HasSmalsSizesAndLayout) {
  const Model& model = the_default_animal();
  const FamilyLayout& smal = family_layout(ModelFamily::kSmal);
  EXPECT_EQ(model.vertex_count(), smal.vertices);
  EXPECT_EQ(model.vertex_count(), kAnimalVertices);
  EXPECT_EQ(model.face_count(), smal.faces);
  EXPECT_EQ(model.face_count(), 7774);
  EXPECT_EQ(model.joint_count(), kAnimalJoints);
  EXPECT_EQ(model.shape_count(), smal.shape);
  EXPECT_EQ(model.arrays().posedirs.cols(), 288);
  EXPECT_FALSE(model.has_pose_blend());  // zero correctives, as the default body
  EXPECT_EQ(model.arrays().parents, std::vector<int>(smal.parents.begin(), smal.parents.end()));
  EXPECT_EQ(model.arrays().joint_names,
            std::vector<std::string>(smal.joint_names.begin(), smal.joint_names.end()));
  EXPECT_EQ(family_of_tree(model.arrays().parents), ModelFamily::kSmal);
}

TEST(DefaultAnimal, IsAClosedOutwardGenusZeroManifold) {
  const Model& model = the_default_animal();
  const FaceMatrix& f = model.arrays().faces;
  // Counted here, independently of analyse_topology: every edge in exactly two faces, once in
  // each direction, and V − E + F = 2.
  std::map<std::pair<int, int>, int> directed;
  for (int i = 0; i < f.rows(); ++i)
    for (int c = 0; c < 3; ++c)
      ++directed[{f(i, c), f(i, (c + 1) % 3)}];
  int edges = 0;
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << edge.first << "→" << edge.second;
    const auto back = directed.find({edge.second, edge.first});
    EXPECT_TRUE(back != directed.end()) << "boundary edge " << edge.first << "–" << edge.second;
    edges += edge.first < edge.second;
  }
  EXPECT_EQ(model.vertex_count() - edges + model.face_count(), 2);
  const TopologyReport t = analyse_topology(model.arrays().v_template, f);
  EXPECT_TRUE(t.is_closed_manifold()) << t.to_string();
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.genus, 0);
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_GT(t.signed_volume, 0.02);  // outward; a 0.8 m long, 0.3 m deep barrel and legs
  EXPECT_LT(t.signed_volume, 0.10);
  EXPECT_EQ(t.degenerate_faces, 0);
  EXPECT_EQ(t.unreferenced_vertices, 0);
}

TEST(DefaultAnimal, StandsOnFourLegsFacingPlusXWithItsLeftAtPlusY) {
  const RowMatrixXf& v = the_default_animal().arrays().v_template;
  const std::vector<Eigen::Vector3d> j = default_animal_skeleton();
  ASSERT_EQ(j.size(), 33u);
  EXPECT_LT(j[0].norm(), 1e-12);    // the root at the origin
  EXPECT_GT(j[16].x(), j[6].x());   // the head forward of the withers
  EXPECT_LT(j[31].x(), j[25].x());  // the tail behind
  EXPECT_GT(j[16].z(), j[6].z());   // the head up
  for (const int paw : {10, 14, 20, 24})
    EXPECT_LT(j[paw].z(), j[0].z() - 0.4) << paw;  // paws below the body
  for (const auto& [left, right] : {std::pair{7, 11}, {10, 14}, {17, 21}, {20, 24}}) {
    EXPECT_GT(j[left].y(), 0.03) << left;  // left is +y
    EXPECT_NEAR(j[right].y(), -j[left].y(), 1e-12) << right;
  }
  // Symmetric across y = 0 to a few millimetres; the paws are the lowest points.
  EXPECT_NEAR(v.col(1).maxCoeff(), -v.col(1).minCoeff(), 5e-3);
  EXPECT_LT(v.col(2).minCoeff(), j[20].z());
  const double length = v.col(0).maxCoeff() - v.col(0).minCoeff();
  const double height = v.col(2).maxCoeff() - v.col(2).minCoeff();
  EXPECT_GT(length, 1.2);  // nose to tail tip
  EXPECT_LT(length, 2.0);
  EXPECT_GT(height, 0.8);  // paws to ears
  EXPECT_LT(height, 1.3);
}

TEST(DefaultAnimal, NoSelfIntersectionAtRestForFamiliesToysAndRandomShapes) {
  const Model& model = the_default_animal();
  EXPECT_EQ(
      find_self_intersections(model.arrays().v_template, model.arrays().faces).intersecting_pairs,
      0);
  for (int f = 0; f < 5; ++f)
    EXPECT_EQ(find_self_intersections(animal_shaped(family_betas(f)), model.arrays().faces)
                  .intersecting_pairs,
              0)
        << kAnimalFamilyNames[f];
  for (int i = 0; i < 41; ++i)
    EXPECT_EQ(find_self_intersections(
                  animal_shaped(the_animal_identities().toys_betas.row(i).transpose()),
                  model.arrays().faces)
                  .intersecting_pairs,
              0)
        << "toy " << i;
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(find_self_intersections(animal_shaped(random_animal_betas(i)), model.arrays().faces)
                  .intersecting_pairs,
              0)
        << "betas " << random_animal_betas(i).transpose();
}

TEST(DefaultAnimal, WeightsAreAPartitionOfUnityWithFourNonzeros) {
  const SparseRowMatrixXf& w = the_default_animal().arrays().weights;
  ASSERT_EQ(w.cols(), kAnimalJoints);
  EXPECT_TRUE(smplsynth::testing::is_partition_of_unity(w, 4));
}

TEST(DefaultAnimal, EveryJointOwnsOneRegionOfSkin) {
  const Model& model = the_default_animal();
  const std::vector<int> regions = smplsynth::testing::part_region_counts(model);
  const std::vector<int> label = smplsynth::testing::largest_weight_parts(model);
  for (int j = 0; j < kAnimalJoints; ++j) {
    EXPECT_GE(std::count(label.begin(), label.end(), j), 15) << model.arrays().joint_names[j];
    // A spine joint's band round the trunk may be cut under the chest, where the front legs'
    // upper bones own the lower flanks (docs/default-animal.md); every other part is one piece.
    EXPECT_LE(regions[j], j >= 1 && j <= 6 ? 2 : 1) << model.arrays().joint_names[j];
  }
}

TEST(DefaultAnimal, LegVerticesAreWeightedToTheirLeg) {
  const Model& model = the_default_animal();
  const RowMatrixXf& v = model.arrays().v_template;
  const std::vector<Eigen::Vector3d> j = default_animal_skeleton();
  const SparseRowMatrixXf& w = model.arrays().weights;
  // A hand's breadth below the elbows and stifles the skin is all leg, and each side's legs own
  // their own side.
  const double below = std::max(j[8].z(), j[18].z()) - 0.05;
  int checked = 0;
  for (int i = 0; i < model.vertex_count(); ++i) {
    if (v(i, 2) > below) continue;
    double leg = 0, same_side = 0;
    for (SparseRowMatrixXf::InnerIterator it(w, i); it; ++it) {
      if (!is_leg_joint(static_cast<int>(it.col()))) continue;
      leg += it.value();
      same_side += (j[it.col()].y() > 0) == (v(i, 1) > 0) ? it.value() : 0.0;
    }
    EXPECT_GT(leg, 0.95) << i;
    EXPECT_GT(same_side, 0.95) << i;
    ++checked;
  }
  EXPECT_GT(checked, 400);
  // Mid-bone vertices of the lower legs belong to the bone they sit on.
  const std::vector<int> label = smplsynth::testing::largest_weight_parts(model);
  for (const auto& [joint, child] : {std::pair{8, 9}, {12, 13}, {18, 19}, {22, 23}}) {
    const std::vector<int> middle =
        smplsynth::testing::mid_bone_vertices(v, j[joint], j[child], 0.08);
    for (const int i : middle)
      EXPECT_EQ(label[i], joint) << i;
    EXPECT_GT(middle.size(), 5u) << joint;
  }
}

TEST(DefaultAnimal, JointRegressorReproducesTheSkeletonFromNearbyVertices) {
  EXPECT_TRUE(smplsynth::testing::regressor_reproduces(the_default_animal(),
                                                       default_animal_skeleton(), 1e-6, 0.25));
}

TEST(DefaultAnimal, JointsStayInsideTheBodyForEveryFamilyAndToy) {
  const Model& model = the_default_animal();
  for (int i = 0; i < 41 + 5; ++i) {
    const Eigen::VectorXf betas =
        i < 41 ? Eigen::VectorXf(the_animal_identities().toys_betas.row(i).transpose())
               : family_betas(i - 41);
    const RowMatrixXf body = animal_shaped(betas);
    const Eigen::MatrixXd joints = regressed_joints(body);
    for (int j = 0; j < kAnimalJoints; ++j)
      EXPECT_TRUE(point_inside(body, model.arrays().faces, joints.row(j).transpose()))
          << model.arrays().joint_names[j] << " identity " << i;
  }
}

// Measured on the shaped mesh (through its regressed joints and its vertices).
struct AnimalMeasures {
  double front_leg;  // shoulder → elbow → wrist → paw, metres
  double hind_leg;   // hip → stifle → hock → paw
  double volume;     // m³
  double width;      // the trunk's breadth at mid-spine
  double tail;       // from the tail's first joint back to its tip
  double head_rise;  // the head above the withers
};

AnimalMeasures measure_animal(const Eigen::VectorXf& betas) {
  const Model& model = the_default_animal();
  const RowMatrixXf body = animal_shaped(betas);
  const Eigen::MatrixXd j = regressed_joints(body);
  const auto chain = [&](int top) {
    double length = 0;
    for (int k = top; k < top + 3; ++k)
      length += (j.row(k + 1) - j.row(k)).norm();
    return length;
  };
  AnimalMeasures m{};
  m.front_leg = chain(7);
  m.hind_leg = chain(17);
  m.volume = analyse_topology(body, model.arrays().faces).signed_volume;
  const double mid = j(4, 0);
  for (int i = 0; i < body.rows(); ++i)
    if (std::abs(body(i, 0) - mid) < 0.03 && body(i, 2) > j(8, 2))
      m.width = std::max(m.width, 2.0 * std::abs(double(body(i, 1))));
  m.tail = j(25, 0) - body.col(0).minCoeff();
  m.head_rise = j(16, 2) - j(6, 2);
  return m;
}

TEST(DefaultAnimal, TheFiveFamiliesDifferAsTheirAnimalsDo) {
  const AnimalMeasures cat = measure_animal(family_betas(0)), dog = measure_animal(family_betas(1)),
                       horse = measure_animal(family_betas(2)),
                       cow = measure_animal(family_betas(3)),
                       hippo = measure_animal(family_betas(4));
  EXPECT_GT(horse.front_leg, 1.3 * hippo.front_leg);
  EXPECT_GT(horse.hind_leg, 1.3 * hippo.hind_leg);
  EXPECT_GT(horse.front_leg, cow.front_leg);
  EXPECT_LT(cat.volume, dog.volume);
  EXPECT_LT(dog.volume, cow.volume);
  EXPECT_LT(cat.volume, 0.5 * horse.volume);
  EXPECT_GT(hippo.width, 1.2 * horse.width);
  EXPECT_GT(cow.width, horse.width);
  EXPECT_GT(cat.tail, hippo.tail);
  EXPECT_GT(horse.head_rise, hippo.head_rise);
  EXPECT_GT(horse.head_rise, dog.head_rise);
}

TEST(DefaultAnimal, ShapeComponentsAreSmoothAndThePaddingIsZero) {
  const Model& model = the_default_animal();
  const RowMatrixXf& v = model.arrays().v_template;
  for (int k = 0; k < kAnimalBetas; ++k) {
    const RowMatrixXf d = Eigen::Map<const RowMatrixXf>(
        model.arrays().shapedirs.col(k).eval().data(), kAnimalVertices, 3);
    if (k >= kMeaningfulAnimalBetas) {
      EXPECT_EQ(d.cwiseAbs().maxCoeff(), 0.0f) << "component " << k;
      continue;
    }
    EXPECT_GT(d.rowwise().norm().maxCoeff(), 0.003) << "component " << k << " does something";
    EXPECT_LT(smplsynth::testing::worst_edge_ratio(model.arrays().faces, v, d), 0.5)
        << "component " << k;
  }
}

TEST(DefaultAnimal, TheFileHoldsItsToysAndFamilies) {
  const std::optional<AnimalIdentities> stored = load_animal_identities(default_animal_path());
  ASSERT_TRUE(stored.has_value());
  const AnimalIdentities& made = the_animal_identities();
  EXPECT_EQ(stored->toys_betas, made.toys_betas);
  EXPECT_EQ(stored->cluster_means, made.cluster_means);
  ASSERT_EQ(made.toys_betas.rows(), 41);
  ASSERT_EQ(made.toys_betas.cols(), kAnimalBetas);
  ASSERT_EQ(made.cluster_means.rows(), 5);
  // Toy i is nearest its own family's mean, i mod 5, and uses only the meaningful components.
  for (int i = 0; i < 41; ++i) {
    int nearest = 0;
    (made.cluster_means.rowwise() - made.toys_betas.row(i))
        .rowwise()
        .squaredNorm()
        .minCoeff(&nearest);
    EXPECT_EQ(nearest, i % 5) << "toy " << i;
    EXPECT_EQ(made.toys_betas.row(i).tail(kAnimalBetas - kMeaningfulAnimalBetas).cwiseAbs().sum(),
              0.0f);
  }
  EXPECT_FALSE(load_animal_identities(default_model_path()).has_value());  // the body has none
}

TEST(DefaultAnimal, ModelArgumentsNameTheBuiltInModels) {
  EXPECT_EQ(model_argument_path(""), default_model_path());
  EXPECT_EQ(model_argument_path("default-body"), default_model_path());
  EXPECT_EQ(model_argument_path("default-animal"), default_animal_path());
  EXPECT_EQ(model_argument_path("some/model.pkl"), std::filesystem::path("some/model.pkl"));
  EXPECT_EQ(load_model_argument("default-animal").joint_count(), kAnimalJoints);
  const cli::Result info = cli::smplsynth({"model", "info", "default-animal"});
  ASSERT_EQ(info.status, 0) << info.err;
  for (const char* fragment :
       {"(the default animal)", "vertices:    3889", "faces:       7774", "joints:      33",
        "Mouth", "identities:  toys_betas 41 toys, cluster_means 5 families (cats, dogs"})
    EXPECT_NE(info.out.find(fragment), std::string::npos) << fragment << "\n" << info.out;
}

TEST(DefaultAnimal, ModestPosesStayFiniteWithoutStretchedEdges) {
  const Model& model = the_default_animal();
  RandomStream random(5, "default-animal-test-pose", 0);
  constexpr int kPoses = 30;
  RowMatrixXf betas(kPoses, kAnimalBetas), poses(kPoses, 3 * kAnimalJoints);
  for (int i = 0; i < kPoses; ++i) {
    betas.row(i) = random_animal_betas(100 + i).transpose();
    poses.row(i) = smplsynth::testing::modest_animal_pose(random).transpose();
  }
  const BodyBatch out = forward_batch(model, betas, poses);
  ASSERT_TRUE(out.vertices.allFinite());
  for (int i = 0; i < kPoses; ++i) {
    const RowMatrixXf rest = animal_shaped(betas.row(i).transpose());
    const RowMatrixXf posed =
        Eigen::Map<const RowMatrixXf>(out.vertices.row(i).data(), kAnimalVertices, 3);
    EXPECT_LT(smplsynth::testing::worst_edge_ratio(model.arrays().faces, rest, posed), 3.0)
        << "pose " << i;
  }
}

TEST(DefaultAnimal, SynthesisIsDeterministicAndMatchesTheBuiltFile) {
  // A fresh synthesis in this process writes the same bytes as the build's `model synth` did.
  smplsynth::testing::ScratchDir dir;
  save_default_animal_npz(synthesize_default_animal(), default_animal_identities(),
                          dir / "fresh.npz");
  EXPECT_EQ(io::read_file_bytes(dir / "fresh.npz"), io::read_file_bytes(default_animal_path()));
}

}  // namespace
}  // namespace smplsynth::body
