// Tests for smplsynth/io/npz.hpp: reading numpy's .npz archives, writing them atomically and
// reproducibly, and refusing malformed archives with errors that name the archive and member.
#include "smplsynth/io/npz.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/zip_archive.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"
#include "smplsynth/io/npy.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

namespace fs = std::filesystem;
using smplsynth::testing::data_path;
using smplsynth::testing::read_text;
using smplsynth::testing::ScratchDir;
using smplsynth::testing::as_span;
using smplsynth::testing::throws_error_with;
using smplsynth::testing::write_bytes;

NpzArrays read_bytes(const std::string& bytes, std::string_view where = "memory.npz") {
  return read_npz_bytes(as_span(bytes), where);
}

std::string npy_text(const NdArray& array) {
  const std::vector<std::byte> bytes = serialize_npy(array);
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// -- a minimal zip writer (PKWARE APPNOTE 4.3.7 local header, 4.3.12 central header, 4.3.16 end
// record), stored members only, so that malformed archives can be made byte by byte ----------

std::uint32_t crc32(std::string_view bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char c : bytes) {
    crc ^= static_cast<unsigned char>(c);
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void put16(std::string& out, std::uint32_t v) {
  out.push_back(static_cast<char>(v & 0xFF));
  out.push_back(static_cast<char>((v >> 8) & 0xFF));
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xFFFF);
  put16(out, v >> 16);
}

struct ZipMember {
  std::string name;
  std::string data;
  std::uint32_t crc_xor = 0;       // non-zero: store a wrong CRC
  std::int64_t claimed_size = -1;  // >= 0: claim this size (compressed and not) instead
};

std::string make_zip(const std::vector<ZipMember>& members) {
  std::string out, central;
  for (const ZipMember& m : members) {
    const std::uint32_t offset = static_cast<std::uint32_t>(out.size());
    const std::uint32_t crc = crc32(m.data) ^ m.crc_xor;
    const std::uint32_t size = m.claimed_size >= 0 ? static_cast<std::uint32_t>(m.claimed_size)
                                                   : static_cast<std::uint32_t>(m.data.size());
    put32(out, 0x04034b50);
    put16(out, 20);      // version needed
    put16(out, 0);       // flags
    put16(out, 0);       // stored
    put16(out, 0);       // time 00:00
    put16(out, 0x0021);  // date 1980-01-01
    put32(out, crc);
    put32(out, size);
    put32(out, size);
    put16(out, static_cast<std::uint32_t>(m.name.size()));
    put16(out, 0);
    out += m.name;
    out += m.data;

    put32(central, 0x02014b50);
    put16(central, 20);
    put16(central, 20);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0);
    put16(central, 0x0021);
    put32(central, crc);
    put32(central, size);
    put32(central, size);
    put16(central, static_cast<std::uint32_t>(m.name.size()));
    put16(central, 0);  // extra
    put16(central, 0);  // comment
    put16(central, 0);  // disk
    put16(central, 0);  // internal attributes
    put32(central, 0);  // external attributes
    put32(central, offset);
    central += m.name;
  }
  const std::uint32_t central_offset = static_cast<std::uint32_t>(out.size());
  out += central;
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<std::uint32_t>(members.size()));
  put16(out, static_cast<std::uint32_t>(members.size()));
  put32(out, static_cast<std::uint32_t>(central.size()));
  put32(out, central_offset);
  put16(out, 0);
  return out;
}

NdArray float_array(std::vector<std::int64_t> shape, float start) {
  std::int64_t count = 1;
  for (const auto extent : shape)
    count *= extent;
  std::vector<float> values(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = start + 0.25f * static_cast<float>(i);
  return make_ndarray<float>(values, std::move(shape));
}

NpzArrays sample_arrays() {
  NpzArrays arrays;
  arrays["v_template"] = float_array({42, 3}, -1.0f);
  const std::vector<std::int64_t> parents = {-1, 0, 0, 0, 1, 2};
  arrays["parents"] = make_ndarray<std::int64_t>(parents, {6});
  const std::vector<std::uint32_t> table = {4294967295u, 0, 0, 0, 1, 2, 3, 4};
  arrays["kintree_table"] = make_ndarray<std::uint32_t>(table, {2, 4});
  const std::vector<double> scalar = {3.5};
  arrays["scale"] = make_ndarray<double>(scalar, {});
  const std::vector<std::uint8_t> mask = {1, 0, 1};
  arrays["mask"] = make_ndarray<std::uint8_t>(mask, {3});
  NdArray fortran = float_array({2, 3, 4}, 5.0f);
  fortran.fortran_order = true;
  arrays["shapedirs"] = fortran;
  arrays["empty"] = float_array({0, 3}, 0.0f);
  return arrays;
}

void expect_same(const NpzArrays& a, const NpzArrays& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [key, array] : a) {
    SCOPED_TRACE(key);
    ASSERT_TRUE(b.contains(key));
    const NdArray& other = b.at(key);
    EXPECT_EQ(array.dtype, other.dtype);
    EXPECT_EQ(array.shape, other.shape);
    EXPECT_EQ(array.fortran_order, other.fortran_order);
    EXPECT_EQ(array.data, other.data);
  }
}

std::vector<std::string> directory_listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// -- reading -----------------------------------------------------------------------------------

TEST(NpzRead, TinyModelKeysShapesAndDtypes) {
  const NpzArrays arrays = read_npz(data_path("tiny_model.npz"));
  std::vector<std::string> keys;
  for (const auto& [key, array] : arrays)
    keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"J_regressor", "f", "kintree_table", "posedirs",
                                            "shapedirs", "v_template", "weights"}));
  const auto shape = [&](const std::string& key) { return arrays.at(key).shape; };
  using Shape = std::vector<std::int64_t>;
  EXPECT_EQ(shape("v_template"), (Shape{42, 3}));
  EXPECT_EQ(shape("shapedirs"), (Shape{42, 3, 10}));
  EXPECT_EQ(shape("posedirs"), (Shape{42, 3, 207}));
  EXPECT_EQ(shape("J_regressor"), (Shape{24, 42}));
  EXPECT_EQ(shape("weights"), (Shape{42, 24}));
  EXPECT_EQ(shape("kintree_table"), (Shape{2, 24}));
  EXPECT_EQ(shape("f"), (Shape{80, 3}));
  for (const char* key : {"v_template", "shapedirs", "posedirs", "J_regressor", "weights"})
    EXPECT_EQ(arrays.at(key).dtype, DType::kFloat64) << key;
  EXPECT_EQ(arrays.at("kintree_table").dtype, DType::kInt64);
  EXPECT_EQ(arrays.at("f").dtype, DType::kInt64);

  const std::vector<std::int64_t> kintree =
      to_c_order<std::int64_t>(arrays.at("kintree_table"), "k");
  EXPECT_EQ(kintree[0], -1);  // root parent
  EXPECT_EQ(kintree[24 + 23], 23);
  // Rows of J_regressor sum to exactly 1 (they are k/1024).
  const std::vector<double> regressor = to_c_order<double>(arrays.at("J_regressor"), "J");
  for (int j = 0; j < 24; ++j) {
    double sum = 0.0;
    for (int v = 0; v < 42; ++v)
      sum += regressor[j * 42 + v];
    EXPECT_EQ(sum, 1.0) << "joint " << j;
  }
}

TEST(NpzRead, FromMemoryEqualsFromFile) {
  const std::string bytes = read_text(data_path("tiny_model.npz"));
  expect_same(read_bytes(bytes), read_npz(data_path("tiny_model.npz")));
}

TEST(NpzRead, MissingFileIsAnErrorNamingIt) {
  ScratchDir dir;
  const fs::path missing = dir / "absent.npz";
  EXPECT_TRUE(throws_error_with([&] { read_npz(missing); }, {missing.string()}));
}

TEST(NpzRead, HandMadeArchive) {
  const NdArray a = float_array({2, 2}, 1.0f);
  const std::string zip =
      make_zip({{"a.npy", npy_text(a)}, {"dir/b.npy", npy_text(float_array({3}, 0.0f))}});
  const NpzArrays arrays = read_bytes(zip);
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_EQ(arrays.at("a").data, a.data);
  EXPECT_EQ(arrays.at("dir/b").shape, (std::vector<std::int64_t>{3}));
  EXPECT_TRUE(read_bytes(make_zip({})).empty());
}

TEST(NpzRead, OnlyTheListedKeysAreParsed) {
  // numpy's bytes dtype (AMASS's marker_labels), which io does not read, written by hand.
  std::string header = "{'descr': '|S7', 'fortran_order': False, 'shape': (2,), }";
  header.resize(128 - 10 - 1, ' ');  // magic, version and length take 10 bytes
  header += '\n';
  const std::string labels = std::string("\x93NUMPY\x01\x00", 8) + char(header.size()) +
                             std::string(1, '\0') + header +
                             std::string("LFHD\0\0\0RFHD\0\0\0", 14);
  const NdArray a = float_array({2, 2}, 1.0f);
  const std::string zip = make_zip({{"a.npy", npy_text(a)}, {"labels.npy", labels}});
  EXPECT_TRUE(throws_error_with([&] { read_bytes(zip); }, {"memory.npz: labels.npy", "|S7"}));

  constexpr std::array<std::string_view, 2> keys = {"a", "absent"};
  const NpzArrays arrays = read_npz_bytes(as_span(zip), "memory.npz", keys);
  ASSERT_EQ(arrays.size(), 1u);
  EXPECT_EQ(arrays.at("a").data, a.data);
  // Member names are checked whether listed or not.
  const std::string mixed = make_zip({{"a.npy", npy_text(a)}, {"readme.txt", "hello"}});
  EXPECT_TRUE(throws_error_with([&] { read_npz_bytes(as_span(mixed), "m.npz", keys); },
                                {"m.npz: readme.txt", ".npy"}));
}

// -- writing -----------------------------------------------------------------------------------

TEST(NpzWrite, RoundTripStoredAndDeflate) {
  ScratchDir dir;
  const NpzArrays arrays = sample_arrays();
  for (const auto compression : {NpzCompression::kStored, NpzCompression::kDeflate}) {
    const fs::path path =
        dir / (compression == NpzCompression::kStored ? "stored.npz" : "deflate.npz");
    write_npz(path, arrays, compression);
    expect_same(arrays, read_npz(path));
    expect_same(arrays, read_bytes(read_text(path)));
  }
  // Deflate actually compresses (the arrays are regular).
  EXPECT_LT(fs::file_size(dir / "deflate.npz"), fs::file_size(dir / "stored.npz"));
}

TEST(NpzWrite, RoundTripsTheTinyModel) {
  ScratchDir dir;
  const NpzArrays model = read_npz(data_path("tiny_model.npz"));
  write_npz(dir / "copy.npz", model, NpzCompression::kDeflate);
  expect_same(model, read_npz(dir / "copy.npz"));
}

TEST(NpzWrite, OverwritesAnExistingArchive) {
  ScratchDir dir;
  write_npz(dir / "out.npz", sample_arrays());
  NpzArrays smaller;
  smaller["only"] = float_array({2}, 0.0f);
  write_npz(dir / "out.npz", smaller);
  expect_same(smaller, read_npz(dir / "out.npz"));
}

TEST(NpzWrite, BytesAreDeterministic) {
  ScratchDir dir;
  const NpzArrays arrays = sample_arrays();
  for (const auto compression : {NpzCompression::kStored, NpzCompression::kDeflate}) {
    write_npz(dir / "one.npz", arrays, compression);
    write_npz(dir / "two.npz", arrays, compression);
    const std::string one = read_text(dir / "one.npz");
    EXPECT_EQ(one, read_text(dir / "two.npz"));
    // Every local header carries the fixed 1980-01-01 00:00 timestamp, not the time of writing.
    std::size_t headers = 0;
    for (std::size_t at = one.find("PK\x03\x04"); at != std::string::npos;
         at = one.find("PK\x03\x04", at + 4)) {
      ASSERT_LE(at + 14, one.size());
      EXPECT_EQ(one.substr(at + 10, 4), std::string("\x00\x00\x21\x00", 4)) << "header at " << at;
      ++headers;
    }
    EXPECT_GE(headers, arrays.size());
  }
}

TEST(NpzWrite, MissingDirectoryIsAnErrorAndCreatesNothing) {
  ScratchDir dir;
  const fs::path path = dir / "missing" / "out.npz";
  EXPECT_TRUE(throws_error_with([&] { write_npz(path, sample_arrays()); }, {path.string()}));
  EXPECT_FALSE(fs::exists(dir / "missing"));
  EXPECT_TRUE(directory_listing(dir.path()).empty());
}

TEST(NpzWrite, TargetThatIsADirectoryIsAnError) {
  ScratchDir dir;
  fs::create_directory(dir / "out.npz");
  write_bytes(dir / "out.npz" / "keep.txt", "keep");
  EXPECT_TRUE(throws_error_with([&] { write_npz(dir / "out.npz", sample_arrays()); },
                                {(dir / "out.npz").string()}));
  EXPECT_TRUE(fs::is_directory(dir / "out.npz"));
  EXPECT_EQ(read_text(dir / "out.npz" / "keep.txt"), "keep");
}

TEST(NpzWrite, FailedWriteLeavesTheExistingFileUntouched) {
  ScratchDir dir;
  const fs::path path = dir / "model.npz";
  write_bytes(path, "the previous contents");
  NpzArrays big;
  big["v"] = float_array({10000, 3}, 0.0f);  // 120 KB: far past the limit below
  {
    testing::FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    EXPECT_TRUE(throws_error_with([&] { write_npz(path, big); }, {path.string()}));
  }
  EXPECT_EQ(read_text(path), "the previous contents");
  // No half-written temporary is left beside it either.
  EXPECT_EQ(directory_listing(dir.path()), (std::vector<std::string>{"model.npz"}));

  // A failed first write leaves nothing at all.
  const fs::path fresh = dir / "fresh.npz";
  {
    testing::FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    EXPECT_TRUE(throws_error_with([&] { write_npz(fresh, big); }, {fresh.string()}));
  }
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(directory_listing(dir.path()), (std::vector<std::string>{"model.npz"}));
}

// The spooled members of NpzWriter, appended in parts and interleaved, read back as the arrays
// they are, beside a whole member; numpy's order and dtype come from the shape given.
TEST(NpzWrite, SpooledMembersAppendedInPartsReadBackWhole) {
  ScratchDir dir;
  const fs::path path = dir / "streamed.npz";
  std::vector<float> a(5 * 4 * 3), b(5 * 2);
  for (std::size_t i = 0; i < a.size(); ++i)
    a[i] = 0.5f * static_cast<float>(i);
  for (std::size_t i = 0; i < b.size(); ++i)
    b[i] = -static_cast<float>(i);
  {
    NpzWriter writer(path);
    const std::size_t first = writer.spool("a", DType::kFloat32, {5, 4, 3});
    const std::size_t second = writer.spool("b", DType::kFloat32, {5, 2});
    for (std::size_t row = 0; row < 5; ++row) {  // one body of each at a time
      writer.append(first, std::span<const float>(a).subspan(row * 12, 12));
      writer.append(second, std::span<const float>(b).subspan(row * 2, 2));
    }
    writer.add("c", float_array({2}, 7.0f));
    writer.commit();
  }
  const NpzArrays back = read_npz(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back.at("a").shape, (std::vector<std::int64_t>{5, 4, 3}));
  EXPECT_EQ(to_c_order<float>(back.at("a"), ""), a);
  EXPECT_EQ(to_c_order<float>(back.at("b"), ""), b);
  EXPECT_EQ(to_c_order<float>(back.at("c"), ""), (std::vector<float>{7.0f, 7.25f}));
  // The spool files are gone: only the archive is left.
  EXPECT_EQ(directory_listing(dir.path()), (std::vector<std::string>{"streamed.npz"}));
}

TEST(NpzWrite, ASpoolLeftShortIsAnErrorAndLeavesNothing) {
  ScratchDir dir;
  const fs::path path = dir / "short.npz";
  {
    NpzWriter writer(path);
    const std::size_t member = writer.spool("vertices", DType::kFloat32, {3, 2});
    const std::vector<float> four(4, 1.0f);
    writer.append(member, std::span<const float>(four));
    EXPECT_TRUE(
        throws_error_with([&] { writer.commit(); },
                          {"short.npz: vertices.npy: 8 bytes of the array were never written"}));
  }
  EXPECT_TRUE(directory_listing(dir.path()).empty());
}

TEST(NpzWrite, AFullDiskWhileSpoolingIsAnErrorAndLeavesNothing) {
  ScratchDir dir;
  const fs::path path = dir / "full.npz";
  const std::vector<float> rows(3000, 0.5f);  // 12 KB a part: past the limit below
  {
    NpzWriter writer(path);
    const std::size_t member = writer.spool("vertices", DType::kFloat32, {10, 3000});
    testing::FileSizeLimit limit(4096);
    ASSERT_TRUE(limit.ok());
    EXPECT_TRUE(throws_error_with(
        [&] {
          for (int part = 0; part < 10; ++part)
            writer.append(member, std::span<const float>(rows));
          writer.commit();
        },
        {"full.npz.vertices.npy.partial", "cannot write"}));
  }
  EXPECT_TRUE(directory_listing(dir.path()).empty());
}

TEST(OutOfMemory, NamesWhatWasBeingReadOrMade) {
  const auto allocate = [] { return std::vector<int>(1); };
  EXPECT_EQ(naming_memory("x.npz", "reading it", allocate).size(), 1u);
  try {
    naming_memory("--out d", "making the dataset", [] {
      return naming_memory("d/model.pkl", "reading it", []() -> int { throw std::bad_alloc(); });
    });
    FAIL() << "expected OutOfMemory";
  } catch (const OutOfMemory& e) {
    EXPECT_STREQ(e.what(), "d/model.pkl: out of memory while reading it");  // the innermost
  }
}

// -- malformed archives --------------------------------------------------------------------------

TEST(NpzMalformed, TruncatedArchive) {
  ScratchDir dir;
  const std::string whole = read_text(data_path("tiny_model.npz"));
  const std::string half = whole.substr(0, whole.size() / 2);
  EXPECT_TRUE(throws_error_with([&] { read_bytes(half, "half.npz"); }, {"half.npz"}));
  write_bytes(dir / "half.npz", half);
  EXPECT_TRUE(
      throws_error_with([&] { read_npz(dir / "half.npz"); }, {(dir / "half.npz").string()}));
  // Every shorter prefix is refused too, none crashes.
  for (std::size_t length :
       {std::size_t{0}, std::size_t{1}, std::size_t{4}, std::size_t{21}, std::size_t{22},
        std::size_t{100}, whole.size() - 22, whole.size() - 1})
    EXPECT_TRUE(
        throws_error_with([&] { read_bytes(whole.substr(0, length), "cut.npz"); }, {"cut.npz"}))
        << length;
}

TEST(NpzMalformed, NotAZip) {
  ScratchDir dir;
  EXPECT_TRUE(throws_error_with(
      [&] { read_bytes("this is plain text, not an archive", "text.npz"); }, {"text.npz", "zip"}));
  // A bare .npy is not an .npz.
  const std::string npy = npy_text(float_array({3}, 0.0f));
  EXPECT_TRUE(throws_error_with([&] { read_bytes(npy, "array.npz"); }, {"array.npz"}));
  write_bytes(dir / "text.npz", "plain text");
  EXPECT_TRUE(
      throws_error_with([&] { read_npz(dir / "text.npz"); }, {(dir / "text.npz").string()}));
  write_bytes(dir / "empty.npz", "");
  EXPECT_TRUE(
      throws_error_with([&] { read_npz(dir / "empty.npz"); }, {(dir / "empty.npz").string()}));
  EXPECT_TRUE(throws_error_with([&] { read_bytes("", "empty.npz"); }, {"empty.npz"}));
}

TEST(NpzMalformed, MemberNotEndingInNpy) {
  const std::string npy = npy_text(float_array({3}, 0.0f));
  const std::string zip = make_zip({{"good.npy", npy}, {"readme.txt", "hello"}});
  EXPECT_TRUE(throws_error_with([&] { read_bytes(zip, "mixed.npz"); },
                                {"mixed.npz", "readme.txt", ".npy"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        read_bytes(make_zip({{".npy", npy}}), "x.npz");
      },
      {"x.npz", ".npy"}));
  EXPECT_TRUE(throws_error_with(
      [&] {
        read_bytes(make_zip({{"a.npy.bak", npy}}), "x.npz");
      },
      {"x.npz", "a.npy.bak"}));
}

TEST(NpzMalformed, CorruptMemberNamesArchiveAndMember) {
  const std::string good = npy_text(float_array({3}, 0.0f));
  const std::string zip = make_zip({{"good.npy", good}, {"posedirs.npy", "not an npy at all"}});
  EXPECT_TRUE(throws_error_with([&] { read_bytes(zip, "model.npz"); },
                                {"model.npz: posedirs.npy", "magic"}));
  // A member whose header is fine but whose data is one element short.
  const std::string short_data = good.substr(0, good.size() - 4);
  EXPECT_TRUE(throws_error_with(
      [&] {
        read_bytes(make_zip({{"weights.npy", short_data}}), "model.npz");
      },
      {"model.npz: weights.npy", "expected 12"}));
  // And when read from a file, the file's path and the member are named.
  ScratchDir dir;
  write_bytes(dir / "model.npz", zip);
  EXPECT_TRUE(throws_error_with([&] { read_npz(dir / "model.npz"); },
                                {(dir / "model.npz").string() + ": posedirs.npy"}));
}

TEST(NpzMalformed, DuplicateMember) {
  const std::string npy = npy_text(float_array({3}, 0.0f));
  EXPECT_TRUE(throws_error_with(
      [&] {
        read_bytes(make_zip({{"a.npy", npy}, {"a.npy", npy}}), "dup.npz");
      },
      {"dup.npz"}));
}

TEST(NpzMalformed, CrcMismatchInAStoredMember) {
  ScratchDir dir;
  NpzArrays arrays;
  arrays["v"] = float_array({100, 3}, 0.0f);
  write_npz(dir / "ok.npz", arrays, NpzCompression::kStored);
  std::string bytes = read_text(dir / "ok.npz");
  expect_same(arrays, read_bytes(bytes));
  // Flip one byte well inside the member's array data (past its 128-byte npy header).
  const std::size_t npy_start = bytes.find("\x93NUMPY");
  ASSERT_NE(npy_start, std::string::npos);
  bytes[npy_start + 600] ^= 0x40;
  EXPECT_TRUE(throws_error_with([&] { read_bytes(bytes, "flipped.npz"); },
                                {"flipped.npz", "v.npy", "CRC"}));
  write_bytes(dir / "flipped.npz", bytes);
  EXPECT_TRUE(throws_error_with([&] { read_npz(dir / "flipped.npz"); }, {"flipped.npz", "v.npy"}));

  // The same with a hand-made archive whose recorded CRC is wrong.
  const std::string npy = npy_text(float_array({3}, 0.0f));
  EXPECT_TRUE(throws_error_with(
      [&] {
        read_bytes(make_zip({{"a.npy", npy, 0x1234}}), "crc.npz");
      },
      {"crc.npz", "a.npy"}));
}

TEST(NpzMalformed, MemberClaimingMoreBytesThanTheArchiveHolds) {
  const std::string npy = npy_text(float_array({3}, 0.0f));
  for (const std::int64_t claimed :
       {std::int64_t{1000}, std::int64_t{0x7FFFFFFF}, std::int64_t{0xFFFFFFF0}}) {
    EXPECT_TRUE(throws_error_with(
        [&] {
          read_bytes(make_zip({{"a.npy", npy, 0, claimed}}), "liar.npz");
        },
        {"liar.npz"}))
        << claimed;
  }
}

}  // namespace
}  // namespace smplsynth::io

namespace smplsynth::io {
namespace {

// The archive of one deflated member "v.npy" (a 1000-float array of zeros) whose local and
// central headers declare `declared` uncompressed bytes instead of the true size.
std::string deflated_zip_declaring(std::uint32_t declared) {
  ScratchDir dir;
  NpzArrays arrays;
  arrays["v"] = make_ndarray<float>(std::vector<float>(1000, 0.0f), {1000});
  write_npz(dir / "v.npz", arrays, NpzCompression::kDeflate);
  std::string bytes = read_text(dir / "v.npz");
  const auto declare_at = [&](std::string_view signature, std::size_t offset) {
    const std::size_t header = bytes.find(signature);
    EXPECT_NE(header, std::string::npos);
    std::string size;
    put32(size, declared);
    bytes.replace(header + offset, 4, size);
  };
  declare_at(std::string_view("PK\x03\x04", 4), 22);  // local header: uncompressed size
  declare_at(std::string_view("PK\x01\x02", 4), 24);  // central header: uncompressed size
  return bytes;
}

TEST(NpzMalformed, AMemberInflatingToOtherThanItsDeclaredSizeIsRefused) {
  const std::string smaller = deflated_zip_declaring(200);
  EXPECT_TRUE(throws_error_with([&] { read_bytes(smaller, "liar.npz"); }, {"liar.npz: v.npy"}));
  const std::string larger = deflated_zip_declaring(50000);
  EXPECT_TRUE(throws_error_with([&] { read_bytes(larger, "liar.npz"); }, {"liar.npz: v.npy"}));
}

TEST(NpzMalformed, DeclaredSizesPastTheArchiveLimitAreRefusedBeforeInflating) {
  const std::string npy = npy_text(float_array({300}, 0.0f));
  const std::string zip = make_zip({{"a.npy", npy}, {"b.npy", npy}});
  detail::ZipReader reader = detail::ZipReader::open_memory(as_span(zip), "two.npz", 2000);
  EXPECT_EQ(reader.read(0).size(), npy.size());
  EXPECT_TRUE(throws_error_with(
      [&] { reader.declared_size(1); },
      {"two.npz: b.npy",
       "declares " + std::to_string(npy.size()) + " bytes, past the limit of 2000 bytes",
       std::to_string(npy.size()) + " inflated before it"}));
  EXPECT_EQ(detail::kMaxInflatedBytes, std::uint64_t{1} << 30);
}

}  // namespace
}  // namespace smplsynth::io
