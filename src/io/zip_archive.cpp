#include "zip_archive.hpp"

#include <algorithm>
#include <ctime>
#include <utility>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::io::detail {
namespace {

// Deflate cannot expand data more than ~1032×; allow a little slack for tiny members.
constexpr std::uint64_t kMaxExpansion = 1100;
constexpr std::uint64_t kSmallMemberSlack = 1 << 16;
constexpr std::size_t kEndRecordBytes = 22;
constexpr std::size_t kReadChunk = std::size_t{1} << 20;

std::string zip_error_text(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

std::string archive_error_text(zip_t* archive) {
  return zip_error_strerror(zip_get_error(archive));
}

}  // namespace

ZipReader ZipReader::open_file(const std::filesystem::path& path, std::uint64_t limit) {
  require_regular_file(path);
  int code = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &code);
  if (archive == nullptr)
    fail(path.string(), "cannot read as a zip archive (" + zip_error_text(code) + ")");
  return ZipReader(archive, path.string(), limit);
}

ZipReader ZipReader::open_memory(std::span<const std::byte> bytes, std::string where,
                                 std::uint64_t limit) {
  // libzip reads an empty buffer as an empty archive; a real one has at least its 22-byte
  // end-of-central-directory record.
  if (bytes.size() < kEndRecordBytes) fail(where, "not a zip archive (too short)");
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &error);
  if (source == nullptr) {
    zip_error_fini(&error);
    fail(where, "cannot create a zip source");
  }
  zip_t* archive = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error);
  if (archive == nullptr) {
    const std::string text = zip_error_strerror(&error);
    zip_source_free(source);
    zip_error_fini(&error);
    fail(where, "cannot read as a zip archive (" + text + ")");
  }
  zip_error_fini(&error);
  return ZipReader(archive, std::move(where), limit);
}

ZipReader::ZipReader(ZipReader&& other) noexcept
    : archive_(std::exchange(other.archive_, nullptr)),
      where_(std::move(other.where_)),
      limit_(other.limit_),
      inflated_(other.inflated_) {}

ZipReader::~ZipReader() {
  if (archive_ != nullptr) zip_discard(archive_);
}

std::size_t ZipReader::size() const {
  const zip_int64_t count = zip_get_num_entries(archive_, 0);
  return count < 0 ? 0 : static_cast<std::size_t>(count);
}

std::string ZipReader::name(std::size_t index) const {
  const char* name = zip_get_name(archive_, index, 0);
  if (name == nullptr) fail(where_, "zip member " + std::to_string(index) + " has no name");
  return name;
}

std::uint64_t ZipReader::declared_size(std::size_t index) const {
  const std::string member_where = join_context(where_, name(index));
  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_stat_index(archive_, index, 0, &stat) != 0 || !(stat.valid & ZIP_STAT_SIZE) ||
      !(stat.valid & ZIP_STAT_COMP_SIZE) || !(stat.valid & ZIP_STAT_COMP_METHOD))
    fail(member_where, "cannot stat zip member (" + archive_error_text(archive_) + ")");
  const std::string declares = "zip member declares " + std::to_string(stat.size) + " bytes";
  if (stat.comp_method == ZIP_CM_STORE && stat.size != stat.comp_size)
    fail(member_where, declares + " but stores " + std::to_string(stat.comp_size) + " (corrupt)");
  if (stat.size > stat.comp_size * kMaxExpansion + kSmallMemberSlack)
    fail(member_where, declares + " from " + std::to_string(stat.comp_size) +
                           " compressed (corrupt or a zip bomb)");
  if (stat.size > limit_ - inflated_)
    fail(member_where, declares + ", past the limit of " + std::to_string(limit_) +
                           " bytes on what one archive's members may inflate to (" +
                           std::to_string(inflated_) + " inflated before it)");
  return stat.size;
}

std::vector<std::byte> ZipReader::read(std::size_t index) {
  const std::uint64_t size = declared_size(index);
  const std::string member_where = join_context(where_, name(index));
  zip_file_t* file = zip_fopen_index(archive_, index, 0);
  if (file == nullptr)
    fail(member_where, "cannot open zip member (" + archive_error_text(archive_) + ")");
  // By chunks, so that a header claiming more than the member holds costs no more memory than
  // the member; then one more read must hit the end: a member longer than declared is corrupt.
  std::vector<std::byte> bytes;
  zip_int64_t got = 1;
  while (bytes.size() < size && got > 0) {
    const std::size_t start = bytes.size();
    bytes.resize(start + std::min<std::uint64_t>(kReadChunk, size - start));
    got = zip_fread(file, bytes.data() + start, bytes.size() - start);
    bytes.resize(start + static_cast<std::size_t>(std::max<zip_int64_t>(got, 0)));
  }
  std::byte extra{};
  const zip_int64_t more = got < 0 ? -1 : zip_fread(file, &extra, 1);
  const std::string file_error = zip_error_strerror(zip_file_get_error(file));
  zip_fclose(file);
  if (got < 0 || more < 0) fail(member_where, "cannot read zip member (" + file_error + ")");
  if (bytes.size() != size || more != 0)
    fail(member_where,
         "zip member inflates to " +
             (more != 0 ? "more than" : std::to_string(bytes.size()) + " bytes, not") + " the " +
             std::to_string(size) + " bytes its header declares");
  inflated_ += size;
  return bytes;
}

ZipWriter::ZipWriter(const std::filesystem::path& path) : where_(path.string()) {
  int code = 0;
  archive_ = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (archive_ == nullptr) fail(where_, "cannot create zip archive (" + zip_error_text(code) + ")");
}

ZipWriter::~ZipWriter() {
  if (archive_ != nullptr) zip_discard(archive_);
}

void ZipWriter::add(const std::string& name, std::span<const std::byte> bytes, bool deflate) {
  add_source(name, zip_source_buffer(archive_, bytes.data(), bytes.size(), 0), deflate);
}

void ZipWriter::add_file(const std::string& name, const std::filesystem::path& source,
                         bool deflate) {
  // Length 0: to the end of the file, as it is at commit().
  add_source(name, zip_source_file(archive_, source.c_str(), 0, 0), deflate);
}

void ZipWriter::add_source(const std::string& name, zip_source_t* source, bool deflate) {
  if (source == nullptr)
    fail(where_, "cannot add " + name + " (" + archive_error_text(archive_) + ")");
  const zip_int64_t index = zip_file_add(archive_, name.c_str(), source, ZIP_FL_ENC_UTF_8);
  if (index < 0) {
    zip_source_free(source);
    fail(where_, "cannot add " + name + " (" + archive_error_text(archive_) + ")");
  }
  // 1980-01-01 00:00 local, the zip format's epoch: the bytes then depend only on the contents.
  std::tm epoch{};
  epoch.tm_year = 80;
  epoch.tm_mday = 1;
  epoch.tm_isdst = -1;
  if (zip_set_file_compression(archive_, index, deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0) != 0 ||
      zip_file_set_mtime(archive_, index, std::mktime(&epoch), 0) != 0)
    fail(where_, "cannot set attributes of " + name + " (" + archive_error_text(archive_) + ")");
}

void ZipWriter::commit() {
  if (zip_close(archive_) != 0)
    fail(where_, "cannot write zip archive (" + archive_error_text(archive_) + ")");
  archive_ = nullptr;
}

}  // namespace smplsynth::io::detail
