#include "smplsynth/io/npz.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/npy.hpp"
#include "zip_archive.hpp"

namespace smplsynth::io {
namespace {

constexpr std::string_view kSuffix = ".npy";

// The members whose key `wanted` accepts (every member's name is checked all the same).
template <class Wanted>
NpzArrays read_members(detail::ZipReader zip, const Wanted& wanted) {
  NpzArrays arrays;
  for (std::size_t i = 0; i < zip.size(); ++i) {
    const std::string member = zip.name(i);
    const std::string member_where = join_context(zip.where(), member);
    if (member.size() <= kSuffix.size() || !member.ends_with(kSuffix))
      fail(member_where, "expected only .npy members in an .npz archive");
    const std::string key = member.substr(0, member.size() - kSuffix.size());
    if (arrays.contains(key)) fail(member_where, "duplicate member");
    if (wanted(key)) arrays.emplace(key, parse_npy(zip.read(i), member_where));
  }
  return arrays;
}

bool every_member(const std::string&) {
  return true;
}

}  // namespace

NpzArrays read_npz(const std::filesystem::path& path) {
  return naming_memory(path.string(), "reading it", [&] {
    return read_members(detail::ZipReader::open_file(path), every_member);
  });
}

NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view where) {
  return read_members(detail::ZipReader::open_memory(bytes, std::string(where)), every_member);
}

NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view where,
                         std::span<const std::string_view> keys) {
  const auto listed = [keys](const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  return read_members(detail::ZipReader::open_memory(bytes, std::string(where)), listed);
}

struct NpzWriter::Spool {
  std::string key;
  std::filesystem::path file;
  std::ofstream stream;
  std::uint64_t bytes_left = 0;  // of the member's elements still to come
};

NpzWriter::NpzWriter(std::filesystem::path path, NpzCompression compression)
    : path_(std::move(path)), compression_(compression) {}

NpzWriter::~NpzWriter() {
  for (const auto& spool : spools_) {
    spool->stream.close();
    std::error_code ignored;
    std::filesystem::remove(spool->file, ignored);
  }
}

void NpzWriter::add(const std::string& key, const NdArray& array) {
  whole_.emplace_back(key + std::string(kSuffix), serialize_npy(array));
}

std::size_t NpzWriter::spool(const std::string& key, DType dtype, std::vector<std::int64_t> shape) {
  const std::optional<std::uint64_t> bytes = byte_count(dtype, shape);
  SMPLSYNTH_CHECK(bytes.has_value());
  auto spool = std::make_unique<Spool>();
  spool->key = key;
  spool->file = path_.string() + "." + key + std::string(kSuffix) + ".partial";
  spool->bytes_left = *bytes;
  spool->stream.open(spool->file, std::ios::binary | std::ios::trunc);
  const std::vector<std::byte> header = npy_header(dtype, shape);
  spool->stream.write(reinterpret_cast<const char*>(header.data()),
                      static_cast<std::streamsize>(header.size()));
  spools_.push_back(std::move(spool));
  if (!spools_.back()->stream) fail(spools_.back()->file.string(), "cannot write");
  return spools_.size() - 1;
}

void NpzWriter::append(std::size_t index, std::span<const std::byte> elements) {
  Spool& spool = *spools_.at(index);
  SMPLSYNTH_CHECK(elements.size() <= spool.bytes_left);
  spool.stream.write(reinterpret_cast<const char*>(elements.data()),
                     static_cast<std::streamsize>(elements.size()));
  if (!spool.stream)
    fail(spool.file.string(), std::string("cannot write (") + std::strerror(errno) + ")");
  spool.bytes_left -= elements.size();
}

void NpzWriter::commit() {
  const bool deflate = compression_ == NpzCompression::kDeflate;
  detail::ZipWriter zip(path_);  // reads the members at zip.commit()
  for (const auto& [member, bytes] : whole_)
    zip.add(member, bytes, deflate);
  for (const auto& spool : spools_) {
    const std::string member = spool->key + std::string(kSuffix);
    if (spool->bytes_left != 0)
      fail(join_context(path_.string(), member),
           std::to_string(spool->bytes_left) + " bytes of the array were never written");
    spool->stream.close();
    if (!spool->stream)
      fail(spool->file.string(), std::string("cannot write (") + std::strerror(errno) + ")");
    zip.add_file(member, spool->file, deflate);
  }
  zip.commit();
}

void write_npz(const std::filesystem::path& path, const NpzArrays& arrays,
               NpzCompression compression) {
  NpzWriter writer(path, compression);
  for (const auto& [key, array] : arrays)
    writer.add(key, array);
  writer.commit();
}

}  // namespace smplsynth::io
