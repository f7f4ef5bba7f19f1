// `smplsynth weights convert` and `smplsynth weights info`, run in-process: a checkpoint and its
// HDF5 conversion hold the same tensors bit for bit and give the same network output.
#include <gtest/gtest.h>

#include "cli/run_smplsynth.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/io/npz.hpp"
#include "smplsynth/io/torch_checkpoint.hpp"
#include "smplsynth/transfer/npt_network.hpp"
#include "smplsynth/transfer/weights_file.hpp"
#include "support/test_data.hpp"
#include "support/weights_files.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::data_path;
using smplsynth::testing::ScratchDir;

using smplsynth::testing::transfer_fixture;

// What `weights info` prints from the "network:" line on, without the HDF5 attributes: the part
// that depends only on the tensors.
std::string tensor_part(const std::string& info) {
  const std::size_t network = info.find("network:");
  const std::size_t listing = info.find("tensors (key");
  const std::size_t attributes = info.find("attributes:");
  EXPECT_NE(network, std::string::npos) << info;
  EXPECT_NE(listing, std::string::npos) << info;
  return info.substr(network, (attributes != std::string::npos ? attributes : listing) - network) +
         info.substr(listing);
}

void expect_same_tensors(const io::StateDict& a, const io::StateDict& b) {
  ASSERT_EQ(a.tensors.size(), b.tensors.size());
  for (const io::NamedTensor& t : a.tensors) {
    const io::NdArray* other = b.find(t.key);
    ASSERT_NE(other, nullptr) << t.key;
    EXPECT_EQ(other->dtype, t.array.dtype) << t.key;
    EXPECT_EQ(other->shape, t.array.shape) << t.key;
    EXPECT_EQ(other->data, t.array.data) << t.key;
  }
}

TEST(WeightsCli, ConvertAndInfoRoundTrip) {
  ScratchDir dir;
  for (const std::string variant : {"original", "maxpool"}) {
    const std::string legacy = transfer_fixture("small_" + variant + ".legacy.pt");
    const std::string zip = transfer_fixture("small_" + variant + ".zip.pt");
    const std::string a = (dir / "a.h5").string(), b = (dir / "b.hdf5").string(),
                      c = (dir / "c.h5").string();
    const Result converted = smplsynth({"weights", "convert", legacy, a});
    ASSERT_EQ(converted.status, 0) << converted.err;
    EXPECT_NE(converted.out.find("9117 parameters"), std::string::npos) << converted.out;
    ASSERT_EQ(smplsynth({"weights", "convert", zip, b, "--quiet"}).status, 0);
    ASSERT_EQ(smplsynth({"weights", "convert", a, c, "--quiet"}).status, 0);  // HDF5 → HDF5

    // The same tensors in all five files (both checkpoints hold the same network).
    const io::StateDict checkpoint = io::read_torch_checkpoint(legacy);
    for (const std::string& file : {zip, a, b, c})
      expect_same_tensors(checkpoint, transfer::read_weights_state_dict(file));

    // info lists the same network and tensors for the checkpoint and its conversions.
    const Result info_ckpt = smplsynth({"weights", "info", legacy});
    const Result info_h5 = smplsynth({"weights", "info", a});
    ASSERT_EQ(info_ckpt.status, 0) << info_ckpt.err;
    ASSERT_EQ(info_h5.status, 0) << info_h5.err;
    EXPECT_NE(info_ckpt.out.find("PyTorch legacy (< 1.6)"), std::string::npos);
    EXPECT_NE(info_h5.out.find("format:      smplsynth HDF5"), std::string::npos);
    EXPECT_NE(info_h5.out.find("network:     NPT, encoder 3→8→16→32, decoder 35→35→17→8→3, "
                               "9117 parameters"),
              std::string::npos)
        << info_h5.out;
    EXPECT_NE(info_h5.out.find("source_file      " + legacy), std::string::npos) << info_h5.out;
    EXPECT_NE(info_h5.out.find("encoder.conv1.weight"), std::string::npos);
    EXPECT_EQ(tensor_part(info_ckpt.out), tensor_part(info_h5.out));
    EXPECT_EQ(tensor_part(info_ckpt.out), tensor_part(smplsynth({"weights", "info", zip}).out));

    // And the network from either gives the same output, bit for bit.
    const io::NpzArrays pairs = io::read_npz(data_path("transfer") / "small_pairs.npz");
    const std::vector<float> id = io::to_c_order<float>(pairs.at("identity"), "identity");
    const Eigen::Map<const RowMatrixXf> identity(id.data(), 300, 3);
    const transfer::NptVariant v = transfer::parse_npt_variant(variant, "variant");
    transfer::NptNetwork from_ckpt(transfer::load_npt_weights(legacy), v);
    transfer::NptNetwork from_h5(transfer::load_npt_weights(c), v);
    EXPECT_EQ(from_ckpt.transfer(identity, identity), from_h5.transfer(identity, identity));
  }
}

TEST(WeightsCli, ConvertRefusesWhatIsNotAnNptNetwork) {
  ScratchDir dir;
  const std::string out = (dir / "o.h5").string();
  const Result other = smplsynth({"weights", "convert", transfer_fixture("other_architecture.zip.pt"), out});
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find("missing key 'encoder.conv1.weight'"), std::string::npos) << other.err;
  const Result extension =
      smplsynth({"weights", "convert", transfer_fixture("small_original.zip.pt"), (dir / "o.pt").string()});
  EXPECT_EQ(extension.status, 1);
  EXPECT_NE(extension.err.find("o.pt: the output must end in .h5"), std::string::npos);
  // Converting a file onto itself would destroy it.
  ASSERT_EQ(smplsynth({"weights", "convert", transfer_fixture("small_original.zip.pt"), out}).status, 0);
  const Result self = smplsynth({"weights", "convert", out, out});
  EXPECT_EQ(self.status, 1);
  EXPECT_NE(self.err.find("output: " + out + " is the input " + out), std::string::npos)
      << self.err;
  EXPECT_EQ(transfer::load_npt_weights(out).parameter_count(), 9117);
  EXPECT_FALSE(std::filesystem::exists(dir / "o.pt"));
  EXPECT_EQ(smplsynth({"weights", "convert", transfer_fixture("small_original.zip.pt")}).status, 2);
}

TEST(WeightsCli, InfoDescribesOtherNetworksAndRefusesBrokenFiles) {
  const Result other = smplsynth({"weights", "info", transfer_fixture("other_architecture.zip.pt")});
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_NE(other.out.find("not an NPT network"), std::string::npos) << other.out;
  EXPECT_NE(other.out.find("0.weight"), std::string::npos);
  EXPECT_NE(other.out.find("(4,3,1)"), std::string::npos);

  ScratchDir dir;
  smplsynth::testing::write_truncated_copy(transfer_fixture("small_original.legacy.pt"), dir / "cut.pt",
                                           30000);
  const Result cut = smplsynth({"weights", "info", (dir / "cut.pt").string()});
  EXPECT_EQ(cut.status, 1);
  EXPECT_NE(cut.err.find("cut.pt"), std::string::npos) << cut.err;
  smplsynth::testing::write_bytes(dir / "notes.txt", "weights\n");
  const Result text = smplsynth({"weights", "info", (dir / "notes.txt").string()});
  EXPECT_EQ(text.status, 1);
  EXPECT_NE(text.err.find("not a weights file"), std::string::npos) << text.err;
}

}  // namespace
}  // namespace smplsynth::cli
