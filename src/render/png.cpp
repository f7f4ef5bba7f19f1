#include "smplsynth/render/png.hpp"

#include <png.h>

#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/file.hpp"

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

// libpng's output callback: appends to the std::vector<std::byte> it was given. Growing the
// vector may throw, which must not unwind through libpng's C frames: it becomes a libpng error.
void append_bytes(png_structp png, png_bytep data, png_size_t size) {
  auto* bytes = static_cast<std::vector<std::byte>*>(png_get_io_ptr(png));
  try {
    const auto* first = reinterpret_cast<const std::byte*>(data);
    bytes->insert(bytes->end(), first, first + size);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}

// The one place libpng's errors land: on_png_error longjmps back to the setjmp below, and this
// function returns false. Between setjmp and the return only libpng runs and no C++ object is
// created, so the jump skips no destructor.
bool encode_rgb(png_structp png, png_infop info, std::vector<std::byte>& bytes, int width,
                int height, const std::uint8_t* rgb) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &bytes, append_bytes, nullptr);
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

  // 2. Encode in memory (an image is a few MB at most), then 3. write it as every file is
  // written: atomically and synced (io/file.hpp).
  std::vector<std::byte> bytes;
  PngErrorText error;
  {
    PngWriteStruct writer(path, error);
    if (!encode_rgb(writer.png(), writer.info(), bytes, width, height, rgb.data()))
      fail(path.string(), std::string("cannot write PNG (") + error.text + ")");
  }
  io::write_file_atomically(path, bytes);
}

}  // namespace smplsynth::render
