#include "smplsynth/io/npz.hpp"

#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/npy.hpp"
#include "zip_archive.hpp"

namespace smplsynth::io {
namespace {

constexpr std::string_view kSuffix = ".npy";

NpzArrays read_members(detail::ZipReader zip) {
  NpzArrays arrays;
  for (std::size_t i = 0; i < zip.size(); ++i) {
    const std::string member = zip.name(i);
    const std::string member_where = join_context(zip.where(), member);
    if (member.size() <= kSuffix.size() || !member.ends_with(kSuffix))
      fail(member_where, "expected only .npy members in an .npz archive");
    const std::string key = member.substr(0, member.size() - kSuffix.size());
    if (arrays.contains(key)) fail(member_where, "duplicate member");
    arrays.emplace(key, parse_npy(zip.read(i), member_where));
  }
  return arrays;
}

}  // namespace

NpzArrays read_npz(const std::filesystem::path& path) {
  return read_members(detail::ZipReader::open_file(path));
}

NpzArrays read_npz_bytes(std::span<const std::byte> bytes, std::string_view where) {
  return read_members(detail::ZipReader::open_memory(bytes, std::string(where)));
}

void write_npz(const std::filesystem::path& path, const NpzArrays& arrays,
               NpzCompression compression) {
  std::vector<std::vector<std::byte>> members;  // alive until commit(): libzip reads them then
  members.reserve(arrays.size());
  detail::ZipWriter zip(path);
  for (const auto& [key, array] : arrays) {
    members.push_back(serialize_npy(array));
    zip.add(key + std::string(kSuffix), members.back(), compression == NpzCompression::kDeflate);
  }
  zip.commit();
}

}  // namespace smplsynth::io
