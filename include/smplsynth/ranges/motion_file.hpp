// Poses from motion files: AMASS-style npz sequences (SMPL+H, SMPL-X, SMPL), a frame selection,
// and the frames' axis-angles mapped by joint name onto a target model's tree (docs/ranges.md,
// "Poses from motion files"; `generate --poses-from SPEC` uses it).
//
// Only poses are read. A file's betas, trans, gender, dmpls and markers are not used: the target
// model's bodies get their shapes elsewhere, and its root stays at the origin. The root
// orientation is kept as the file has it (AMASS's is in its capture frame, z up), not re-oriented.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/matrix.hpp"

namespace smplsynth::ranges {

// Where poses come from, as the command line writes it: PATH[:every=K][:range=a-b], the options in
// either order, each at most once. PATH is one .npz file, or a folder: every *.npz file in it and
// in the folders below it (links to folders are not followed), in the byte order of their paths
// relative to it, the same on every machine.
struct MotionSpec {
  std::filesystem::path path;
  std::int64_t every = 1;    // K ≥ 1: frames begin, begin + K, begin + 2K, ... of the range
  double range_begin = 0.0;  // a: fraction of each sequence, 0 ≤ a < b ≤ 1
  double range_end = 1.0;    // b
};

// Parses the command-line form. Trailing ":NAME=VALUE" segments are the options (the path may hold
// ':' elsewhere). Error naming the spec for an unknown or repeated option, every < 1 or not a
// whole number, a range other than 0 ≤ a < b ≤ 1, or an empty path.
MotionSpec parse_motion_spec(std::string_view text);

// The frames of a sequence of N that a spec takes: i = begin, begin + every, ... < end, with
// begin = floor(a·N) and end = floor(b·N), a·N and b·N in double — numpy's
// poses[int(a*N):int(b*N):K]. So range=0-1 is every frame, and 0.1-0.9 of N = 601 is 60 ≤ i < 540.
struct FrameSelection {
  std::int64_t begin = 0;
  std::int64_t end = 0;
  std::int64_t every = 1;
  std::int64_t count() const;  // ceil((end − begin) / every); 0 when end ≤ begin
  std::int64_t frame(std::int64_t k) const { return begin + k * every; }  // the k-th, k < count()
};
FrameSelection select_frames(const MotionSpec& spec, std::int64_t frames);

// One motion file read.
struct MotionFile {
  std::filesystem::path path;
  std::string sha256;                // of the file's bytes, as `sha256sum` prints it
  std::string layout;                // "smplh", "smplx", "smpl", or "parts (root_orient, ...)"
  std::int64_t frames = 0;           // N, in the file
  std::int64_t frames_taken = 0;     // select_frames(spec, N).count(); 0 happens in a folder only
  std::optional<double> frame_rate;  // frames per second (mocap_frame_rate or mocap_framerate)
};

// The frames of a spec's files, mapped onto a target tree.
struct MotionPoses {
  RowMatrixXf poses;  // frames×3J, float32 radians axis-angle, target order, root first; the
                      // files' frames one after another, in the order of `files`
  std::vector<MotionFile> files;
  std::vector<std::filesystem::path> skipped;  // a folder's .npz files without pose keys
                                               // (AMASS's per-subject shape.npz)
};

// Reads the spec's files one at a time and maps each frame onto `joint_names` (the target's J ≥ 1
// joints, root first, e.g. a model's arrays().joint_names) by name: a target joint the file has
// gets its axis-angle, one it lacks is zero (SMPL's left_hand and right_hand from SMPL+H or SMPL-X:
// the 22 body joints, hands unrotated), and a file's joint the target lacks is dropped.
// A file's layout is its `poses` array — (N,72) SMPL, (N,156) SMPL+H or (N,165) SMPL-X, each in its
// family's joint order (body/family.hpp) — or, without `poses`, MoSh++'s part keys: root_orient
// (N,3) and pose_body (N,63), and any of pose_jaw (N,3), pose_eye (N,6), pose_hand (N,90, left
// then right). float32 or float64. Errors name the file and the key: a missing key, a wrong shape,
// a value of the frames taken that is not finite, a frame rate that is not one number > 0, no joint
// shared with the target, and no frame taken at all (a range too narrow for a file's N; in a
// folder, for every file).
MotionPoses read_motion_poses(const MotionSpec& spec, std::span<const std::string> joint_names);

}  // namespace smplsynth::ranges
