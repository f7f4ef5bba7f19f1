#include "smplsynth/body/model_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"
#include "support/test_data.hpp"

namespace smplsynth::body {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;

void expect_same_arrays(const ModelArrays& a, const ModelArrays& b) {
  EXPECT_EQ(a.v_template, b.v_template);
  EXPECT_EQ(a.shapedirs, b.shapedirs);
  EXPECT_EQ(a.posedirs, b.posedirs);
  EXPECT_EQ(RowMatrixXf(a.j_regressor), RowMatrixXf(b.j_regressor));
  EXPECT_EQ(RowMatrixXf(a.weights), RowMatrixXf(b.weights));
  EXPECT_EQ(a.parents, b.parents);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.joint_names, b.joint_names);
}

TEST(ModelFile, PickleAndNpzFixturesHoldTheSameModel) {
  // The three fixtures were written from one set of arrays (tools/fixtures/make_model_fixtures.py):
  // Python 2-style pickle, Python 3 pickle (Fortran-order shapedirs, new scipy paths), npz.
  const Model npz = load_model(data_path("tiny_model.npz"));
  const Model py2 = load_model(data_path("tiny_model_py2.pkl"));
  const Model py3 = load_model(data_path("tiny_model_py3.pkl"));
  expect_same_arrays(npz.arrays(), py2.arrays());
  expect_same_arrays(npz.arrays(), py3.arrays());
  EXPECT_EQ(npz.arrays().parents[0], -1);  // 4294967295 in the pickles, -1 in the npz
  EXPECT_EQ(detect_model_format(data_path("tiny_model.npz")), ModelFileFormat::kNpz);
  EXPECT_EQ(detect_model_format(data_path("tiny_model_py2.pkl")), ModelFileFormat::kPickle);
}

TEST(ModelFile, KnownValuesFromTheFixture) {
  // Independent of our reader: J_regressor rows of the fixture are convex combinations.
  const ModelArrays a = load_model(data_path("tiny_model_py2.pkl")).arrays();
  for (int j = 0; j < 24; ++j)
    EXPECT_FLOAT_EQ(a.j_regressor.row(j).sum(), 1.0f) << j;
  for (int v = 0; v < 42; ++v)
    EXPECT_FLOAT_EQ(a.weights.row(v).sum(), 1.0f) << v;
  EXPECT_EQ(a.parents[15], 12);
}

TEST(ModelFile, ConvertGivesTheSameBytesFromPickleAndNpz) {
  ScratchDir dir;
  save_model_npz(load_model(data_path("tiny_model_py2.pkl")), dir / "a.npz");
  save_model_npz(load_model(data_path("tiny_model.npz")), dir / "b.npz");
  save_model_npz(load_model(data_path("tiny_model_py3.pkl")), dir / "c.npz");
  const auto a = io::read_file_bytes(dir / "a.npz");
  EXPECT_EQ(a, io::read_file_bytes(dir / "b.npz"));
  EXPECT_EQ(a, io::read_file_bytes(dir / "c.npz"));

  // The canonical file: float32, dense J_regressor, uint32 kintree_table with the official root.
  const io::NpzArrays canonical = io::read_npz(dir / "a.npz");
  EXPECT_EQ(canonical.at("v_template").dtype, io::DType::kFloat32);
  EXPECT_EQ(canonical.at("posedirs").shape, (std::vector<std::int64_t>{42, 3, 207}));
  EXPECT_EQ(canonical.at("J_regressor").shape, (std::vector<std::int64_t>{24, 42}));
  EXPECT_EQ(canonical.at("kintree_table").dtype, io::DType::kUInt32);
  EXPECT_EQ(io::to_c_order<std::int64_t>(canonical.at("kintree_table"), "")[0], 4294967295);
  expect_same_arrays(load_model(dir / "a.npz").arrays(),
                     load_model(data_path("tiny_model.npz")).arrays());
  EXPECT_EQ(io::to_strings(canonical.at("joint_names"), "")[18], "left_elbow");
}

TEST(ModelFile, JointNamesTravelWithTheModel) {
  ScratchDir dir;
  ModelArrays a = load_model(data_path("tiny_model.npz")).arrays();
  a.joint_names[0] = "root";
  save_model_npz(Model(a, "renamed"), dir / "named.npz");
  EXPECT_EQ(load_model(dir / "named.npz").arrays().joint_names, a.joint_names);

  io::NpzArrays arrays = io::read_npz(dir / "named.npz");
  const std::vector<std::string> short_list = {"a", "b"};
  arrays["joint_names"] = io::make_text_array(short_list);
  io::write_npz(dir / "bad.npz", arrays);
  EXPECT_TRUE(throws_error_with([&] { load_model(dir / "bad.npz"); },
                                {"bad.npz: joint_names", "expected 24 names, got 2"}));
  arrays["joint_names"] = arrays.at("v_template");
  io::write_npz(dir / "bad.npz", arrays);
  EXPECT_TRUE(
      throws_error_with([&] { load_model(dir / "bad.npz"); }, {"bad.npz: joint_names", "text"}));
}

// The fixture's arrays, for writing variants of it.
io::NpzArrays fixture_arrays() {
  return io::read_npz(data_path("tiny_model.npz"));
}

std::filesystem::path write_variant(const ScratchDir& dir, const io::NpzArrays& arrays) {
  const auto path = dir / "variant.npz";
  io::write_npz(path, arrays);
  return path;
}

TEST(ModelFile, AcceptsAnyNumberOfShapeComponents) {
  // 300 components (SMPL v1.1) whose first 10 are the fixture's: the first betas use those.
  ScratchDir dir;
  io::NpzArrays arrays = fixture_arrays();
  const std::vector<double> ten = io::to_c_order<double>(arrays.at("shapedirs"), "");
  std::vector<double> wide(42 * 3 * 300, 0.25);
  for (int n = 0; n < 42 * 3; ++n)
    for (int k = 0; k < 10; ++k)
      wide[n * 300 + k] = ten[n * 10 + k];
  arrays["shapedirs"] = io::make_ndarray<double>(wide, {42, 3, 300});
  const Model model = load_model(write_variant(dir, arrays));
  EXPECT_EQ(model.shape_count(), 300);
  EXPECT_EQ(RowMatrixXf(model.arrays().shapedirs.leftCols(10)),
            load_model(data_path("tiny_model.npz")).arrays().shapedirs);
}

TEST(ModelFile, AcceptsRootParentMinusOneAndAnyFaceIntegerType) {
  ScratchDir dir;
  io::NpzArrays arrays = fixture_arrays();
  std::vector<std::uint32_t> table(48);
  for (int j = 0; j < 24; ++j) {
    table[j] = j == 0 ? 4294967295u
                      : static_cast<std::uint32_t>(
                            load_model(data_path("tiny_model.npz")).arrays().parents[j]);
    table[24 + j] = static_cast<std::uint32_t>(j);
  }
  arrays["kintree_table"] = io::make_ndarray<std::uint32_t>(table, {2, 24});
  const std::vector<std::int64_t> faces = io::to_c_order<std::int64_t>(arrays.at("f"), "");
  const std::vector<std::int32_t> faces32(faces.begin(), faces.end());
  arrays["f"] = io::make_ndarray<std::int32_t>(faces32, {80, 3});
  expect_same_arrays(load_model(write_variant(dir, arrays)).arrays(),
                     load_model(data_path("tiny_model.npz")).arrays());
}

TEST(ModelFile, ErrorsNameTheFileAndTheKey) {
  ScratchDir dir;
  const std::string file = (dir / "variant.npz").string();
  {
    io::NpzArrays arrays = fixture_arrays();
    arrays.erase("weights");
    const auto path = write_variant(dir, arrays);
    EXPECT_TRUE(throws_error_with([&] { load_model(path); }, {file, "missing key 'weights'"}));
  }
  {
    io::NpzArrays arrays = fixture_arrays();
    std::vector<double> posedirs(42 * 3 * 200, 0.0);
    arrays["posedirs"] = io::make_ndarray<double>(posedirs, {42, 3, 200});
    const auto path = write_variant(dir, arrays);
    EXPECT_TRUE(throws_error_with([&] { load_model(path); },
                                  {file + ": posedirs: expected (42,3,207), got (42,3,200)"}));
  }
  {
    io::NpzArrays arrays = fixture_arrays();
    std::vector<double> v = io::to_c_order<double>(arrays.at("v_template"), "");
    v[7] = std::nan("");
    arrays["v_template"] = io::make_ndarray<double>(v, {42, 3});
    const auto path = write_variant(dir, arrays);
    EXPECT_TRUE(throws_error_with([&] { load_model(path); }, {file + ": v_template", "NaN"}));
  }
  {
    io::NpzArrays arrays = fixture_arrays();
    std::vector<double> f(80 * 3, 1.0);
    arrays["f"] = io::make_ndarray<double>(f, {80, 3});
    const auto path = write_variant(dir, arrays);
    EXPECT_TRUE(throws_error_with([&] { load_model(path); }, {file + ": f", "integer"}));
  }
  {
    io::NpzArrays arrays = fixture_arrays();
    std::vector<double> v(42 * 2, 0.0);
    arrays["v_template"] = io::make_ndarray<double>(v, {42, 2});
    const auto path = write_variant(dir, arrays);
    EXPECT_TRUE(
        throws_error_with([&] { load_model(path); }, {file + ": v_template", "expected (V,3)"}));
  }
}

TEST(ModelFile, MalformedFilesGiveErrorsNotCrashes) {
  ScratchDir dir;
  smplsynth::testing::write_bytes(dir / "text.pkl", "hello, I am not a model");
  EXPECT_TRUE(throws_error_with([&] { load_model(dir / "text.pkl"); },
                                {"text.pkl", "not an SMPL model file"}));
  EXPECT_TRUE(
      throws_error_with([&] { load_model(dir / "absent.npz"); }, {"absent.npz", "no such file"}));

  // Every truncation of the pickle fails cleanly with the file's name.
  const auto bytes = io::read_file_bytes(data_path("tiny_model_py2.pkl"));
  for (const std::size_t keep :
       {std::size_t{1}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    const auto path = dir / "cut.pkl";
    smplsynth::testing::write_bytes(
        path, std::string_view(reinterpret_cast<const char*>(bytes.data()), keep));
    EXPECT_TRUE(throws_error_with([&] { load_model(path); }, {"cut.pkl"})) << keep;
  }
  const auto zip = io::read_file_bytes(data_path("tiny_model.npz"));
  smplsynth::testing::write_bytes(
      dir / "cut.npz", std::string_view(reinterpret_cast<const char*>(zip.data()), zip.size() / 2));
  EXPECT_TRUE(throws_error_with([&] { load_model(dir / "cut.npz"); }, {"cut.npz"}));
}

TEST(ModelFile, SaveIsAtomic) {
  // A failed write leaves nothing behind, and never a partial file at the destination.
  ScratchDir dir;
  const Model model = load_model(data_path("tiny_model.npz"));
  EXPECT_TRUE(
      throws_error_with([&] { save_model_npz(model, dir / "missing" / "m.npz"); }, {"m.npz"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace smplsynth::body
