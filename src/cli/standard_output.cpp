#include "standard_output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace smplsynth::cli {

DescriptorBuffer::DescriptorBuffer(int fd) : fd_(fd) {
  setp(buffer_.data(), buffer_.data() + buffer_.size());
}

DescriptorBuffer::int_type DescriptorBuffer::overflow(int_type c) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

int DescriptorBuffer::sync() {
  return drain() ? 0 : -1;
}

bool DescriptorBuffer::drain() {
  const char* next = pbase();
  while (error_ == 0 && next < pptr()) {
    const ssize_t written = ::write(fd_, next, static_cast<std::size_t>(pptr() - next));
    if (written > 0)
      next += written;
    else if (written < 0 && errno != EINTR)
      error_ = errno;
    else if (written == 0)
      error_ = EIO;  // nothing taken and no reason given: retrying would spin for ever
  }
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return error_ == 0;
}

std::string write_failure(const std::ostream& out) {
  const auto* descriptor = dynamic_cast<const DescriptorBuffer*>(out.rdbuf());
  if (descriptor != nullptr && descriptor->error() != 0) return std::strerror(descriptor->error());
  return "the output stream failed";
}

}  // namespace smplsynth::cli
