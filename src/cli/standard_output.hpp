// The process's standard output as `smplsynth` writes it: a buffer over file descriptor 1 that
// keeps why a write failed, so that run() can report a full disk or /dev/full by its reason.
#pragma once

#include <array>
#include <ostream>
#include <streambuf>
#include <string>

namespace smplsynth::cli {

// A write-only stream buffer over a file descriptor that remembers the errno of the first write
// that failed. std::cout's buffer sets badbit and forgets the reason; by the final flush errno says
// nothing, and output that failed in the middle of a long report would be named by no one. After
// a failure the rest is dropped (the stream stays failed), as nothing more can reach the file.
class DescriptorBuffer final : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd);
  DescriptorBuffer(const DescriptorBuffer&) = delete;
  DescriptorBuffer& operator=(const DescriptorBuffer&) = delete;

  // The errno of the first failed write; 0 while every write has succeeded.
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override;
  int sync() override;

 private:
  // Writes out what the buffer holds and empties it; false once a write has failed.
  bool drain();

  int fd_;
  int error_ = 0;
  std::array<char, 65536> buffer_;
};

// Why writing to `out` failed, for "write error: ...": the reason its DescriptorBuffer kept
// ("No space left on device"), or a plain phrase for a stream of another kind (a test's).
std::string write_failure(const std::ostream& out);

}  // namespace smplsynth::cli
