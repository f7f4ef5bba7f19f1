#include "smplsynth/io/hdf5.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#include "smplsynth/io/file.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io::hdf5 {
namespace {

using testing::ScratchDir;
using testing::throws_error_with;

// Writes a small file: attributes of each kind, a chunked float dataset and an int dataset.
void write_example(const std::filesystem::path& path, int deflate_level) {
  File file = File::create(path);
  {
    Group root = file.root();
    root.set_attribute("format", "example");
    root.set_attribute("version", std::int64_t{3});
    root.set_attribute("sigma", 0.25);
    Group group = root.create_group("identity");
    const std::vector<std::int64_t> shape{4, 5, 3};
    Dataset vertices = group.create_dataset("vertices", DType::kFloat32, shape,
                                            {.chunk = {1, 5, 3}, .deflate_level = deflate_level});
    std::vector<float> values(60);
    for (std::size_t i = 0; i < values.size(); ++i)
      values[i] = 0.5f * static_cast<float>(i);
    vertices.write_rows(0, std::span<const float>(values).first(30));
    vertices.write_rows(2, std::span<const float>(values).subspan(30));
    const std::vector<std::int64_t> face_shape{2, 3};
    const std::vector<std::int32_t> faces{0, 1, 2, 2, 1, 3};
    root.create_dataset("faces", DType::kInt32, face_shape).write_rows(0, std::span(faces));
  }
  file.close();
}

TEST(Hdf5, RoundTripsAttributesAndRows) {
  ScratchDir dir;
  write_example(dir / "a.h5", 0);
  const File file = File::open(dir / "a.h5");
  const Group root = file.root();
  EXPECT_EQ(root.string_attribute("format"), "example");
  EXPECT_EQ(root.integer_attribute("version"), 3);
  EXPECT_EQ(root.real_attribute("sigma"), 0.25);
  EXPECT_EQ(root.attribute_names(), (std::vector<std::string>{"format", "version", "sigma"}));
  EXPECT_EQ(root.children(), (std::vector<std::string>{"faces", "identity"}));

  const Dataset vertices = root.open_group("identity").open_dataset("vertices");
  EXPECT_EQ(vertices.dtype(), DType::kFloat32);
  EXPECT_EQ(vertices.shape(), (std::vector<std::int64_t>{4, 5, 3}));
  EXPECT_EQ(vertices.chunk(), (std::vector<std::int64_t>{1, 5, 3}));
  const NdArray rows = vertices.read_rows(1, 2);
  ASSERT_EQ(rows.shape, (std::vector<std::int64_t>{2, 5, 3}));
  const std::vector<float> values = to_c_order<float>(rows, "rows");
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i], 0.5f * static_cast<float>(i + 15));
  }
  EXPECT_EQ(to_c_order<std::int32_t>(root.open_dataset("faces").read(), "faces"),
            (std::vector<std::int32_t>{0, 1, 2, 2, 1, 3}));
}

TEST(Hdf5, SameCallsGiveTheSameBytes) {
  // No timestamps are recorded, so two files written a second apart are identical.
  ScratchDir dir;
  write_example(dir / "a.h5", 4);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_example(dir / "b.h5", 4);
  EXPECT_EQ(read_file_bytes(dir / "a.h5"), read_file_bytes(dir / "b.h5"));
  const File file = File::open(dir / "a.h5");
  const Dataset vertices = file.root().open_group("identity").open_dataset("vertices");
  EXPECT_EQ(vertices.deflate_level(), 4);
  EXPECT_TRUE(vertices.shuffled());
}

TEST(Hdf5, VirtualDatasetJoinsFilesRelativeToItsOwnDirectory) {
  ScratchDir dir;
  std::filesystem::create_directories(dir / "parts");
  for (int part = 0; part < 2; ++part) {
    File file = File::create(dir / ("parts/p" + std::to_string(part) + ".h5"));
    {
      const std::vector<std::int64_t> shape{2 + part, 2};
      std::vector<std::int32_t> values;
      for (int i = 0; i < 2 * (2 + part); ++i)
        values.push_back(100 * part + i);
      file.root().create_dataset("x", DType::kInt32, shape).write_rows(0, std::span(values));
    }
    file.close();
  }
  const std::vector<VirtualSource> sources{{"parts/p0.h5", "/x", 0, 2},
                                           {"parts/p1.h5", "/x", 2, 3}};
  {
    File file = File::create(dir / "all.h5");
    {
      const std::vector<std::int64_t> shape{5, 2};
      file.root().create_virtual_dataset("x", DType::kInt32, shape, sources);
    }
    file.close();
  }
  // Read from elsewhere: the relative names resolve against all.h5's directory.
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path("/");
  const File file = File::open(dir / "all.h5", File::Mode::kRead, Sources::kFilesBesideIt);
  const Dataset x = file.root().open_dataset("x");
  EXPECT_TRUE(x.is_virtual());
  EXPECT_EQ(x.virtual_sources(), sources);
  const std::vector<std::int32_t> values = to_c_order<std::int32_t>(x.read(), "x");
  std::filesystem::current_path(cwd);
  EXPECT_EQ(values, (std::vector<std::int32_t>{0, 1, 2, 3, 100, 101, 102, 103, 104, 105}));
}

TEST(Hdf5, ErrorsNameTheFileTheObjectAndTheProblem) {
  ScratchDir dir;
  EXPECT_TRUE(
      throws_error_with([&] { File::open(dir / "missing.h5"); }, {"missing.h5", "no such file"}));
  testing::write_bytes(dir / "text.h5", "not hdf5 at all");
  EXPECT_TRUE(
      throws_error_with([&] { File::open(dir / "text.h5"); }, {"text.h5", "not an HDF5 file"}));
  write_example(dir / "a.h5", 0);
  const File file = File::open(dir / "a.h5");
  const Group root = file.root();
  EXPECT_TRUE(
      throws_error_with([&] { root.open_group("pose"); }, {"a.h5:/", "missing group 'pose'"}));
  EXPECT_TRUE(throws_error_with([&] { root.integer_attribute("format"); },
                                {"attribute 'format'", "expected an integer, got a string"}));
  EXPECT_TRUE(throws_error_with(
      [&] { root.open_group("identity").open_dataset("vertices").read_rows(3, 2); },
      {"/identity/vertices", "rows 3..5 are outside (4,5,3)"}));
  // Writing to a read-only file fails with HDF5's reason and the object's path.
  Group identity = root.open_group("identity");
  Dataset vertices = identity.open_dataset("vertices");
  const std::vector<float> row(15, 1.0f);
  EXPECT_TRUE(throws_error_with([&] { vertices.write_rows(0, std::span(row)); },
                                {"a.h5:/identity/vertices", "cannot write rows 0..1", "HDF5:"}));
  EXPECT_TRUE(throws_error_with([&] { File::create(dir / "no/such/dir/x.h5"); },
                                {"no/such/dir/x.h5", "cannot create the file"}));
}

// A write that fails for want of space says so: HDF5's own words for it ("slist already
// enabled?") name neither the disk nor the limit. A file-size limit stands in for the full disk.
TEST(Hdf5, AFullDiskIsNamedWhenTheFileCannotBeWritten) {
  ScratchDir dir;
  const std::filesystem::path path = dir / "full.h5";
  testing::FileSizeLimit limit(16384);
  ASSERT_TRUE(limit.ok());
  const std::vector<float> values(100000, 0.25f);  // 400 KB: far past the limit
  EXPECT_TRUE(throws_error_with(
      [&] {
        File file = File::create(path);
        {
          const std::vector<std::int64_t> shape{100000};
          // Chunked: the rows wait in HDF5's chunk cache, and the write fails at close.
          file.root()
              .create_dataset("x", DType::kFloat32, shape, {.chunk = {100000}})
              .write_rows(0, std::span(values));
        }
        file.close();
      },
      {"full.h5: cannot write the file; it reached the file-size limit (ulimit -f: 16384 bytes)"}));
}

// A superblock with 2-byte addresses is refused before the library reads it: this 31-byte file (a
// hdf5_fuzz finding) made H5Fopen take 3 GB and 10 s. So are sizes HDF5 itself does not allow.
TEST(Hdf5, ASuperblockWithImpossibleSizesIsRefusedBeforeTheLibraryReadsIt) {
  ScratchDir dir;
  const std::string bytes(
      "\x89HDF\r\n\x1a\n\0\0\0\0\0\x02\x08\xb6\x08\0\0\x80\0\0\0\xca"
      "\xff\xff\xff\xff\xff\xff\xff\x08",
      31);
  testing::write_bytes(dir / "two.h5", bytes);
  EXPECT_TRUE(throws_error_with([&] { File::open(dir / "two.h5"); },
                                {"two.h5", "addresses of 2 bytes: expected 4, 8, 16 or 32"}));
  std::string lengths = bytes;
  lengths[13] = '\x08';
  lengths[14] = '\xb6';
  testing::write_bytes(dir / "lengths.h5", lengths);
  EXPECT_TRUE(
      throws_error_with([&] { File::open(dir / "lengths.h5"); },
                        {"lengths.h5", "lengths of 182 bytes: expected 2, 4, 8, 16 or 32"}));
  testing::write_bytes(dir / "short.h5", bytes.substr(0, 12));
  EXPECT_TRUE(
      throws_error_with([&] { File::open(dir / "short.h5"); }, {"short.h5", "not an HDF5 file"}));
}

// A global heap (where variable-length strings live) whose walk would not move on is refused
// before HDF5 reads it: libhdf5 1.10 loops for ever on a free-space object of size 0 (a
// hdf5_fuzz finding). Here a file of ours has its second heap object made one.
TEST(Hdf5, ADamagedGlobalHeapIsRefusedNotLoopedOn) {
  ScratchDir dir;
  write_example(dir / "a.h5", 0);  // its string attribute is in a global heap
  std::string bytes = testing::read_text(dir / "a.h5");
  const std::size_t heap = bytes.find("GCOL\x01");
  ASSERT_NE(heap, std::string::npos);
  const std::size_t second =
      heap + 16 + 16 + (static_cast<unsigned char>(bytes[heap + 24]) + 7) / 8 * 8;
  bytes.replace(second, 16, std::string(16, '\0'));  // index 0 (free space), size 0
  testing::write_bytes(dir / "heap.h5", bytes);
  EXPECT_TRUE(throws_error_with([&] { File::open(dir / "heap.h5"); },
                                {"heap.h5", "a damaged global heap", "claims 0 bytes"}));
  EXPECT_NO_THROW(File::open(dir / "a.h5"));
}

}  // namespace
}  // namespace smplsynth::io::hdf5
