// The evaluation protocols of pose-transfer papers on NPT's data (30 identities × 800 poses), as
// named split sets for `generate --protocol` (docs/protocols.md): the identities and poses each
// paper trains and tests on, and its published test list where it published one.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/dataset/plan.hpp"

namespace smplsynth::dataset {

// How a paper's PMD treats the vertices before the squared error (transfer/metrics.hpp).
enum class PmdConvention {
  kBoundingBoxCentred,  // NPT's: both meshes centred on their bounding boxes
  kScaleNormalised,     // FF-PTNet's: centred, then divided by half the largest extent
};

struct ProtocolTest {
  std::string split;          // "test", "test-seen", ...
  IdSet identities, poses;    // where its triplets are drawn when there is no list
  std::int64_t triplets = 0;  // drawn triplets (no list)
  std::string list;           // the published list's file under protocols/, or "" (drawn)
};

struct Protocol {
  std::string name;    // "3d-corenet"
  Preset bodies;       // the preset whose bodies it splits: kNpt (humans) or kSmal (animals)
  std::string paper;   // "3D-CoreNet (Song et al., ACM MM 2021)"
  std::string source;  // the repository and commit the facts were read from
  IdSet train_identities, train_poses;
  std::vector<ProtocolTest> tests;
  PmdConvention pmd = PmdConvention::kBoundingBoxCentred;
};

// npt, 3d-corenet, mapconnet, x-dualnet, ff-ptnet (humans); 3d-corenet-smal (animals).
std::span<const Protocol> protocols();
// The protocol `name`; RequestError("protocol", ...) naming the known ones (and the closest).
const Protocol& find_protocol(std::string_view name);

// The folder of the published lists: $SMPLSYNTH_PROTOCOLS_DIR, else share/smplsynth/protocols.
std::filesystem::path protocol_lists_dir();
// The triplets of a published list: lines "id{a}_{p}.obj id{b}_{q}.obj id{a}_{q}.obj" (identity
// mesh, pose mesh, ground truth), or "toy_{a}_{p}.ply toy_{b}_{q}.ply toy_{a}_{q}.ply" (animals), LF or CRLF, blank lines allowed only at the end. Error naming
// the file and line on anything else (the line quoted with its control bytes escaped) and on a
// triplet listed twice (naming both lines).
std::vector<TripletDraw> read_triplet_list(const std::filesystem::path& path);

// The splits of `protocol`: "train" with `train_triplets` drawn triplets, then its tests.
std::vector<SplitPlan> protocol_splits(const Protocol& protocol, std::int64_t train_triplets);

}  // namespace smplsynth::dataset
