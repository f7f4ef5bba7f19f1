// Tests for the checked OBJ, OFF and PLY readers behind io::read_mesh (src/io/*_reader.cpp):
// known arrays from hand-written files, one mesh in five encodings read alike, materials never
// opened, FIFOs and devices refused, and each bad input of the hardening review refused promptly,
// without allocating for its counts, naming the file and the line (or byte).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <future>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

using namespace std::string_literals;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::throws_error_with;
using smplsynth::testing::write_bytes;

// A square pyramid: the base a quad (split into the fan 0 1 2, 0 2 3), four triangular sides.
// Coordinates are exact in float32 and in short decimals, so text and binary give equal arrays.
TriangleMesh pyramid_arrays() {
  TriangleMesh mesh;
  mesh.vertices.resize(5, 3);
  mesh.vertices << 0, 0, 0, 1.5f, 0, 0, 1.5f, 1.25f, 0, 0, 1.25f, 0, 0.75f, 0.625f, -2.125f;
  mesh.faces.resize(6, 3);
  mesh.faces << 0, 1, 2, 0, 2, 3, 0, 4, 1, 1, 4, 2, 2, 4, 3, 3, 4, 0;
  return mesh;
}

constexpr std::string_view kPyramidObj =
    "# a pyramid, with everything OBJ may say that the reader skips\r\n"
    "mtllib pyramid.mtl\r\n"
    "o pyramid\r\n"
    "v 0 0 0\r\n"
    "v 1.5 0 0 1\r\n"               // a W
    "v 1.5 1.25 0 0.5 0.5 0.5\r\n"  // a colour
    "v 0 1.25 0\r\n"
    "v +0.75 0.625 -2.125e0\r\n"
    "vt 0 0\nvn 0 0 1\ng base\nusemtl stone\ns 1\n"
    "f 1/1/1 2/1/1 3/1/1 4/1/1\n"  // the quad
    "f 1//1 5//1 2//1\n"
    "f -4/1 -1/1 -3/1\n"  // counting back: 2 5 3
    "f 3 5 4  # a comment\n"
    "l 1 2\n"
    "f\t4\t5\t1\n";

constexpr std::string_view kPyramidOff =
    "OFF\n# a pyramid\n5 5 0\n"
    "0 0 0\n1.5 0 0\n1.5 1.25 0\n0 1.25 0\n0.75 0.625 -2.125\n"
    "\n"
    "4 0 1 2 3\n3 0 4 1\n3 1 4 2 255 0 0\n3 2 4 3\n3 3 4 0\n";

constexpr std::string_view kPyramidPlyAscii =
    "ply\nformat ascii 1.0\ncomment a pyramid\n"
    "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
    "property list uchar float extras\n"
    "element face 5\nproperty list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0 0\n1.5 0 0 1 7\n1.5 1.25 0 2 7 8\n0 1.25 0 0\n0.75 0.625 -2.125 0\n"
    "4 0 1 2 3\n3 0 4 1\n3 1 4 2\n3 2 4 3\n3 3 4 0\n";

// Appends `value` to `bytes` in big- or little-endian order.
template <typename T>
void put_value(std::string& bytes, T value, bool big_endian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof raw);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof raw);
  bytes.append(raw, sizeof raw);
}

// The pyramid as binary PLY. Little-endian: float x y z and a colour, faces as `uchar int
// vertex_indices`. Big-endian: double x y z after an int, an `edge` element to skip, and faces
// as `ushort uint vertex_index` after a list of floats.
std::string pyramid_binary_ply(bool big_endian) {
  const TriangleMesh mesh = pyramid_arrays();
  const std::vector<std::vector<std::uint32_t>> polygons{
      {0, 1, 2, 3}, {0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}};
  std::string bytes = big_endian ? "ply\nformat binary_big_endian 1.0\nelement vertex 5\n"
                                   "property int32 flags\nproperty double x\nproperty double y\n"
                                   "property double z\nelement edge 2\nproperty int a\n"
                                   "property list uchar short b\nelement face 5\n"
                                   "property list uint8 float32 weights\n"
                                   "property list ushort uint vertex_index\nend_header\n"
                                 : "ply\nformat binary_little_endian 1.0\nelement vertex 5\n"
                                   "property float x\nproperty float y\nproperty float z\n"
                                   "property uchar red\nproperty uchar green\n"
                                   "property uchar blue\nelement face 5\n"
                                   "property list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < 5; ++v) {
    if (big_endian) put_value<std::int32_t>(bytes, -7, true);
    for (int c = 0; c < 3; ++c) {
      if (big_endian) put_value<double>(bytes, mesh.vertices(v, c), true);
      if (!big_endian) put_value<float>(bytes, mesh.vertices(v, c), false);
    }
    if (!big_endian) bytes += "\x10\x20\x30";
  }
  if (big_endian)
    for (std::int16_t edge = 0; edge < 2; ++edge) {
      put_value<std::int32_t>(bytes, edge, true);
      bytes += '\x02';
      put_value<std::int16_t>(bytes, edge, true);
      put_value<std::int16_t>(bytes, 9, true);
    }
  for (const std::vector<std::uint32_t>& polygon : polygons) {
    if (big_endian) {
      bytes += '\x01';
      put_value<float>(bytes, 0.5f, true);
      put_value<std::uint16_t>(bytes, static_cast<std::uint16_t>(polygon.size()), true);
    } else {
      bytes += static_cast<char>(polygon.size());
    }
    for (const std::uint32_t corner : polygon) {
      if (big_endian) put_value<std::uint32_t>(bytes, corner, true);
      if (!big_endian) put_value<std::int32_t>(bytes, static_cast<std::int32_t>(corner), false);
    }
  }
  return bytes;
}

// The peak resident memory of this process so far, in MiB.
long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;
}

// Passes when reading `path` throws an Error with every fragment, within a second and without
// the peak memory growing by 64 MiB: counts from the file were not trusted for allocation.
::testing::AssertionResult refused_promptly(const std::filesystem::path& path,
                                            std::initializer_list<std::string_view> fragments) {
  const long rss_before = peak_rss_mib();
  const auto start = std::chrono::steady_clock::now();
  ::testing::AssertionResult refused = throws_error_with([&] { read_mesh(path); }, fragments);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (refused && seconds > 1.0)
    return ::testing::AssertionFailure() << "refused, but after " << seconds << " s";
  if (refused && peak_rss_mib() - rss_before > 64)
    return ::testing::AssertionFailure()
           << "refused, but the peak memory grew by " << peak_rss_mib() - rss_before << " MiB";
  return refused;
}

TEST(MeshReaders, ObjWrittenByHandGivesKnownArrays) {
  ScratchDir dir;
  write_bytes(dir / "pyramid.obj", kPyramidObj);
  const TriangleMesh mesh = read_mesh(dir / "pyramid.obj");
  EXPECT_EQ(mesh.vertices, pyramid_arrays().vertices);
  EXPECT_EQ(mesh.faces, pyramid_arrays().faces);
}

TEST(MeshReaders, OneMeshInEveryEncodingGivesTheSameArrays) {
  ScratchDir dir;
  write_bytes(dir / "pyramid.obj", kPyramidObj);
  write_bytes(dir / "pyramid.off", kPyramidOff);
  write_bytes(dir / "ascii.ply", kPyramidPlyAscii);
  write_bytes(dir / "little.ply", pyramid_binary_ply(false));
  write_bytes(dir / "big.ply", pyramid_binary_ply(true));
  const TriangleMesh expected = pyramid_arrays();
  for (const char* name : {"pyramid.obj", "pyramid.off", "ascii.ply", "little.ply", "big.ply"}) {
    const TriangleMesh mesh = read_mesh(dir / name);
    EXPECT_EQ(mesh.vertices, expected.vertices) << name;
    EXPECT_EQ(mesh.faces, expected.faces) << name;
  }
}

TEST(MeshReaders, MtllibIsNeverOpened) {
  // OpenMesh opened an OBJ's material library wherever it pointed: a FIFO blocked for ever and
  // /dev/zero was read to 4 GB. The reader must return at once with the mesh.
  ScratchDir dir;
  const std::filesystem::path fifo = dir / "materials.mtl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  write_bytes(dir / "m.obj",
              "mtllib materials.mtl\nmtllib ../../../../../../dev/zero\nmtllib /dev/zero\n" +
                  std::string(kPyramidObj));
  auto reading = std::async(std::launch::async, [&] { return read_mesh(dir / "m.obj"); });
  if (reading.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "read_mesh still blocked after 10 s: it opened the FIFO";
    ::close(::open(fifo.c_str(), O_WRONLY));  // a writer end lets the blocked reader go on
  }
  EXPECT_EQ(reading.get().faces, pyramid_arrays().faces);
}

TEST(MeshReaders, AFifoOrADeviceAsTheMeshIsRefused) {
  ScratchDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo.obj").c_str(), 0600), 0);
  EXPECT_TRUE(refused_promptly(dir / "fifo.obj", {"fifo.obj", "not a regular file"}));
  std::filesystem::create_symlink("/dev/zero", dir / "zero.off");
  EXPECT_TRUE(refused_promptly(dir / "zero.off", {"zero.off", "not a regular file"}));
}

TEST(MeshReaders, OffCornerCountsThatCannotBeAreRefusedWithoutAllocating) {
  ScratchDir dir;
  const std::string vertices = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  write_bytes(dir / "negative.off", vertices + "-3 1\n");
  EXPECT_TRUE(refused_promptly(
      dir / "negative.off", {"negative.off:6", "face 0 has -3 corners; a face needs at least 3"}));
  write_bytes(dir / "huge.off", vertices + "4000000000 0 1 2\n");
  EXPECT_TRUE(refused_promptly(
      dir / "huge.off", {"huge.off:6", "face 0 has 4000000000 corners but its line names 3"}));
  write_bytes(dir / "two.off", vertices + "2 0 1\n");
  EXPECT_TRUE(refused_promptly(dir / "two.off", {"two.off:6", "face 0 has 2 corners"}));
  write_bytes(dir / "counts.off", "OFF\n2000000000 2000000000 0\n0 0 0\n");
  EXPECT_TRUE(refused_promptly(dir / "counts.off",
                               {"counts.off:2", "that the 6 bytes after this line can hold"}));
  write_bytes(dir / "last.off", "OFF\n2000000000 2000000000 0");  // no '\n' after the counts
  EXPECT_TRUE(refused_promptly(dir / "last.off",
                               {"last.off:2", "that the 0 bytes after this line can hold"}));
}

TEST(MeshReaders, OffWithTooFewFacesOrAMissingIndexIsRefused) {
  ScratchDir dir;
  const std::string vertices = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  write_bytes(dir / "short.off", vertices + "3 0 1 2\n");
  EXPECT_TRUE(throws_error_with(
      [&] { read_mesh(dir / "short.off"); },
      {"short.off:7", "end of file after 1 of the 2 faces that the counts (line 2) promise"}));
  // OpenMesh read the missing index from uninitialised memory: the result changed run to run.
  write_bytes(dir / "missing.off", vertices + "3 0 1 2\n3 0 1\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "missing.off"); },
                                {"missing.off:8",
                                 "face 1 has 3 corners but its line names 2 "
                                 "vertices: '3 0 1'"}));
  write_bytes(dir / "range.off", vertices + "3 0 1 2\n3 0 1 4\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "range.off"); },
                                {"range.off:8", "face 1 names vertex 4, expected [0, 4)"}));
  write_bytes(dir / "vertices.off", "OFF\n4 1 0\n0 0 0\n1 0\n0 1 0\n0 0 1\n3 0 1 2\n# pad\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "vertices.off"); },
                                {"vertices.off:4", "vertex 1: '1 0': expected X Y Z"}));
  write_bytes(dir / "word.off", vertices + "3 0 1 2\n3 0 one 2\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "word.off"); },
                                {"word.off:8", "face 1 vertex index 'one': expected an integer"}));
  write_bytes(dir / "binary.off", "OFF BINARY\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "binary.off"); },
                                {"binary.off:1", "binary OFF is not read; expected ASCII OFF"}));
}

TEST(MeshReaders, BadObjLinesAreNamed) {
  ScratchDir dir;
  write_bytes(dir / "v.obj", "v 0 0 0\nv 1 2\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "v.obj"); },
                                {"v.obj:2", "'v 1 2': expected v X Y Z"}));
  write_bytes(dir / "f.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "f.obj"); },
                                {"f.obj:3", "face 0 has 2 corners; a face needs at least 3"}));
  write_bytes(dir / "back.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "back.obj"); },
                                {"back.obj:4", "face 0 names vertex -4; expected 1 to 3"}));
  write_bytes(dir / "word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x/2 3\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "word.obj"); },
                                {"word.obj:4", "face 0 corner 'x': expected an integer"}));
  write_bytes(dir / "number.obj", "v 0 0 0\nv 1 0 0\nv 0 1.5.2 0\nf 1 2 3\n");
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "number.obj"); },
                                {"number.obj:3", "'1.5.2': expected a number"}));
}

TEST(MeshReaders, PlyHeaderErrorsShowNulBytes) {
  ScratchDir dir;
  // The message quotes the whole line, the NUL escaped (OpenMesh's ended at it); a name with a
  // NUL is no name, so no later message can be cut at one either.
  write_bytes(dir / "nul.ply", "ply\nformat ascii 1.0\nelement vert\0ex 4 \x01\nend_header\n"s);
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "nul.ply"); },
                                {"nul.ply:3", "PLY header line 'element vert\\0ex 4 \\x01'"}));
  write_bytes(dir / "name.ply", "ply\nformat ascii 1.0\nelement vert\0ex 4\nend_header\n"s);
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "name.ply"); },
                                {"name.ply:3", "PLY header line 'element vert\\0ex 4': expected"}));
}

TEST(MeshReaders, PlyCountsAreBoundedByTheFile) {
  ScratchDir dir;
  write_bytes(dir / "count.ply",
              "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
              "property float x\nproperty float y\nproperty float z\nend_header\n");
  EXPECT_TRUE(refused_promptly(dir / "count.ply",
                               {"count.ply:3", "element vertex 4000000000: more than the file"}));
  // A face whose uint corner count is 2^32-1, in a file of a few bytes.
  std::string bytes = pyramid_binary_ply(false);
  bytes.replace(bytes.find("uchar int vertex_indices"), 5, "uint ");
  bytes.erase(bytes.size() - (1 + 4 * 4) - 4 * (1 + 3 * 4));  // the faces: a quad, 4 triangles
  put_value<std::uint32_t>(bytes, 0xffffffffu, false);
  bytes += std::string(5 * 8, '\0');
  write_bytes(dir / "corners.ply", bytes);
  const std::size_t count_at = bytes.size() - 5 * 8 - 4;
  EXPECT_TRUE(
      refused_promptly(dir / "corners.ply",
                       {"corners.ply: byte " + std::to_string(count_at),
                        "face 0 has 4294967295 corners, more indices than the rest of the file"}));
}

TEST(MeshReaders, PlyBodyErrorsNameTheLineOrTheByte) {
  ScratchDir dir;
  std::string ascii(kPyramidPlyAscii);
  ascii.replace(ascii.find("3 0 4 1\n"), 8, "3 0 4\n");
  write_bytes(dir / "missing.ply", ascii);
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "missing.ply"); },
                                {"missing.ply:18",
                                 "face 1 has 3 corners, more indices than the "
                                 "rest of the line holds"}));
  std::string little = pyramid_binary_ply(false);
  write_bytes(dir / "cut.ply", little.substr(0, little.size() - 2));
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "cut.ply"); },
                                {"cut.ply: byte " + std::to_string(little.size() - 13),
                                 "face 4 has 3 corners, more indices than the rest of the file"}));
  write_bytes(dir / "last.ply", little.substr(0, little.size() - 13));  // no last face
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "last.ply"); },
                                {"last.ply: byte " + std::to_string(little.size() - 13),
                                 "end of file in face 4 of 5 (element face, header line 10)"}));
  little[little.size() - 4] = 9;  // the last index: 0 → 9
  write_bytes(dir / "range.ply", little);
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "range.ply"); },
                                {"range.ply: byte " + std::to_string(little.size() - 4),
                                 "face 4 names vertex 9, expected [0, 5)"}));
  ascii = kPyramidPlyAscii;
  ascii.replace(ascii.find("0.75 0.625"), 4, "nan ");
  write_bytes(dir / "nan.ply", ascii);
  EXPECT_TRUE(throws_error_with([&] { read_mesh(dir / "nan.ply"); },
                                {"nan.ply:16", "non-finite number 'nan'"}));
}

TEST(MeshReaders, OpenMeshWritersPrintNothing) {
  // OpenMesh's writers speak on their own streams, unprefixed; io keeps them off the terminal.
  ScratchDir dir;
  const TriangleMesh mesh = pyramid_arrays();
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  omerr() << "a message OpenMesh would have printed\n";
  for (const char* name : {"m.obj", "m.ply", "m.off", "m.stl"})
    export_mesh(dir / name, mesh, {});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(out, "");
}

}  // namespace
}  // namespace smplsynth::io
