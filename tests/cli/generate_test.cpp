// smplsynth generate and verify, in-process: the schema, determinism, the npt-obj layout, and
// the errors for bad arguments and existing datasets.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <fstream>

#include "cli/run_smplsynth.hpp"
#include "cli/small_plan.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/index_file.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/shard_reader.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/ranges/plausibility.hpp"
#include "smplsynth/ranges/shipped.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using dataset::Role;
using dataset::ShardReader;
using testing::ScratchDir;
namespace fs = std::filesystem;

// Every stored array of a split, concatenated over its shards in sample order.
std::map<std::string, std::vector<std::byte>> split_arrays(const fs::path& dir,
                                                           const std::string& split) {
  const dataset::Manifest manifest = dataset::read_manifest(dir / "manifest.json");
  std::map<std::string, std::vector<std::byte>> arrays;
  for (const dataset::ShardRecord& record : manifest.shards) {
    if (record.split != split) continue;
    const ShardReader shard(dir / record.file);
    for (const Role role : dataset::kRoles) {
      const io::hdf5::Group group = shard.root().open_group(dataset::role_name(role));
      for (const std::string& name : group.children()) {
        const io::NdArray rows = shard.read(role, name, 0, shard.num_samples());
        std::vector<std::byte>& all = arrays[std::string(dataset::role_name(role)) + "/" + name];
        all.insert(all.end(), rows.data.begin(), rows.data.end());
      }
    }
  }
  return arrays;
}

TEST(Generate, WritesTheDocumentedSchema) {
  ScratchDir dir;
  run_ok(small(dir / "d", {"--shard-size", "4", "--shuffle-vertices", "--pose-noise", "0.01"}));
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  EXPECT_TRUE(manifest.complete);
  ASSERT_EQ(manifest.shards.size(), 3u);
  EXPECT_EQ(manifest.shards[2].file, "train/shard-00002.h5");
  EXPECT_EQ(manifest.shards[2].first_sample, 8);
  EXPECT_EQ(manifest.shards[2].num_samples, 2);
  for (const dataset::ShardRecord& record : manifest.shards) {
    EXPECT_EQ(record.sha256, sha256_file(dir / "d" / record.file));
    EXPECT_EQ(record.bytes, static_cast<std::int64_t>(fs::file_size(dir / "d" / record.file)));
  }

  const ShardReader shard(dir / "d/train/shard-00001.h5");
  const io::hdf5::Group& root = shard.root();
  EXPECT_EQ(root.string_attribute("format"), "smplsynth-shard");
  EXPECT_EQ(root.integer_attribute("format_version"), 1);
  EXPECT_EQ(root.string_attribute("split"), "train");
  EXPECT_EQ(root.integer_attribute("shard_index"), 1);
  EXPECT_EQ(root.integer_attribute("first_sample"), 4);
  EXPECT_EQ(root.integer_attribute("num_samples"), 4);
  EXPECT_EQ(root.integer_attribute("seed"), 0);
  EXPECT_EQ(root.string_attribute("model_sha256"), sha256_file(body::default_model_path()));
  EXPECT_NE(root.string_attribute("ranges").find("[joints.left_elbow]"), std::string::npos);
  EXPECT_NE(root.string_attribute("command").find("--shuffle-vertices"), std::string::npos);
  EXPECT_EQ(root.real_attribute("pose_noise_sigma"), 0.01);
  EXPECT_EQ(root.open_dataset("faces").shape(), (std::vector<std::int64_t>{13776, 3}));
  struct Expect {
    const char* path;
    io::DType dtype;
    std::vector<std::int64_t> shape;
  };
  for (const Expect& e :
       std::vector<Expect>{{"identity/vertices", io::DType::kFloat32, {4, 6890, 3}},
                           {"identity/joints", io::DType::kFloat32, {4, 24, 3}},
                           {"identity/index", io::DType::kInt32, {4, 2}},
                           {"identity/betas", io::DType::kFloat32, {4, 10}},
                           {"identity/pose", io::DType::kFloat32, {4, 72}},
                           {"identity/permutation", io::DType::kInt32, {4, 6890}},
                           {"pose/vertices", io::DType::kFloat32, {4, 6890, 3}},
                           {"pose/permutation", io::DType::kInt32, {4, 6890}},
                           {"target/vertices", io::DType::kFloat32, {4, 6890, 3}},
                           {"target/index", io::DType::kInt32, {4, 2}}}) {
    const std::string path(e.path);
    const io::hdf5::Dataset d = root.open_group(path.substr(0, path.find('/')))
                                    .open_dataset(path.substr(path.find('/') + 1));
    EXPECT_EQ(d.dtype(), e.dtype) << path;
    EXPECT_EQ(d.shape(), e.shape) << path;
    std::vector<std::int64_t> chunk = e.shape;
    chunk[0] = 1;
    EXPECT_EQ(d.chunk(), chunk) << path << ": one sample per chunk";
  }
  EXPECT_FALSE(root.open_group("target").has("permutation"));
  EXPECT_FALSE(root.open_group("target").has("betas"));
  EXPECT_EQ(root.open_group("pose").open_dataset("vertices").real_attribute("noise_sigma"), 0.01);

  // The index file spans the split: its rows are the shards' rows.
  const ShardReader index(dir / "d/dataset.h5", "train");
  EXPECT_EQ(index.num_samples(), 10);
  EXPECT_EQ(index.vertices(Role::kTarget, 5), shard.vertices(Role::kTarget, 1));
}

TEST(Generate, TargetIsTheIdentityInThePoseMeshsPose) {
  ScratchDir dir;
  run_ok(small(dir / "d", {"--shard-size", "10", "--shuffle-vertices"}));
  const ShardReader shard(dir / "d/train/shard-00000.h5");
  const body::Model model = body::load_default_model();
  const auto ints = [&](Role role, const char* name, int n) {
    return io::to_c_order<std::int32_t>(shard.read(role, name, n, 1), name);
  };
  const auto floats = [&](Role role, const char* name, int n) {
    return io::to_c_order<float>(shard.read(role, name, n, 1), name);
  };
  for (int n = 0; n < 10; n += 3) {
    const std::vector<std::int32_t> identity = ints(Role::kIdentity, "index", n);
    const std::vector<std::int32_t> pose = ints(Role::kPose, "index", n);
    EXPECT_EQ(ints(Role::kTarget, "index", n), (std::vector<std::int32_t>{identity[0], pose[1]}));
    // Un-permute with the identity's permutation (which the target shares).
    const std::vector<std::int32_t> order = ints(Role::kIdentity, "permutation", n);
    std::vector<std::int32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < 6890; ++k)
      ASSERT_EQ(sorted[k], k) << "a permutation";
    const std::vector<float> betas = floats(Role::kIdentity, "betas", n);
    const std::vector<float> theta = floats(Role::kPose, "pose", n);
    const body::Body expected =
        body::forward_body(model, Eigen::Map<const Eigen::VectorXf>(betas.data(), 10),
                           Eigen::Map<const Eigen::VectorXf>(theta.data(), 72));
    const std::vector<float> target = shard.vertices(Role::kTarget, n);
    for (int k = 0; k < 6890; ++k)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(target[3 * k + c], expected.vertices(order[k], c)) << "vertex " << k;
  }
}

TEST(Generate, SameArraysForAnyThreadCountAndShardSize) {
  ScratchDir dir;
  run_ok(small(dir / "a", {"--threads", "1", "--shard-size", "3", "--pose-noise", "0.005",
                           "--shuffle-vertices"}));
  run_ok(small(dir / "b", {"--threads", "2", "--shard-size", "7", "--pose-noise", "0.005",
                           "--shuffle-vertices"}));
  run_ok(small(dir / "c", {"--threads", "2", "--shard-size", "3", "--pose-noise", "0.005",
                           "--shuffle-vertices"}));
  const auto a = split_arrays(dir / "a", "train");
  EXPECT_EQ(a.size(), 15u);
  EXPECT_TRUE(a == split_arrays(dir / "b", "train"));
  // With the same shard size, the files themselves are identical.
  for (const char* shard : {"train/shard-00000.h5", "train/shard-00003.h5"})
    EXPECT_EQ(sha256_file(dir / "a" / shard), sha256_file(dir / "c" / shard)) << shard;
}

TEST(Generate, ASecondRunIntoABusyFolderIsRefusedNamingTheOther) {
  // Two runs into one folder shared .partial names and both exited 0 (issue 20). Here this test
  // process holds the folder, as a running generate would.
  ScratchDir dir;
  std::filesystem::create_directories(dir / "d");
  {
    const io::FolderLock running(dir / "d", io::FolderLock::Mode::kExclusive);
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{}, std::vector<std::string>{"--shard-range", "0:1"}}) {
      const Result r = smplsynth(small(dir / "d", extra));
      EXPECT_EQ(r.status, 1);
      EXPECT_NE(
          r.err.find("another run is writing this folder (process " + std::to_string(getpid())),
          std::string::npos)
          << r.err;
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir / "d"));
  }
  run_ok(small(dir / "d"));  // once it is released, the folder is free
  // Pieces of one scaled-out run share it.
  std::filesystem::create_directories(dir / "e");
  const io::FolderLock piece(dir / "e", io::FolderLock::Mode::kShared);
  run_ok(small(dir / "e", {"--shard-range", "0:1"}));
}

TEST(Generate, NptPresetWritesItsThreeSplits) {
  ScratchDir dir;
  run_ok(
      {"generate", "--out", (dir / "d").string(), "--preset", "npt", "--triplets", "8", "--quiet"});
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  ASSERT_EQ(manifest.shards.size(), 3u);
  EXPECT_EQ(manifest.shards[1].file, "test-seen/shard-00000.h5");
  EXPECT_EQ(manifest.shards[1].num_samples, 72);
  EXPECT_EQ(manifest.shards[2].file, "test-unseen/shard-00000.h5");
  const ShardReader unseen(dir / "d/test-unseen/shard-00000.h5");
  const std::vector<std::int32_t> index =
      io::to_c_order<std::int32_t>(unseen.read(Role::kPose, "index", 0, 72), "index");
  for (std::size_t n = 0; n < 72; ++n) {
    EXPECT_GE(index[2 * n], 16);
    EXPECT_TRUE(index[2 * n + 1] < 200 || index[2 * n + 1] >= 600) << "unseen pose";
  }
  const Result verified = run_ok({"verify", (dir / "d").string()});
  EXPECT_NE(verified.out.find("OK (3 files, 152 samples checked, 8 regenerated"), std::string::npos)
      << verified.out;
}

TEST(Generate, NptObjTreeIsReadableByOpenMesh) {
  ScratchDir dir;
  const Result r =
      run_ok({"generate", "--out", (dir / "o").string(), "--layout", "npt-obj", "--ranges",
              "npt-code:3", "--identities", "2", "--triplets", "4", "--quiet"});
  for (int i = 0; i < 2; ++i)
    for (int p = 0; p < 3; ++p)
      EXPECT_TRUE(fs::is_regular_file(
          dir / "o" / ("id" + std::to_string(i) + "_" + std::to_string(p) + ".obj")));
  const std::string list = testing::read_text(dir / "o/train_list_obj.txt");
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), 4);
  EXPECT_EQ(list.find("id"), 0u);

  OpenMesh::TriMesh_ArrayKernelT<> mesh;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(mesh, (dir / "o/id1_2.obj").string()));
  EXPECT_EQ(mesh.n_vertices(), 6890u);
  EXPECT_EQ(mesh.n_faces(), 13776u);
  // The vertices read back are exactly the ones a forward pass of the plan's body gives, and
  // the h5 layout of the same plan stores the same body.
  run_ok({"generate", "--out", (dir / "h").string(), "--ranges", "npt-code:3", "--identities", "2",
          "--triplets", "4", "--quiet"});
  const ShardReader shard(dir / "h/train/shard-00000.h5");
  for (int n = 0; n < 4; ++n) {
    const std::vector<std::int32_t> index =
        io::to_c_order<std::int32_t>(shard.read(Role::kTarget, "index", n, 1), "index");
    OpenMesh::TriMesh_ArrayKernelT<> target;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(
        target,
        (dir / "o" / ("id" + std::to_string(index[0]) + "_" + std::to_string(index[1]) + ".obj"))
            .string()));
    const std::vector<float> stored = shard.vertices(Role::kTarget, n);
    for (int k = 0; k < 6890; k += 97)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(target.point(OpenMesh::VertexHandle(k))[c], stored[3 * k + c]);
  }
  EXPECT_EQ(run_ok({"verify", (dir / "o").string()}).status, 0);
}

TEST(Generate, VerifyCatchesAFlippedByte) {
  ScratchDir dir;
  run_ok(small(dir / "d", {"--shard-size", "5"}));
  const fs::path shard = dir / "d/train/shard-00001.h5";
  std::vector<std::byte> bytes = io::read_file_bytes(shard);
  // A byte inside the vertex data (the bulk of the file).
  const std::size_t at = bytes.size() / 2;
  bytes[at] ^= std::byte{0x10};
  testing::write_bytes(shard,
                       std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  const Result r = smplsynth({"verify", (dir / "d").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("train/shard-00001.h5: checksum mismatch"), std::string::npos) << r.out;

  // With the manifest's checksum forged to match, regenerating every sample still catches it.
  const std::string manifest_path = (dir / "d/manifest.json").string();
  std::string manifest = testing::read_text(manifest_path);
  dataset::Manifest parsed = dataset::read_manifest(manifest_path);
  const std::size_t old = manifest.find(parsed.shards[1].sha256);
  manifest.replace(old, 64, sha256_file(shard));
  testing::write_bytes(manifest_path, manifest);
  const Result forged = smplsynth({"verify", (dir / "d").string(), "--sample", "1000"});
  EXPECT_EQ(forged.status, 1);
  EXPECT_NE(forged.out.find("differs from its regeneration"), std::string::npos) << forged.out;
}

TEST(Generate, VerifyChecksDatasetH5AgainstTheManifest) {
  ScratchDir dir;
  run_ok(small(dir / "d", {"--shard-size", "5"}));
  const fs::path data = dir / "d";
  // dataset.h5 mapping a copy of shard 0 in place of shard 1: every shard itself is fine.
  fs::copy_file(data / "train/shard-00000.h5", data / "train/copy.h5");
  dataset::Manifest edited = dataset::read_manifest(data / "manifest.json");
  edited.shards.at(1).file = "train/copy.h5";
  dataset::write_index_file(data, edited);
  const Result remapped = smplsynth({"verify", data.string()});
  EXPECT_EQ(remapped.status, 1);
  EXPECT_NE(remapped.out.find("dataset.h5: /train/identity/betas: source 1 is "
                              "train/copy.h5:/identity/betas rows 5..10, expected "
                              "train/shard-00001.h5:/identity/betas rows 5..10"),
            std::string::npos)
      << remapped.out;
  fs::remove(data / "dataset.h5");
  const Result missing = smplsynth({"verify", data.string()});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("dataset.h5: missing"), std::string::npos) << missing.out;
}

TEST(Generate, BadArgumentsGiveClearErrors) {
  ScratchDir dir;
  const auto error_of = [&](std::vector<std::string> args) {
    const Result r = smplsynth(args);
    EXPECT_NE(r.status, 0);
    return r.err;
  };
  const std::string out = (dir / "d").string();
  EXPECT_NE(error_of({"generate", "--out", out, "--preset", "nptt"})
                .find("--preset: unknown value 'nptt'; expected npt, npt-released or smal"),
            std::string::npos);
  EXPECT_NE(error_of({"generate", "--out", out, "--shard-size", "0"})
                .find("--shard-size: must be a positive integer, got 0"),
            std::string::npos);
  EXPECT_NE(error_of({"generate", "--out", out, "--layout", "npt-obj", "--pose-noise", "0.01"})
                .find("--layout: npt-obj: shuffled vertices and pose noise apply to the h5 layout only"),
            std::string::npos);
  testing::write_bytes(dir / "file", "x");
  EXPECT_NE(
      error_of({"generate", "--out", (dir / "file").string()}).find("exists and is not a folder"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "d"));

  run_ok(small(dir / "d"));
  EXPECT_NE(error_of({"verify", out, "--split", "trains"})
                .find("unknown split 'trains'; expected train; did you mean 'train'?"),
            std::string::npos);
  // An existing dataset is never overwritten without --force, and a different plan is named.
  EXPECT_NE(error_of(small(dir / "d")).find("already holds this dataset (complete)"),
            std::string::npos);
  EXPECT_NE(error_of(small(dir / "d", {"--seed", "3"}))
                .find("holds a dataset of another plan (seed differs)"),
            std::string::npos);
  EXPECT_NE(
      error_of(small(dir / "d", {"--seed", "3", "--resume"})).find("another plan (seed differs)"),
      std::string::npos);
  run_ok(small(dir / "d", {"--seed", "3", "--force"}));
  EXPECT_EQ(run_ok({"verify", out}).status, 0);
  // A folder with other files is not taken over.
  fs::create_directories(dir / "busy");
  testing::write_bytes(dir / "busy/notes.txt", "mine");
  EXPECT_NE(error_of(small(dir / "busy")).find("is not empty and holds no smplsynth dataset"),
            std::string::npos);
}

// Folders that cannot be written (root ignores permission bits, so a file stands in the way):
// the error names the folder and the reason, and nothing looks complete.
TEST(Generate, UnwritableFoldersGiveClearErrors) {
  ScratchDir dir;
  testing::write_bytes(dir / "file", "x");
  const Result parent = smplsynth(small(dir / "file/d"));
  EXPECT_EQ(parent.status, 1);
  EXPECT_NE(parent.err.find("file/d: cannot create the folder (Not a directory)"),
            std::string::npos)
      << parent.err;

  fs::create_directories(dir / "d");
  testing::write_bytes(dir / "d/train", "in the way of the split's folder");
  const Result split = smplsynth(small(dir / "d", {"--force"}));
  EXPECT_EQ(split.status, 1);
  EXPECT_NE(split.err.find("d/train: cannot create the folder"), std::string::npos) << split.err;
  EXPECT_FALSE(dataset::read_manifest(dir / "d/manifest.json").complete);
  EXPECT_FALSE(fs::exists(dir / "d/dataset.h5"));
  EXPECT_EQ(testing::read_text(dir / "d/train"), "in the way of the split's folder");
}

TEST(Generate, APlanTheModelCannotMakeLeavesTheFolderUntouched) {
  ScratchDir dir;
  // A table drawing 16 betas for a model with 10: refused before anything is written.
  std::string table = testing::read_text(ranges::shipped_tables_dir() / "npt-code.toml");
  const std::string count = "[betas]\ncount = 10";
  ASSERT_NE(table.find(count), std::string::npos);
  table.replace(table.find(count), count.size(), "[betas]\ncount = 16");
  testing::write_bytes(dir / "sixteen.toml", table);
  const Result r = smplsynth({"generate", "--out", (dir / "d").string(), "--model",
                              testing::data_path("tiny_model.npz").string(), "--ranges",
                              (dir / "sixteen.toml").string() + ":7", "--identities", "5",
                              "--triplets", "10", "--quiet"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("draws 16 components"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "d/manifest.json"));
  EXPECT_FALSE(fs::exists(dir / "d/dataset.h5"));
}


// A motion file in AMASS's SMPL+H layout: poses (N,156) float64 whose value at frame f, column c
// is 0.001·(c + 1) + 0.01·f (small rotations, each one distinct), plus trans and betas.
fs::path write_amass_smplh(const fs::path& path, std::int64_t N) {
  std::vector<double> poses(static_cast<std::size_t>(N * 156)), trans(static_cast<std::size_t>(N * 3), 0.5);
  for (std::int64_t f = 0; f < N; ++f)
    for (std::int64_t c = 0; c < 156; ++c) poses[f * 156 + c] = 0.001 * double(c + 1) + 0.01 * f;
  io::NpzArrays arrays;
  arrays["poses"] = io::make_ndarray<double>(std::span<const double>(poses), {N, 156});
  arrays["trans"] = io::make_ndarray<double>(std::span<const double>(trans), {N, 3});
  const std::vector<double> betas(16, 0.25), rate{120.0};
  arrays["betas"] = io::make_ndarray<double>(std::span<const double>(betas), {16});
  arrays["mocap_framerate"] = io::make_ndarray<double>(std::span<const double>(rate), {});
  io::write_npz(path, arrays);
  return path;
}

TEST(Generate, PosesFromAnAmassFileAreItsSelectedFramesOnTheBodyJoints) {
  ScratchDir dir;
  const fs::path motion = write_amass_smplh(dir / "walk_poses.npz", 11);
  // Poses 0-3 from npt-code, then frames 0, 3, 6, 9 of the file as poses 4-7.
  run_ok({"generate", "--out", (dir / "d").string(), "--ranges", "npt-code:4", "--poses-from",
          motion.string() + ":every=3", "--identities", "3", "--triplets", "40", "--quiet"});
  std::map<std::string, std::vector<std::byte>> arrays = split_arrays(dir / "d", "train");
  const auto* index = reinterpret_cast<const std::int32_t*>(arrays["pose/index"].data());
  const auto* pose = reinterpret_cast<const float*>(arrays["pose/pose"].data());
  const std::size_t samples = arrays["pose/index"].size() / (2 * sizeof(std::int32_t));
  int from_motion = 0;
  for (std::size_t n = 0; n < samples; ++n) {
    const std::int32_t p = index[2 * n + 1];
    if (p < 4) continue;
    ++from_motion;
    const int frame = 3 * (p - 4);
    // SMPL+H's root and 21 body joints are SMPL's joints 0-21; SMPL's hand joints stay at 0.
    for (int c = 0; c < 66; ++c)
      EXPECT_EQ(pose[72 * n + c], static_cast<float>(0.001 * (c + 1) + 0.01 * frame)) << p << " " << c;
    for (int c = 66; c < 72; ++c) EXPECT_EQ(pose[72 * n + c], 0.0f) << p << " " << c;
  }
  EXPECT_GT(from_motion, 5);
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  EXPECT_NE(manifest.plan_json.find(sha256_file(motion)), std::string::npos);
  run_ok({"verify", (dir / "d").string()});

  // A changed file is noticed by verify and by --resume.
  write_amass_smplh(motion, 12);
  const Result verified = smplsynth({"verify", (dir / "d").string()});
  EXPECT_NE(verified.status, 0);
  EXPECT_NE((verified.out + verified.err).find("walk_poses.npz"), std::string::npos)
      << verified.out << verified.err;
  const Result resumed =
      smplsynth({"generate", "--out", (dir / "d").string(), "--ranges", "npt-code:4",
                 "--poses-from", motion.string() + ":every=3", "--identities", "3", "--triplets",
                 "40", "--resume", "--quiet"});
  EXPECT_NE(resumed.status, 0) << resumed.out;
}

TEST(Generate, TheDefaultAnimalMakesADatasetOfItsJointsThatVerifies) {
  ScratchDir dir;
  run_ok({"generate", "--out", (dir / "d").string(), "--model", "default-animal", "--ranges",
          "smal:6", "--identities", "3", "--triplets", "8", "--quiet"});
  const ShardReader shard(dir / "d/train/shard-00000.h5");
  EXPECT_EQ(shard.read(Role::kTarget, "joints", 0, 1).shape, (std::vector<std::int64_t>{1, 33, 3}));
  EXPECT_EQ(shard.read(Role::kPose, "pose", 0, 1).shape, (std::vector<std::int64_t>{1, 99}));
  EXPECT_EQ(shard.read(Role::kIdentity, "betas", 0, 1).shape, (std::vector<std::int64_t>{1, 41}));
  run_ok({"verify", (dir / "d").string(), "--model", "default-animal"});
  // The same table on the human has no joints to bound.
  EXPECT_TRUE(fails_with(smplsynth({"generate", "--out", (dir / "h").string(), "--ranges", "smal:6",
                                    "--identities", "3", "--triplets", "8", "--quiet"}),
                         1, {"smal.toml", "written for another skeleton"}));
}

TEST(Generate, RejectIntersectingDrawsAgainTheSameWayForAnyThreads) {
  ScratchDir dir;
  const auto make = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{"generate", "--out", (dir / name).string(), "--model",
                                  "default-animal", "--ranges", "smal:12", "--identities", "3",
                                  "--triplets", "12", "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    run_ok(args);
    return dataset::read_manifest(dir / name / "manifest.json");
  };
  const dataset::Manifest one = make("one", {"--reject-intersecting", "--threads", "1"});
  const dataset::Manifest two = make("two", {"--reject-intersecting", "--threads", "2"});
  const dataset::Manifest plain = make("plain", {});
  ASSERT_EQ(one.shards.size(), two.shards.size());
  for (std::size_t k = 0; k < one.shards.size(); ++k)
    EXPECT_EQ(one.shards[k].sha256, two.shards[k].sha256);
  ASSERT_EQ(one.poses_redrawn.size(), 1u);
  EXPECT_GT(one.poses_redrawn[0], 0);  // SMALify's limits often fold the default animal
  EXPECT_TRUE(plain.poses_redrawn.empty());

  // Every stored pose, posed at the mean shape, is free of intersections between parts.
  const body::Model animal = body::load_default_animal();
  const ranges::PartIntersectionTest test(animal);
  const ShardReader shard(dir / "one/train/shard-00000.h5");
  const io::NdArray poses = shard.read(Role::kPose, "pose", 0, shard.num_samples());
  const auto* values = reinterpret_cast<const float*>(poses.data.data());
  for (std::int64_t n = 0; n < shard.num_samples(); ++n) {
    const body::Body body = body::forward_body(animal, Eigen::VectorXf::Zero(1),
                                               Eigen::Map<const Eigen::VectorXf>(values + 99 * n, 99));
    EXPECT_FALSE(test.intersects(body.vertices)) << n;
  }
  run_ok({"verify", (dir / "one").string(), "--model", "default-animal"});
}

TEST(Generate, ThePresetSmalMakesTheAnimalBenchmarkFromTheDefaultAnimalsToys) {
  ScratchDir dir;
  run_ok({"generate", "--preset", "smal", "--model", "default-animal", "--triplets", "6",
          "--out", (dir / "d").string(), "--quiet"});
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  std::map<std::string, std::int64_t> samples;
  for (const dataset::ShardRecord& record : manifest.shards) samples[record.split] += record.num_samples;
  EXPECT_EQ(samples["train"], 6);
  EXPECT_EQ(samples["test"], 400);
  // Identity i's betas are the animal's toy i.
  const body::AnimalIdentities toys = *body::load_animal_identities(body::default_animal_path());
  std::map<std::string, std::vector<std::byte>> arrays = split_arrays(dir / "d", "test");
  const auto* index = reinterpret_cast<const std::int32_t*>(arrays["identity/index"].data());
  const auto* betas = reinterpret_cast<const float*>(arrays["identity/betas"].data());
  for (int n = 0; n < 400; n += 37) {
    const int toy = index[2 * n];
    for (int k = 0; k < 41; ++k) EXPECT_EQ(betas[41 * n + k], toys.toys_betas(toy, k)) << n;
  }
  run_ok({"verify", (dir / "d").string(), "--model", "default-animal", "--sample", "20"});
  // The human has no toys.
  EXPECT_TRUE(fails_with(smplsynth({"generate", "--preset", "smal", "--triplets", "6", "--out",
                                    (dir / "h").string(), "--quiet"}),
                         1, {"written for another skeleton"}));
}

}  // namespace
}  // namespace smplsynth::cli
