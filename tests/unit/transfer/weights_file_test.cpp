// Tests for smplsynth/transfer/weights_file.hpp: format detection, the HDF5 weights format
// (written, then read back both by our reader and by io::hdf5 as docs/weights-format.md says),
// and the errors for files that are not, or not quite, NPT weights.
#include "smplsynth/transfer/weights_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/io/torch_checkpoint.hpp"
#include "support/hostile_hdf5.hpp"
#include "support/test_data.hpp"
#include "support/weights_files.hpp"

namespace smplsynth::transfer {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;
using smplsynth::testing::write_raw_hdf5_weights;
using smplsynth::testing::write_truncated_copy;

std::filesystem::path fixture(std::string_view name) {
  return data_path("transfer") / name;
}

const WeightsSource kSource{"ckpt.pt", "PyTorch zip (>= 1.6)", std::string(64, '0')};

// The tensor under `key`; fails the test when there is none.
const io::NdArray& tensor(const io::StateDict& dict, std::string_view key) {
  const io::NdArray* array = dict.find(key);
  EXPECT_NE(array, nullptr) << key;
  static const io::NdArray none;
  return array ? *array : none;
}

TEST(WeightsFile, DetectsEachFormatByItsBytes) {
  EXPECT_EQ(detect_weights_format(fixture("small_original.legacy.pt")),
            WeightsFormat::kTorchLegacy);
  EXPECT_EQ(detect_weights_format(fixture("small_original.zip.pt")), WeightsFormat::kTorchZip);
  ScratchDir dir;
  write_hdf5_weights(dir / "w.pt", load_npt_weights(fixture("small_original.zip.pt")), kSource);
  EXPECT_EQ(detect_weights_format(dir / "w.pt"), WeightsFormat::kHdf5);  // not by its name
  smplsynth::testing::write_bytes(dir / "notes.txt", "encoder.conv1.weight = 3\n");
  EXPECT_TRUE(throws_error_with([&] { detect_weights_format(dir / "notes.txt"); },
                                {"notes.txt", "not a weights file"}));
}

// A weights path that is a FIFO is refused at once: sniffing its format must not wait for a writer.
TEST(WeightsFile, AFifoIsRefusedNotWaitedOn) {
  ScratchDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo.pt").c_str(), 0600), 0);
  EXPECT_TRUE(throws_error_with([&] { load_npt_weights(dir / "fifo.pt"); },
                                {"fifo.pt", "not a regular file"}));
}

TEST(WeightsFile, Hdf5HoldsTheCheckpointsTensorsBitForBit) {
  ScratchDir dir;
  for (const char* name : {"small_original.legacy.pt", "small_maxpool.zip.pt"}) {
    const io::StateDict checkpoint = io::read_torch_checkpoint(fixture(name));
    write_hdf5_weights(dir / "w.h5", load_npt_weights(fixture(name)), kSource);
    const io::StateDict back = read_weights_state_dict(dir / "w.h5");
    ASSERT_EQ(back.tensors.size(), checkpoint.tensors.size()) << name;
    for (const io::NamedTensor& t : checkpoint.tensors) {
      const io::NdArray& stored = tensor(back, t.key);
      EXPECT_EQ(stored.dtype, io::DType::kFloat32) << t.key;
      EXPECT_EQ(stored.shape, t.array.shape) << t.key;  // PyTorch's (Cout,Cin,1) and (Cout,)
      EXPECT_EQ(stored.data, t.array.data) << t.key;
    }
  }
}

TEST(WeightsFile, Hdf5LayoutIsAsDocumented) {
  // Read with the generic HDF5 layer, as h5py would: root attributes and /parameters/<key>.
  ScratchDir dir;
  const NptWeights weights = load_npt_weights(fixture("small_original.zip.pt"));
  write_hdf5_weights(dir / "w.h5", weights, kSource);
  const io::hdf5::Group root = io::hdf5::File::open(dir / "w.h5").root();
  EXPECT_EQ(root.string_attribute("format"), "smplsynth-npt-weights");
  EXPECT_EQ(root.integer_attribute("format_version"), 1);
  EXPECT_EQ(root.string_attribute("architecture"), "npt");
  EXPECT_EQ(root.integer_attribute("parameter_count"), 9117);
  EXPECT_EQ(root.string_attribute("widths"), "encoder 3→8→16→32, decoder 35→35→17→8→3");
  EXPECT_EQ(root.string_attribute("source_file"), "ckpt.pt");
  const io::hdf5::Group parameters = root.open_group("parameters");
  EXPECT_EQ(parameters.children().size(), 68u);
  const io::hdf5::Dataset conv = parameters.open_dataset("decoder.spadain_block2.conv_res.weight");
  EXPECT_EQ(conv.dtype(), io::DType::kFloat32);
  EXPECT_EQ(conv.shape(), (std::vector<std::int64_t>{17, 17, 1}));
  EXPECT_EQ(parameters.open_dataset("encoder.conv3.bias").shape(), (std::vector<std::int64_t>{32}));
}

TEST(WeightsFile, TruncatedFilesAreErrorsNamingThem) {
  ScratchDir dir;
  write_hdf5_weights(dir / "w.h5", load_npt_weights(fixture("small_original.zip.pt")), kSource);
  for (const std::filesystem::path& whole :
       {fixture("small_original.legacy.pt"), fixture("small_original.zip.pt"), dir / "w.h5"}) {
    const std::filesystem::path cut = dir / ("cut-" + whole.filename().string());
    write_truncated_copy(whole, cut, std::filesystem::file_size(whole) / 2);
    EXPECT_TRUE(throws_error_with([&] { load_npt_weights(cut); }, {cut.string()}));
  }
}

TEST(WeightsFile, ForeignHdf5FilesAreRefused) {
  ScratchDir dir;
  const io::StateDict dict = io::read_torch_checkpoint(fixture("small_original.zip.pt"));
  {
    io::hdf5::File file = io::hdf5::File::create(dir / "plain.h5");
    file.close();
  }
  EXPECT_TRUE(throws_error_with([&] { read_weights_state_dict(dir / "plain.h5"); },
                                {"plain.h5", "not smplsynth weights", "no 'format' attribute"}));
  write_raw_hdf5_weights(dir / "shard.h5", dict, "smplsynth-shard");
  EXPECT_TRUE(throws_error_with([&] { read_weights_state_dict(dir / "shard.h5"); },
                                {"shard.h5", "format: expected \"smplsynth-npt-weights\""}));
  write_raw_hdf5_weights(dir / "v2.h5", dict, "smplsynth-npt-weights", 2);
  EXPECT_TRUE(throws_error_with([&] { read_weights_state_dict(dir / "v2.h5"); },
                                {"format_version: expected 1, got 2", "newer smplsynth"}));
  write_raw_hdf5_weights(dir / "unet.h5", dict, "smplsynth-npt-weights", 1, "unet");
  EXPECT_TRUE(throws_error_with([&] { read_weights_state_dict(dir / "unet.h5"); },
                                {"architecture: expected \"npt\", got \"unet\""}));
}

TEST(WeightsFile, ParametersFromOtherFilesAreRefused) {
  ScratchDir dir;
  io::StateDict dict = io::read_torch_checkpoint(fixture("small_original.zip.pt"));
  const io::NamedTensor first = dict.tensors.front();
  write_raw_hdf5_weights(dir / "linked.h5", dict);
  testing::put_external_link(dir / "linked.h5", "/parameters/" + first.key, "/etc/passwd", "/x");
  EXPECT_TRUE(throws_error_with(
      [&] { read_weights_state_dict(dir / "linked.h5"); },
      {"linked.h5:/parameters/" + first.key, "an external link to /etc/passwd:/x"}));
  // The same parameter as a virtual dataset: its rows would come from the file it names.
  dict.tensors.erase(dict.tensors.begin());
  write_raw_hdf5_weights(dir / "virtual.h5", dict);
  {
    io::hdf5::File file =
        io::hdf5::File::open(dir / "virtual.h5", io::hdf5::File::Mode::kReadWrite);
    const std::vector<io::hdf5::VirtualSource> sources{
        {"/etc/passwd", "/x", 0, first.array.shape.at(0)}};
    file.root()
        .open_group(kWeightsGroup)
        .create_virtual_dataset(first.key, first.array.dtype, first.array.shape, sources);
    file.close();
  }
  EXPECT_TRUE(throws_error_with([&] { read_weights_state_dict(dir / "virtual.h5"); },
                                {"virtual.h5:/parameters/" + first.key,
                                 "a virtual dataset (its rows come from /etc/passwd:/x)"}));
}

TEST(WeightsFile, Hdf5KeysAreCheckedLikeACheckpoints) {
  ScratchDir dir;
  io::StateDict dict = io::read_torch_checkpoint(fixture("small_original.zip.pt"));
  io::StateDict missing = dict;
  std::erase_if(missing.tensors, [](const auto& t) { return t.key == "decoder.conv2.bias"; });
  write_raw_hdf5_weights(dir / "missing.h5", missing);
  EXPECT_TRUE(throws_error_with([&] { load_npt_weights(dir / "missing.h5"); },
                                {"missing.h5", "missing key 'decoder.conv2.bias'", "(17,)"}));

  io::StateDict wide = dict;
  for (io::NamedTensor& t : wide.tensors)
    if (t.key == "decoder.spadain_block3.spadain2.conv_bias.weight")
      t.array = io::make_ndarray<float>(std::vector<float>(8 * 4), {8, 4, 1});
  write_raw_hdf5_weights(dir / "shape.h5", wide);
  EXPECT_TRUE(throws_error_with([&] { load_npt_weights(dir / "shape.h5"); },
                                {"shape.h5: decoder.spadain_block3.spadain2.conv_bias.weight",
                                 "expected shape (8,3,1), got (8,4,1)"}));

  io::StateDict doubles = dict;
  for (io::NamedTensor& t : doubles.tensors)
    if (t.key == "encoder.conv1.weight")
      t.array = io::make_ndarray<double>(std::vector<double>(24, 0.5), {8, 3, 1});
  write_raw_hdf5_weights(dir / "f64.h5", doubles);
  EXPECT_TRUE(throws_error_with([&] { load_npt_weights(dir / "f64.h5"); },
                                {"f64.h5: encoder.conv1.weight", "expected float32, got float64"}));
}

TEST(WeightsFile, AFailedWriteLeavesNoFile) {
  ScratchDir dir;
  const std::filesystem::path out = dir / "no-such-folder" / "w.h5";
  EXPECT_TRUE(throws_error_with(
      [&] { write_hdf5_weights(out, load_npt_weights(fixture("small_original.zip.pt")), kSource); },
      {"w.h5.partial"}));
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace smplsynth::transfer
