#include "smplsynth/render/png.hpp"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <utility>

#include "smplsynth/core/error.hpp"

namespace smplsynth::render {
namespace {

// What libpng reported before it jumped back (a fixed buffer: nothing in the error callback may
// allocate or throw, since it runs inside libpng's C frames).
struct PngErrorText {
  char text[256] = "unknown libpng error";
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngErrorText*>(png_get_error_ptr(png));
  std::snprintf(error->text, sizeof error->text, "%s", message ? message : "unknown error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Owns one libpng write struct and its info struct.
class PngWriteStruct {
 public:
  PngWriteStruct(const std::filesystem::path& path, PngErrorText& error) {
    png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_png_error, on_png_warning);
    if (png_ != nullptr) info_ = png_create_info_struct(png_);
    if (png_ == nullptr || info_ == nullptr) {
      png_destroy_write_struct(&png_, &info_);
      fail(path.string(), "cannot start libpng (out of memory)");
    }
  }
  ~PngWriteStruct() { png_destroy_write_struct(&png_, &info_); }
  PngWriteStruct(const PngWriteStruct&) = delete;
  PngWriteStruct& operator=(const PngWriteStruct&) = delete;

  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

// Owns a stdio stream; close() reports whether everything buffered reached the file.
class OutputFile {
 public:
  OutputFile(const std::filesystem::path& where, int descriptor)
      : file_(::fdopen(descriptor, "wb")) {
    if (file_ == nullptr) {
      const int code = errno;
      ::close(descriptor);
      fail(where.string(), std::string("cannot open for writing (") + std::strerror(code) + ")");
    }
  }
  ~OutputFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::FILE* get() const { return file_; }
  // False on a write or flush error (errno says which).
  bool close() {
    std::FILE* file = file_;
    file_ = nullptr;
    return std::fclose(file) == 0;
  }

 private:
  std::FILE* file_;
};

// A new, exclusively created file beside the target, removed again unless committed by a
// rename onto the target. Its mode is 0666 less the umask, like any other new file.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::filesystem::path& target) : target_(target) {
    std::random_device entropy;
    for (int attempt = 0; attempt < 16; ++attempt) {
      char suffix[32];
      std::snprintf(suffix, sizeof suffix, ".tmp-%08x", unsigned(entropy()));
      path_ = target;
      path_ += suffix;
      descriptor_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (descriptor_ >= 0 || errno != EEXIST) break;
    }
    if (descriptor_ < 0)
      fail(target.string(), std::string("cannot create the file (") + std::strerror(errno) + ")");
  }
  ~TemporaryFile() {
    if (!committed_) {
      std::error_code ignored;
      std::filesystem::remove(path_, ignored);
    }
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  // The descriptor, once: its new owner closes it.
  int take_descriptor() { return std::exchange(descriptor_, -1); }

  void commit() {
    std::error_code status;
    std::filesystem::rename(path_, target_, status);
    if (status) fail(target_.string(), "cannot replace the file (" + status.message() + ")");
    committed_ = true;
  }

 private:
  std::filesystem::path target_;
  std::filesystem::path path_;
  int descriptor_ = -1;
  bool committed_ = false;
};

// The one place libpng's errors land: on_png_error longjmps back to the setjmp below, and this
// function returns false. Between setjmp and the return only libpng runs and no C++ object is
// created, so the jump skips no destructor.
bool encode_rgb(png_structp png, png_infop info, std::FILE* file, int width, int height,
                const std::uint8_t* rgb) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = 3 * std::size_t(width);
  for (int row = 0; row < height; ++row)
    png_write_row(png, rgb + std::size_t(row) * stride);
  png_write_end(png, info);
  return true;
}

}  // namespace

void write_png(const std::filesystem::path& path, int width, int height,
               std::span<const std::uint8_t> rgb) {
  // 1. The arguments: PNG allows sides up to 2^31 − 1; the buffer must be H×W×3.
  if (width <= 0 || height <= 0)
    fail(path.string(), "expected a positive image size, got " + std::to_string(width) + "x" +
                            std::to_string(height));
  const std::size_t expected = 3 * std::size_t(width) * std::size_t(height);
  if (rgb.size() != expected)
    fail(path.string(), "expected " + std::to_string(expected) + " RGB bytes for " +
                            std::to_string(width) + "x" + std::to_string(height) + ", got " +
                            std::to_string(rgb.size()));

  // 2. Encode into a temporary beside the target.
  TemporaryFile temporary(path);
  OutputFile file(path, temporary.take_descriptor());
  PngErrorText error;
  {
    PngWriteStruct writer(path, error);
    if (!encode_rgb(writer.png(), writer.info(), file.get(), width, height, rgb.data()))
      fail(path.string(), std::string("cannot write PNG (") + error.text + ")");
  }
  if (!file.close())
    fail(path.string(), std::string("cannot write the file (") + std::strerror(errno) + ")");

  // 3. Move it into place.
  temporary.commit();
}

}  // namespace smplsynth::render
