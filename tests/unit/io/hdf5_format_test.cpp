// The checks io::hdf5 makes on a file's bytes before libhdf5 parses them (io/hdf5_format.hpp),
// through File and Group: a damaged virtual dataset mapping list is refused, not decoded.
#include "io/hdf5_format.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "smplsynth/io/hdf5.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io::hdf5 {
namespace {

using testing::ScratchDir;
using testing::throws_error_with;

std::span<const std::byte> as_bytes(std::string_view text) {
  return {reinterpret_cast<const std::byte*>(text.data()), text.size()};
}

// The test vectors of lookup3.c's own driver (Bob Jenkins): an implementation apart from ours.
TEST(Hdf5Format, Lookup3GivesTheValuesOfItsReferenceImplementation) {
  EXPECT_EQ(format::lookup3(as_bytes("")), 0xdeadbeefu);
  EXPECT_EQ(format::lookup3(as_bytes("Four score and seven years ago")), 0x17770551u);
  EXPECT_EQ(format::lookup3(as_bytes("Four score and seven years ago"), 1), 0xcd628161u);
}

// A file all.h5 whose virtual dataset "x" maps rows of parts/p0.h5 and parts/p1.h5.
void write_virtual_file(const ScratchDir& dir) {
  std::filesystem::create_directories(dir / "parts");
  for (int part = 0; part < 2; ++part) {
    File file = File::create(dir / ("parts/p" + std::to_string(part) + ".h5"));
    {
      const std::vector<std::int64_t> shape{2, 2};
      const std::vector<std::int32_t> values{part, 1, 2, 3};
      file.root().create_dataset("x", DType::kInt32, shape).write_rows(0, std::span(values));
    }
    file.close();
  }
  File file = File::create(dir / "all.h5");
  {
    const std::vector<std::int64_t> shape{4, 2};
    const std::vector<VirtualSource> sources{{"parts/p0.h5", "/x", 0, 2},
                                             {"parts/p1.h5", "/x", 2, 2}};
    file.root().create_virtual_dataset("x", DType::kInt32, shape, sources);
  }
  file.close();
}

// Where the mapping list libhdf5 wrote lies in a file's bytes: it starts with version 0 and
// the number of entries (8 bytes), then the first entry's names; the global heap object's size
// is in the 8 bytes before it.
struct MappingList {
  std::size_t begin = 0;
  std::size_t size = 0;
};

MappingList find_mapping_list(const std::string& bytes) {
  const std::size_t names = bytes.find(std::string("parts/p0.h5\0/x\0", 15));
  EXPECT_NE(names, std::string::npos);
  const std::size_t begin = names - 9;
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + begin - 8, 8);  // little-endian, as the machine
  return {begin, static_cast<std::size_t>(size)};
}

std::uint32_t stored_checksum(const std::string& bytes, const MappingList& list) {
  std::uint32_t checksum = 0;
  std::memcpy(&checksum, bytes.data() + list.begin + list.size - 4, 4);
  return checksum;
}

void store_checksum(std::string& bytes, const MappingList& list) {
  const std::uint32_t checksum =
      format::lookup3(as_bytes(std::string_view(bytes).substr(list.begin, list.size - 4)));
  std::memcpy(bytes.data() + list.begin + list.size - 4, &checksum, 4);
}

TEST(Hdf5Format, Lookup3IsTheChecksumLibhdf5WritesOnAMappingList) {
  ScratchDir dir;
  write_virtual_file(dir);
  const std::string bytes = testing::read_text(dir / "all.h5");
  const MappingList list = find_mapping_list(bytes);
  ASSERT_GT(list.size, 4u);
  std::string copy = bytes;
  store_checksum(copy, list);
  EXPECT_EQ(copy, bytes);
  EXPECT_NE(stored_checksum(bytes, list), 0u);
}

// The first entry's virtual selection: after the two names and the source selection ('all', 16
// bytes), a hyperslab of version 1 (type, version, reserved, length, then its rank).
std::size_t first_virtual_rank(const std::string& bytes, const MappingList& list) {
  const std::size_t selection = list.begin + 9 + 15 + 16;
  EXPECT_EQ(bytes.substr(selection, 8), std::string("\x02\0\0\0\x01\0\0\0", 8));
  return selection + 16;
}

// libhdf5 1.10 decodes the selections before it compares the checksum, and a rank of 62,979
// overflowed a stack buffer in H5S_select_deserialize (glibc aborted: a hdf5_fuzz finding, seed
// vds_selection_rank_62979.h5). The list is refused, by its checksum or, when the checksum was
// made to match, by the rank itself.
TEST(Hdf5Format, ADamagedMappingListIsRefusedBeforeLibhdf5DecodesIt) {
  ScratchDir dir;
  write_virtual_file(dir);
  const std::string bytes = testing::read_text(dir / "all.h5");
  const MappingList list = find_mapping_list(bytes);
  std::string damaged = bytes;
  damaged.replace(first_virtual_rank(bytes, list), 4, std::string("\x03\xf6\0\0", 4));
  testing::write_bytes(dir / "damaged.h5", damaged);
  const auto open_x = [&](const char* name) {
    return File::open(dir / name, File::Mode::kRead, Sources::kFilesBesideIt)
        .root()
        .open_dataset("x");
  };
  EXPECT_TRUE(throws_error_with(
      [&] { open_x("damaged.h5"); },
      {"damaged.h5:/x: a damaged HDF5 file: the mapping list of a virtual dataset (global heap "
       "object",
       "has the checksum", "but its bytes give"}));

  store_checksum(damaged, list);
  testing::write_bytes(dir / "rank.h5", damaged);
  EXPECT_TRUE(
      throws_error_with([&] { open_x("rank.h5"); },
                        {"rank.h5:/x", "holds a selection of rank 62979: expected 1 to 32"}));

  // An entry count no list of its size can hold (each entry takes at least 34 bytes).
  std::string count = bytes;
  count.replace(list.begin + 1, 8, std::string("\xff\xff\xff\xff\0\0\0\0", 8));
  store_checksum(count, list);
  testing::write_bytes(dir / "count.h5", count);
  EXPECT_TRUE(throws_error_with([&] { open_x("count.h5"); },
                                {"count.h5:/x", "claims 4294967295 entries in"}));

  // A name whose NUL was overwritten runs into the selections, and they then fail to parse.
  std::string name = bytes;
  name[list.begin + 9 + 11] = 'x';
  store_checksum(name, list);
  testing::write_bytes(dir / "name.h5", name);
  EXPECT_TRUE(throws_error_with([&] { open_x("name.h5"); }, {"name.h5:/x", "a damaged HDF5 file"}));

  const Dataset x = open_x("all.h5");
  EXPECT_EQ(to_c_order<std::int32_t>(x.read(), "x"),
            (std::vector<std::int32_t>{0, 1, 2, 3, 1, 1, 2, 3}));
}

}  // namespace
}  // namespace smplsynth::io::hdf5
