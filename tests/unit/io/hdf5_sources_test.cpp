// Tests for what io::hdf5 refuses to read: anything that would take bytes from another file than
// the one opened (an external link, external storage, a virtual dataset), except virtual sources
// beside a file opened with Sources::kFilesBesideIt. The hostile files are made with
// support/hostile_hdf5.hpp and io::hdf5's own writer.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "smplsynth/io/hdf5.hpp"
#include "support/hostile_hdf5.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io::hdf5 {
namespace {

using testing::ScratchDir;
using testing::throws_error_with;

// A file with the group /g and the int32 dataset /g/x of shape (2, 3).
void write_plain_file(const std::filesystem::path& path) {
  File file = File::create(path);
  {
    const std::vector<std::int64_t> shape{2, 3};
    const std::vector<std::int32_t> values{1, 2, 3, 4, 5, 6};
    file.root()
        .create_group("g")
        .create_dataset("x", DType::kInt32, shape)
        .write_rows(0, std::span(values));
  }
  file.close();
}

// A file whose dataset /v is virtual, mapping /g/x of `source` as its two rows.
void write_virtual_file(const std::filesystem::path& path, const std::string& source) {
  File file = File::create(path);
  {
    const std::vector<std::int64_t> shape{2, 3};
    const std::vector<VirtualSource> sources{{source, "/g/x", 0, 2}};
    file.root().create_virtual_dataset("v", DType::kInt32, shape, sources);
  }
  file.close();
}

TEST(Hdf5Sources, AnExternalLinkIsRefusedNamingWhereItLeads) {
  ScratchDir dir;
  write_plain_file(dir / "a.h5");
  write_plain_file(dir / "other.h5");
  testing::put_external_link(dir / "a.h5", "/leak", "/etc/passwd", "/x");
  testing::put_external_link(dir / "a.h5", "/g/x", "other.h5", "/g/x");
  const File file = File::open(dir / "a.h5");
  EXPECT_TRUE(throws_error_with([&] { file.root().open_dataset("leak"); },
                                {"a.h5:/leak", "an external link to /etc/passwd:/x",
                                 "follows no link out of the file it reads"}));
  EXPECT_TRUE(throws_error_with([&] { file.root().open_group("leak"); },
                                {"a.h5:/leak", "an external link to /etc/passwd:/x"}));
  // Even to a readable HDF5 file beside it, and when the file allows virtual sources there.
  const File beside = File::open(dir / "a.h5", File::Mode::kRead, Sources::kFilesBesideIt);
  EXPECT_TRUE(throws_error_with([&] { beside.root().open_group("g").open_dataset("x"); },
                                {"a.h5:/g/x", "an external link to other.h5:/g/x"}));
}

TEST(Hdf5Sources, ExternalStorageIsRefused) {
  ScratchDir dir;
  write_plain_file(dir / "a.h5");
  testing::add_externally_stored_dataset(dir / "a.h5", "raw", "/etc/passwd");
  const File file = File::open(dir / "a.h5", File::Mode::kRead, Sources::kFilesBesideIt);
  EXPECT_TRUE(
      throws_error_with([&] { file.root().open_dataset("raw"); },
                        {"a.h5:/raw", "stores its values in the external file '/etc/passwd'",
                         "reads values only from the file itself"}));
}

TEST(Hdf5Sources, AVirtualDatasetIsRefusedInAFileThatMustHoldItsOwnValues) {
  ScratchDir dir;
  write_plain_file(dir / "part.h5");
  write_virtual_file(dir / "v.h5", "part.h5");
  EXPECT_TRUE(throws_error_with([&] { File::open(dir / "v.h5").root().open_dataset("v"); },
                                {"v.h5:/v", "a virtual dataset (its rows come from part.h5:/g/x)",
                                 "expected its values in the file itself"}));
  const File beside = File::open(dir / "v.h5", File::Mode::kRead, Sources::kFilesBesideIt);
  EXPECT_EQ(to_c_order<std::int32_t>(beside.root().open_dataset("v").read(), "v"),
            (std::vector<std::int32_t>{1, 2, 3, 4, 5, 6}));
}

TEST(Hdf5Sources, VirtualSourcesOutsideTheFolderAreRefused) {
  ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> outside{
      {"/etc/passwd", "an absolute path"},
      {"../part.h5", "a path through '..'"},
      {"sub/../../part.h5", "a path through '..'"},
      {"part-%%.h5", "a file name pattern ('%')"}};
  for (const auto& [source, reason] : outside) {
    write_virtual_file(dir / "v.h5", source);
    const File file = File::open(dir / "v.h5", File::Mode::kRead, Sources::kFilesBesideIt);
    EXPECT_TRUE(throws_error_with([&] { file.root().open_dataset("v"); },
                                  {"v.h5:/v", "a virtual dataset mapping " + source + ":/g/x",
                                   reason, "expected a file named relative to the folder"}))
        << source;
  }
}

}  // namespace
}  // namespace smplsynth::io::hdf5
