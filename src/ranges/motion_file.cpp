#include "smplsynth/ranges/motion_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>

#include "smplsynth/body/family.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/npz.hpp"

namespace smplsynth::ranges {
namespace {

namespace fs = std::filesystem;
using body::ModelFamily;

// -- the spec ----------------------------------------------------------------------------------

// The whole of `text` as a number, or nullopt.
template <class T>
std::optional<T> parse_number(std::string_view text) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

void parse_every(MotionSpec& spec, std::string_view value, std::string_view where) {
  const std::optional<std::int64_t> every = parse_number<std::int64_t>(value);
  if (!every || *every < 1)
    fail(where, "every: expected a whole number K ≥ 1, got '" + std::string(value) + "'");
  spec.every = *every;
}

void parse_range(MotionSpec& spec, std::string_view value, std::string_view where) {
  const std::size_t dash = value.find('-', 1);  // after a leading minus sign
  const std::optional<double> a =
      dash == std::string_view::npos ? std::nullopt : parse_number<double>(value.substr(0, dash));
  const std::optional<double> b =
      dash == std::string_view::npos ? std::nullopt : parse_number<double>(value.substr(dash + 1));
  if (!a || !b || !(0.0 <= *a && *a < *b && *b <= 1.0))
    fail(where, "range: expected a-b, fractions of the sequence with 0 ≤ a < b ≤ 1, got '" +
                    std::string(value) + "'");
  spec.range_begin = *a;
  spec.range_end = *b;
}

// -- a file's layout ---------------------------------------------------------------------------

// A block of joints in a motion file: key holds (N, 3·count), joints first .. first + count − 1
// of the family's layout.
struct PosePart {
  std::string_view key;
  ModelFamily family;
  int first;
  int count;
};

// `poses` of each width, and MoSh++'s part keys (in SMPL-X's joint order).
constexpr std::array<PosePart, 3> kWholePoses = {{{"poses", ModelFamily::kSmpl, 0, 24},
                                                  {"poses", ModelFamily::kSmplh, 0, 52},
                                                  {"poses", ModelFamily::kSmplx, 0, 55}}};
constexpr std::array<PosePart, 5> kPoseParts = {{{"root_orient", ModelFamily::kSmplx, 0, 1},
                                                 {"pose_body", ModelFamily::kSmplx, 1, 21},
                                                 {"pose_jaw", ModelFamily::kSmplx, 22, 1},
                                                 {"pose_eye", ModelFamily::kSmplx, 23, 2},
                                                 {"pose_hand", ModelFamily::kSmplx, 25, 30}}};
constexpr std::array<std::string_view, 2> kFrameRateKeys = {"mocap_frame_rate", "mocap_framerate"};
// All a reader parses; the other members (markers, labels) are left unread.
constexpr std::array<std::string_view, 8> kKeysRead = {
    "poses",    "root_orient", "pose_body",        "pose_jaw",
    "pose_eye", "pose_hand",   "mocap_frame_rate", "mocap_framerate"};

// A part's values as read: frames × 3·count, C order.
struct PartValues {
  const PosePart* part;
  std::vector<double> values;
};

struct SourcePoses {
  std::string layout;
  std::int64_t frames = 0;
  std::vector<PartValues> parts;
};

// "(N,63)", or "(601,63)" once N is known.
std::string expected_shape(std::int64_t frames, std::int64_t columns) {
  if (frames >= 0) return io::shape_string(std::array{frames, columns});
  return "(N," + std::to_string(columns) + ")";
}

// A (frames, columns) float array; frames < 0: any.
const io::NdArray& pose_array(const io::NpzArrays& arrays, std::string_view key,
                              std::int64_t frames, std::int64_t columns, std::string_view file) {
  const std::string where = join_context(file, key);
  const io::NdArray& array = arrays.at(std::string(key));
  if (array.dtype != io::DType::kFloat32 && array.dtype != io::DType::kFloat64)
    fail(where, "expected float32 or float64, got " + std::string(io::to_string(array.dtype)));
  if (array.shape.size() != 2 || array.shape[1] != columns ||
      (frames >= 0 && array.shape[0] != frames))
    fail(where, "expected " + expected_shape(frames, columns) + ", got " + array.shape_string());
  return array;
}

SourcePoses whole_poses(const io::NpzArrays& arrays, std::string_view file) {
  const std::vector<std::int64_t>& shape = arrays.at("poses").shape;
  const auto width = [&shape](const PosePart& part) {
    return shape.size() == 2 && shape[1] == 3 * part.count;
  };
  const auto part = std::ranges::find_if(kWholePoses, width);
  if (part == kWholePoses.end())
    fail(join_context(file, "poses"),
         "expected (N,72) SMPL, (N,156) SMPL+H or (N,165) SMPL-X, got " + io::shape_string(shape));
  const io::NdArray& array = pose_array(arrays, part->key, -1, 3 * part->count, file);
  return {std::string(body::to_string(part->family)),
          array.shape[0],
          {{&*part, io::to_c_order<double>(array, join_context(file, part->key))}}};
}

// root_orient and pose_body, and whichever other parts the file has.
SourcePoses part_poses(const io::NpzArrays& arrays, std::string_view file) {
  for (const std::string_view key : {"root_orient", "pose_body"})
    if (!arrays.contains(std::string(key))) fail(file, "missing key '" + std::string(key) + "'");
  SourcePoses source{"parts (", -1, {}};  // frames: root_orient's, once read
  for (const PosePart& part : kPoseParts) {
    if (!arrays.contains(std::string(part.key))) continue;
    const io::NdArray& array = pose_array(arrays, part.key, source.frames, 3 * part.count, file);
    source.frames = array.shape[0];
    source.parts.push_back({&part, io::to_c_order<double>(array, join_context(file, part.key))});
    source.layout += std::string(source.parts.size() > 1 ? ", " : "") + std::string(part.key);
  }
  source.layout += ")";
  return source;
}

// The file's poses; nullopt when it has no pose key at all.
std::optional<SourcePoses> read_source(const io::NpzArrays& arrays, std::string_view file) {
  if (arrays.contains("poses")) return whole_poses(arrays, file);
  if (arrays.contains("root_orient") || arrays.contains("pose_body"))
    return part_poses(arrays, file);
  return std::nullopt;
}

std::optional<double> frame_rate(const io::NpzArrays& arrays, std::string_view file) {
  for (const std::string_view key : kFrameRateKeys) {
    if (!arrays.contains(std::string(key))) continue;
    const std::string where = join_context(file, key);
    const io::NdArray& array = arrays.at(std::string(key));
    if (!array.shape.empty())
      fail(where, "expected one number, shape (), got " + array.shape_string());
    const double rate = io::to_c_order<double>(array, where)[0];
    if (!(rate > 0.0) || !std::isfinite(rate))
      fail(where, "expected frames per second > 0, got " + std::to_string(rate));
    return rate;
  }
  return std::nullopt;
}

// -- mapping -----------------------------------------------------------------------------------

// Where a target joint's axis-angle lies in a source: the part and the joint within it.
struct SourceJoint {
  const PartValues* part = nullptr;  // null: the source lacks the joint (zero)
  int joint = 0;
};

std::vector<SourceJoint> map_joints(const SourcePoses& source,
                                    std::span<const std::string> joint_names,
                                    std::string_view file) {
  std::map<std::string_view, SourceJoint> by_name;
  for (const PartValues& values : source.parts) {
    const body::FamilyLayout& layout = body::family_layout(values.part->family);
    for (int k = 0; k < values.part->count; ++k)
      by_name.emplace(layout.joint_names[values.part->first + k], SourceJoint{&values, k});
  }
  std::vector<SourceJoint> joints;
  for (const std::string& name : joint_names) {
    const auto found = by_name.find(name);
    joints.push_back(found == by_name.end() ? SourceJoint{} : found->second);
  }
  if (std::ranges::none_of(joints, [](const SourceJoint& joint) { return joint.part != nullptr; }))
    fail(file, "none of the target's " + std::to_string(joint_names.size()) + " joints (" +
                   joint_names[0] + ", ...) is in its " + source.layout + " layout");
  return joints;
}

// Error naming the key and the place of the first value of the selected frames that is not finite.
void require_finite(const SourcePoses& source, const FrameSelection& selection,
                    std::string_view file) {
  for (const PartValues& values : source.parts) {
    const std::int64_t columns = 3 * values.part->count;
    for (std::int64_t k = 0; k < selection.count(); ++k) {
      const std::int64_t i = selection.frame(k);
      for (std::int64_t c = 0; c < columns; ++c) {
        const double v = values.values[i * columns + c];
        if (!std::isfinite(v))
          fail(join_context(file, values.part->key),
               "frame " + std::to_string(i) + ", column " + std::to_string(c) +
                   ": expected a finite number, got " + (std::isnan(v) ? "NaN" : "inf"));
      }
    }
  }
}

// Appends the selected frames, mapped, to `rows` (3J floats a frame).
void append_frames(const FrameSelection& selection, std::span<const SourceJoint> joints,
                   std::vector<float>& rows) {
  for (std::int64_t k = 0; k < selection.count(); ++k) {
    const std::int64_t i = selection.frame(k);
    for (const SourceJoint& joint : joints)
      for (int a = 0; a < 3; ++a) {
        const double v =
            joint.part ? joint.part->values[(i * joint.part->part->count + joint.joint) * 3 + a]
                       : 0.0;
        rows.push_back(static_cast<float>(v));
      }
  }
}

// -- files -------------------------------------------------------------------------------------

// The *.npz files in `folder` and below, in the byte order of their relative paths.
std::vector<fs::path> npz_files_under(const fs::path& folder) {
  std::vector<std::string> relative;
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder, error), end; !error && it != end;
       it.increment(error))
    if (it->path().extension() == ".npz" && it->is_regular_file())
      relative.push_back(it->path().lexically_relative(folder).generic_string());
  if (error) fail(folder.string(), "cannot list it: " + error.message());
  if (relative.empty()) fail(folder.string(), "no .npz files in it or below it");
  std::ranges::sort(relative);
  std::vector<fs::path> files;
  for (const std::string& name : relative)
    files.push_back(folder / name);
  return files;
}

[[noreturn]] void fail_no_frames(const MotionSpec& spec, const MotionPoses& read) {
  std::ostringstream range;
  range << "range " << spec.range_begin << "-" << spec.range_end;
  if (read.files.size() == 1 && read.skipped.empty())
    fail(read.files[0].path.string(), "the " + range.str() + " takes no frames of its " +
                                          std::to_string(read.files[0].frames) +
                                          " (frames floor(a·N) ≤ i < floor(b·N))");
  if (read.files.empty())
    fail(spec.path.string(), "none of its " + std::to_string(read.skipped.size()) +
                                 " .npz files holds poses (key 'poses' or 'root_orient')");
  fail(spec.path.string(), "the " + range.str() + " takes no frames of any of its " +
                               std::to_string(read.files.size()) + " motion files");
}

}  // namespace

MotionSpec parse_motion_spec(std::string_view text) {
  const std::string where = "motion spec '" + std::string(text) + "'";
  static const std::vector<std::string> kOptions = {"every", "range"};
  MotionSpec spec;
  std::vector<std::string> seen;
  std::string_view path = text;
  for (std::size_t colon = path.rfind(':'); colon != std::string_view::npos;
       colon = path.rfind(':')) {
    const std::string_view option = path.substr(colon + 1);
    const std::size_t equals = option.find('=');
    if (equals == std::string_view::npos || option.find('/') != std::string_view::npos) break;
    const std::string name(option.substr(0, equals));
    if (std::ranges::find(kOptions, name) == kOptions.end())
      fail(where, unknown_name("option", name, kOptions));
    if (std::ranges::find(seen, name) != seen.end()) fail(where, name + " given twice");
    seen.push_back(name);
    (name == "every" ? parse_every : parse_range)(spec, option.substr(equals + 1), where);
    path = path.substr(0, colon);
  }
  if (path.empty()) fail(where, "expected an .npz file or a folder before the options");
  spec.path = path;
  return spec;
}

std::int64_t FrameSelection::count() const {
  return end <= begin ? 0 : (end - begin - 1) / every + 1;
}

FrameSelection select_frames(const MotionSpec& spec, std::int64_t frames) {
  const double n = static_cast<double>(frames);
  return {static_cast<std::int64_t>(std::floor(spec.range_begin * n)),
          static_cast<std::int64_t>(std::floor(spec.range_end * n)), spec.every};
}

MotionPoses read_motion_poses(const MotionSpec& spec, std::span<const std::string> joint_names) {
  SMPLSYNTH_CHECK(!joint_names.empty());
  std::error_code not_a_folder;  // then read as a file, whose errors name it
  const bool folder = fs::is_directory(spec.path, not_a_folder);
  const std::vector<fs::path> files =
      folder ? npz_files_under(spec.path) : std::vector<fs::path>{spec.path};
  MotionPoses read;
  std::vector<float> rows;
  for (const fs::path& path : files) {
    const std::string file = path.string();
    const std::vector<std::byte> bytes = io::read_file_bytes(path);
    const io::NpzArrays arrays = io::read_npz_bytes(bytes, file, kKeysRead);
    const std::optional<SourcePoses> source = read_source(arrays, file);
    if (!source) {
      if (!folder) fail(file, "missing key 'poses' (or MoSh++'s root_orient and pose_body)");
      read.skipped.push_back(path);
      continue;
    }
    const FrameSelection selection = select_frames(spec, source->frames);
    require_finite(*source, selection, file);
    append_frames(selection, map_joints(*source, joint_names, file), rows);
    read.files.push_back({path, sha256_hex(bytes), source->layout, source->frames,
                          selection.count(), frame_rate(arrays, file)});
  }
  if (rows.empty()) fail_no_frames(spec, read);
  const auto columns = static_cast<Eigen::Index>(3 * joint_names.size());
  read.poses = Eigen::Map<const RowMatrixXf>(
      rows.data(), static_cast<Eigen::Index>(rows.size()) / columns, columns);
  return read;
}

}  // namespace smplsynth::ranges
