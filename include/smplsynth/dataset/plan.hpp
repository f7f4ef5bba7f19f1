// The plan of a dataset: which identities and poses exist, how the splits draw their triplets,
// and how the samples are stored. Everything a dataset holds is a pure function of its plan and
// the model (docs/design.md §3), so the plan is what the manifest records and what --resume and
// `verify` compare.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/named_values.hpp"
#include "smplsynth/dataset/id_set.hpp"
#include "smplsynth/dataset/layout.hpp"
#include "smplsynth/ranges/motion_file.hpp"
#include "smplsynth/ranges/table.hpp"

namespace smplsynth::dataset {

// One range table and the poses it supplies: global pose ids [first_pose, first_pose + count).
// A table the plan's poses come from: one table file, or several joined with '+'.
struct JoinedTable {
  std::string name;  // as given
  std::string text;  // its TOML text, byte for byte
};
// Poses taken from motion files (ranges/motion_file.hpp) rather than drawn from a table.
struct MotionSource {
  std::vector<ranges::MotionFile> files;  // each file's path, SHA-256 and frames, as planned
};
struct PoseSource {
  std::string name;  // as given ("ranges/npt-code.toml", a shipped name, or "npt-code+hands"; a
                     // motion spec "FILE.npz:every=100:range=0.1-0.9")
  std::string text;  // the (first) table file's TOML text, byte for byte; "" for motion
  std::vector<JoinedTable> joined;  // the tables after the first '+', in order; usually none
  // The table (joined), indexed as read (ranges/table.hpp). A motion source has the default
  // table: no joint bounds, and the default betas (10, uniform [-4, 4)), should it come first.
  ranges::RangeTable table;
  std::optional<MotionSource> motion;  // present for poses from motion files
  std::int64_t first_pose = 0;
  std::int64_t count = 0;
};

// The ids a triplet is drawn with (the meshes themselves are dataset::Triplet): the identity mesh
// is identity `identity` in pose `identity_pose`, the pose mesh is identity `pose_identity` in
// pose `pose`, and the target is `identity` in `pose`.
struct TripletDraw {
  std::int64_t identity = 0, identity_pose = 0;
  std::int64_t pose_identity = 0, pose = 0;
  bool operator==(const TripletDraw&) const = default;
};

// A named split: its triplets draw identities and poses from these sets, or, for a published
// list (protocol.hpp), are that list's triplets, all inside the sets.
struct SplitPlan {
  std::string name;
  IdSet identities;
  IdSet poses;
  std::int64_t triplets = 0;
  std::string list;                 // the published list's name, or "" when drawn
  std::vector<TripletDraw> listed;  // its triplets (triplets = listed.size())
};

// Where a plan's betas, poses and meshes come from.
enum class Streams {
  kCounter,      // "smplsynth": counter-based streams (ranges/sampler.hpp), float32 forward pass
  kNptReleased,  // "npt-released": the NPT authors' Mersenne Twister streams and float64 forward
                 // pass (ranges/released_sampler.hpp, body/reference_forward.hpp)
};
inline constexpr std::array<NamedValue<Streams>, 2> kStreamsNames{
    {{Streams::kCounter, "smplsynth"}, {Streams::kNptReleased, "npt-released"}}};

// What a preset fixes of a plan.
enum class Preset {
  kNone,         // "": the request's own tables, identities and poses
  kNpt,          // "npt": the NPT protocol (docs/design.md §5): 30 identities × 800 poses
  kNptReleased,  // "npt-released": the same, drawn by the NPT authors' own streams
  kSmal,         // "smal": the follow-ups' animal benchmark: the model's 41 toys × 600 poses of
                 // the smal table (3D-CoreNet's SMAL data)
};
inline constexpr std::array<NamedValue<Preset>, 4> kPresetNames{{{Preset::kNone, ""},
                                                                 {Preset::kNpt, "npt"},
                                                                 {Preset::kNptReleased, "npt-released"},
                                                                 {Preset::kSmal, "smal"}}};

// How the npt-obj layout names its files.
enum class ObjNames {
  kId,     // "id": id{i}_{p}.obj, as NPT's released data and the follow-ups' loaders read them
  kPlain,  // "plain": {i}_{p}.obj, as the authors' data_generation.py writes and NPT's data.py
           // reads
};
inline constexpr std::array<NamedValue<ObjNames>, 2> kObjNamesNames{
    {{ObjNames::kId, "id"}, {ObjNames::kPlain, "plain"}}};

struct Plan {
  std::uint64_t seed = 0;
  Preset preset = Preset::kNone;
  std::string protocol;  // "" or a protocol's name (protocol.hpp): the splits are its
  Streams streams = Streams::kCounter;
  std::string model_name;    // the --model argument; empty for the built-in default body
  std::string model_sha256;  // of the model file's bytes
  // The smal preset's identities from SMAL's data file (body/smal_data.hpp: its toys_betas) in
  // place of the model's own toys: the file as given and the SHA-256 of its bytes; "" for none.
  std::string smal_data, smal_data_sha256;
  std::int64_t identities = 0;
  std::int64_t poses = 0;  // = Σ pose_sources[s].count
  // Betas come from pose_sources[0]'s betas section.
  std::vector<PoseSource> pose_sources;
  std::vector<SplitPlan> splits;
  Layout layout = Layout::kH5;
  ObjNames obj_names = ObjNames::kId;  // npt-obj only
  std::int64_t shard_size = 1000;
  bool shuffle_vertices = false;
  double pose_noise = 0.0;  // metres: the standard deviation of the pose mesh's vertex noise
  // Drawn poses whose posed mesh (at the mean shape) intersects itself are drawn again (samples.hpp).
  bool reject_intersecting = false;
  Compression compression = Compression::kNone;
  // How the caller asked for this plan, recorded in the manifest and every shard (the CLI: the
  // generate command line). Provenance only: not part of plan_json, so not of the plan's identity.
  std::string command;

  const SplitPlan& split(std::string_view name) const;  // Error naming the known splits
  const PoseSource& source_of_pose(std::int64_t pose) const;
};

// Sample n of a split: listed[n] for a published list, else the four draws come from
// RandomStream(seed, "dataset.triplet.<split>", n): the identity and the identity mesh's pose
// uniformly from the split's sets, the pose mesh's identity uniformly from the split's other
// identities and its pose from the other poses (when the sets have more than one member), so that a
// triplet never transfers a body onto itself.
TripletDraw draw_triplet(const Plan& plan, const SplitPlan& split, std::int64_t n);

// What the user asks for; make_plan checks it and fills in a Plan (without the model's fields).
struct PlanRequest {
  Preset preset = Preset::kNone;
  std::string protocol;  // "": npt's splits for a preset; a name implies the preset npt
  ObjNames obj_names = ObjNames::kId;
  std::vector<std::string> ranges;  // "TABLE[:COUNT]", resolved with resolve_table_path
  // Motion specs (ranges::parse_motion_spec), after the tables: all their selected frames.
  std::vector<std::string> poses_from;
  std::string smal_data;  // preset smal: SMAL's data file, whose toys_betas are the identities
  std::int64_t identities = -1;     // -1: the preset's (kNptIdentities) or kDefaultIdentities
  std::int64_t poses = -1;          // -1: the sum of the COUNTs (npt: 800), or kDefaultPoses
  std::int64_t triplets = -1;       // train triplets; -1: kNptTrainTriplets or kDefaultTrainTriplets
  std::int64_t shard_size = 1000;
  std::uint64_t seed = 0;
  Layout layout = Layout::kH5;
  bool shuffle_vertices = false;
  double pose_noise = 0.0;
  bool reject_intersecting = false;
  Compression compression = Compression::kNone;
};
// An inconsistency in one field of a PlanRequest. field() is the member's name ("shard_size",
// "ranges[1]"), message() what is wrong; what() joins them. A caller with its own names for the
// fields (the CLI's flags) renames field() in one place (src/cli/plan_flags.cpp).
class RequestError : public Error {
 public:
  RequestError(std::string field, std::string message);
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string field_, message_;
};

// RequestError naming the field for every inconsistency (unknown preset, zero shard size, a
// COUNT that is not a positive integer, poses not adding up, ...).
Plan make_plan(const PlanRequest& request);

// The NPT protocol's split sizes (docs/design.md §5): 4000 train triplets by default, and 72 + 72
// test triplets like the published lists.
inline constexpr std::int64_t kNptTrainTriplets = 4000;
inline constexpr std::int64_t kNptTestTriplets = 72;
inline constexpr std::int64_t kNptIdentities = 30;
// The animal benchmark (3D-CoreNet's SMAL data): SMAL's 41 toys × 600 poses, and the 11,600 train
// entries its loader makes (data/animal_data.py).
inline constexpr std::int64_t kSmalIdentities = 41;
inline constexpr std::int64_t kSmalPoses = 600;
inline constexpr std::int64_t kSmalTrainTriplets = 11600;
// What a request without a preset gets for a count it leaves out (-1).
inline constexpr std::int64_t kDefaultIdentities = 16;
inline constexpr std::int64_t kDefaultPoses = 400;  // when a table leaves out its COUNT
inline constexpr std::int64_t kDefaultTrainTriplets = 1000;

// How a published list appears in a plan's JSON: in full (the manifest, dataset.h5), or, in each
// shard, by the SHA-256 of its triplets ("listed_sha256"), so that a long list is stored once per
// dataset and not once per shard.
enum class ListedTriplets { kInFull, kByDigest };

// The plan as canonical JSON (fixed key order, 2-space indentation): the manifest's "plan".
// Two plans are the same dataset exactly when these strings are equal (in full).
std::string plan_json(const Plan& plan, ListedTriplets listed = ListedTriplets::kInFull);
// Whether `json`, a shard's "plan" attribute, is `plan`'s: in its shard form (kByDigest), or in
// full as shards made before the lists were stored by digest hold it.
bool is_shard_plan(std::string_view json, const Plan& plan);
// The inverse; Error naming `where` and the key on a malformed plan.
Plan plan_from_json(std::string_view json, std::string_view where);

}  // namespace smplsynth::dataset
