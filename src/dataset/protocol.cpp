#include "smplsynth/dataset/protocol.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <regex>
#include <string>
#include <string_view>

#include "smplsynth/core/data_files.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/printable.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::dataset {
namespace {

IdSet ids(std::int64_t first, std::int64_t last_inclusive) {
  return IdSet::interval(first, last_inclusive + 1);
}

IdSet outside_200_599() {
  IdSet set;
  set.ranges = {{0, 200}, {600, 800}};
  return set;
}

// Increasing ids as the fewest ranges (consecutive ids in one).
IdSet of_ids(std::initializer_list<std::int64_t> members) {
  IdSet set;
  for (const std::int64_t id : members) {
    if (!set.ranges.empty() && set.ranges.back().last == id)
      ++set.ranges.back().last;
    else
      set.ranges.push_back({id, id + 1});
  }
  return set;
}

// 3D-CoreNet's id_num (data/animal_data.py): the toys it trains on.
IdSet smal_train_toys() {
  return of_ids({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 21, 23, 24, 26, 27, 28, 29,
                 30, 31, 34, 35, 38, 39});
}
// The other 12, those of its animal_test_list.
IdSet smal_test_toys() {
  return of_ids({16, 17, 18, 19, 20, 22, 25, 32, 33, 36, 37, 40});
}

// Read from each paper's repository (docs/protocols.md gives the files and lines).
const std::vector<Protocol>& all_protocols() {
  static const std::vector<Protocol> kProtocols{
      {"npt",
       Preset::kNpt,
       "NPT (Wang et al., CVPR 2020)",
       "jiashunwang/Neural-Pose-Transfer@bd62eef7bad6752ae6cab7fa40bc1935e4dfeec6",
       ids(0, 15),
       ids(200, 599),
       {{"test-seen", ids(16, 29), ids(200, 599), kNptTestTriplets, ""},
        {"test-unseen", ids(16, 29), outside_200_599(), kNptTestTriplets, ""}},
       PmdConvention::kBoundingBoxCentred},
      {"3d-corenet",
       Preset::kNpt,
       "3D-CoreNet (Song et al., NeurIPS 2021)",
       "ChaoyueSong/3d-corenet@f45a49cef5786c74f191f1bc93a18f0f8163e0b6",
       ids(0, 14),
       ids(200, 599),
       {{"test", ids(16, 29), ids(600, 799), 0, "3d-corenet-human_test_list"}},
       PmdConvention::kBoundingBoxCentred},
      {"mapconnet",
       Preset::kNpt,
       "MAPConNet (Sun et al., ICCV 2023)",
       "justin941208/MAPConNet@f8e1dd5c516c4c0076f68a3950f6f9cab08622e1",
       ids(0, 15),
       ids(200, 599),
       {{"test", ids(16, 29), ids(600, 799), 0, "3d-corenet-human_test_list"}},
       PmdConvention::kBoundingBoxCentred},
      {"x-dualnet",
       Preset::kNpt,
       "X-DualNet (Song et al., TPAMI 2023)",
       "ChaoyueSong/X-DualNet@9717a7364d2abf3433bba8c35a3fc59498c18d34",
       ids(0, 14),
       ids(200, 599),
       {{"test", ids(21, 29), ids(0, 199), 0, "x-dualnet-human_test_list"}},
       PmdConvention::kBoundingBoxCentred},
      {"ff-ptnet",
       Preset::kNpt,
       "FF-PTNet (arXiv 2305.14951)",
       "YikiDragon/FF-PTNet@340f13e5d5d55a0d729eae54b13a39ef8a454485",
       ids(0, 15),
       ids(0, 399),
       {{"test", ids(16, 29), ids(400, 799), 400, ""}},
       PmdConvention::kScaleNormalised},
      // SMAL animals: the 29 train toys of data/animal_data.py × poses 0-399, and the published
      // list over the other 12 toys and poses 400-599 (the same list in MAPConNet and X-DualNet).
      {"3d-corenet-smal",
       Preset::kSmal,
       "3D-CoreNet (Song et al., NeurIPS 2021), SMAL animals",
       "ChaoyueSong/3d-corenet@a09d163f86f9bac325b6b0c51df5a5f0ed4ca0b3",
       smal_train_toys(),
       ids(0, 399),
       {{"test", smal_test_toys(), ids(400, 599), 0, "3d-corenet-animal_test_list"}},
       PmdConvention::kBoundingBoxCentred},
  };
  return kProtocols;
}

// A matched run of 1 to 9 digits (the pattern guarantees it) as a number.
std::int64_t number(const std::ssub_match& match) {
  return std::stoll(match.str());
}

// The lines of a list file, split at '\n': a CRLF line end counts as '\n' (a list saved on
// Windows), and the blank lines at its end are dropped (an editor's newline after the last line).
// A blank line before a triplet line stays, to be refused: line k is the list's triplet k.
std::vector<std::string> list_lines(std::string_view text) {
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string_view line = text.substr(start, end - start);
    if (line.ends_with('\r') && end < text.size()) line.remove_suffix(1);
    lines.emplace_back(line);
    start = end + 1;
  }
  while (!lines.empty() && lines.back().empty())
    lines.pop_back();
  return lines;
}

// One line "id{a}_{p}.obj id{b}_{q}.obj id{a}_{q}.obj" as the triplet (a, p, b, q); Error at
// `where` ("list:3") quoting the line, its control bytes escaped, on anything else.
TripletDraw parse_triplet_line(const std::string& line, const std::string& where) {
  static const std::regex kLine(
      R"(id(\d{1,9})_(\d{1,9})\.obj id(\d{1,9})_(\d{1,9})\.obj id(\d{1,9})_(\d{1,9})\.obj)");
  static const std::regex kAnimalLine(
      R"(toy_(\d{1,9})_(\d{1,9})\.ply toy_(\d{1,9})_(\d{1,9})\.ply toy_(\d{1,9})_(\d{1,9})\.ply)");
  std::smatch m;
  if (!std::regex_match(line, m, kLine) && !std::regex_match(line, m, kAnimalLine))
    fail(where,
         "expected \"id{a}_{p}.obj id{b}_{q}.obj id{a}_{q}.obj\" or \"toy_{a}_{p}.ply "
         "toy_{b}_{q}.ply toy_{a}_{q}.ply\" (identity, pose, ground truth), got \"" +
             printable(line) + "\"");
  const TripletDraw t{number(m[1]), number(m[2]), number(m[3]), number(m[4])};
  if (number(m[5]) != t.identity || number(m[6]) != t.pose)
    fail(where, "the ground truth must be the identity (id" + std::to_string(t.identity) +
                    ") in the pose mesh's pose (" + std::to_string(t.pose) + ")");
  return t;
}

}  // namespace

std::span<const Protocol> protocols() {
  return all_protocols();
}

const Protocol& find_protocol(std::string_view name) {
  std::vector<std::string> names;
  for (const Protocol& protocol : all_protocols()) {
    if (protocol.name == name) return protocol;
    names.push_back(protocol.name);
  }
  throw RequestError("protocol", unknown_name("protocol", name, names));
}

std::filesystem::path protocol_lists_dir() {
  return find_data_path("share/smplsynth/protocols", "SMPLSYNTH_PROTOCOLS_DIR",
                        "published test lists",
                        "set SMPLSYNTH_PROTOCOLS_DIR to the protocols/ folder of the source tree");
}

std::vector<TripletDraw> read_triplet_list(const std::filesystem::path& path) {
  const std::vector<std::byte> bytes = io::read_file_bytes(path);
  const std::string text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  std::vector<TripletDraw> triplets;
  std::map<std::array<std::int64_t, 4>, std::size_t> line_of;  // each triplet's first line
  const std::vector<std::string> lines = list_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string where = path.string() + ":" + std::to_string(i + 1);
    const TripletDraw t = parse_triplet_line(lines[i], where);
    const auto [first, added] =
        line_of.try_emplace({t.identity, t.identity_pose, t.pose_identity, t.pose}, i + 1);
    if (!added)
      fail(where, "repeats line " + std::to_string(first->second) + " (\"" + printable(lines[i]) +
                      "\"): a list names each triplet once");
    triplets.push_back(t);
  }
  if (triplets.empty()) fail(path.string(), "expected at least one triplet line, got none");
  return triplets;
}

std::vector<SplitPlan> protocol_splits(const Protocol& protocol, std::int64_t train_triplets) {
  std::vector<SplitPlan> splits{
      {"train", protocol.train_identities, protocol.train_poses, train_triplets, {}, {}}};
  for (const ProtocolTest& test : protocol.tests) {
    SplitPlan split{test.split, test.identities, test.poses, test.triplets, {}, {}};
    if (!test.list.empty()) {
      split.list = test.list;
      split.listed = read_triplet_list(protocol_lists_dir() / test.list);
      split.triplets = static_cast<std::int64_t>(split.listed.size());
    }
    splits.push_back(std::move(split));
  }
  return splits;
}

}  // namespace smplsynth::dataset
