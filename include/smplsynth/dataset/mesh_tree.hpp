// The mesh-tree layouts: one file per (identity, pose) of the plan in one folder, and per split a
// list of its triplets, one "identity pose gt" line each (file names), the on-disk form that
// pose-transfer code of the NPT family reads.
//   npt-obj   id{i}_{p}.obj (or {i}_{p}.obj), OBJ text, as NPT's data is released; lists
//             test-seen → supervised_list_obj.txt, test-unseen → unsupervised_list_obj.txt, any
//             other split → <split>_list_obj.txt
//   ply-tree  toy_{i}_{p}.ply, binary little-endian PLY of float32 positions and uchar/int face
//             lists (io::mesh_file_bytes), as 3D-CoreNet's and MAPConNet's SMAL loaders open them
//             with pymesh.load_mesh; lists animal_<split>_list (the test split's is their
//             animal_test_list)
// Vertices are in metres and in model order, faces the model's.
#pragma once
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

#include "smplsynth/body/model.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/samples.hpp"
#include "smplsynth/io/mesh_file.hpp"

namespace smplsynth::dataset {

// "id3_417.obj", "3_417.obj" (npt-obj with plain names) or "toy_3_417.ply".
std::string tree_mesh_name(const Plan& plan, std::int64_t identity, std::int64_t pose);
// "supervised_list_obj.txt" for npt-obj's test-seen, "animal_test_list" for ply-tree's test, and
// so on (see above).
std::string tree_list_name(const Plan& plan, std::string_view split);
// The list's text: line n is triplet n's identity, pose and ground-truth mesh names, LF-ended.
std::string tree_list_text(const Plan& plan, const SplitPlan& split);

// The model's faces as the plan's tree spells them in every file.
struct TreeFaces {
  std::string obj_lines;                    // npt-obj: io::obj_face_lines
  decltype(io::TriangleMesh::faces) faces;  // ply-tree: F×3
};
TreeFaces tree_faces(const Plan& plan, const body::Model& model);

// A mesh's file bytes in the plan's tree format: `vertices` V×3 float32 metres.
std::string tree_file_bytes(const Plan& plan, std::span<const float> vertices,
                            const TreeFaces& faces);
// Mesh (identity, pose)'s file bytes, made on its own: the float32 forward pass; for the authors'
// streams their float64 pass (npt-obj: in "%f" form; ply-tree: rounded to float32).
std::string tree_mesh_bytes(const Plan& plan, const SampleMaker& parameters,
                            const body::Model& model, std::int64_t identity, std::int64_t pose,
                            const TreeFaces& faces);

struct MeshTreeResult {
  std::int64_t total = 0, written = 0, kept = 0, bytes = 0;
  bool interrupted = false;
};

// Writes the meshes (each as NAME.partial, renamed when whole; with `resume`, meshes already
// present are kept), then the lists, then syncs the file system. `stop` and `progress` as in
// GenerateOptions (progress counts meshes).
MeshTreeResult write_mesh_tree(const Plan& plan, const body::Model& model,
                               const std::filesystem::path& dir, bool resume,
                               const std::atomic<bool>* stop,
                               const std::function<void(std::int64_t)>& progress);

}  // namespace smplsynth::dataset
