// A float buffer aligned to 64 bytes (one AVX-512 vector), for the blend and skinning kernels.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace smplsynth {

inline constexpr std::size_t kAlignment = 64;

class AlignedFloats {
 public:
  AlignedFloats() = default;
  explicit AlignedFloats(std::size_t count) { resize(count); }
  AlignedFloats(const AlignedFloats& other) : AlignedFloats(other.size_) {
    if (size_ != 0) std::memcpy(data(), other.data(), size_ * sizeof(float));
  }
  AlignedFloats& operator=(const AlignedFloats&) = delete;
  AlignedFloats(AlignedFloats&&) noexcept = default;
  AlignedFloats& operator=(AlignedFloats&&) noexcept = default;

  // Grows to at least `count` floats (zero-filled when it reallocates); never shrinks, so a
  // workspace reused across calls allocates only when a batch is larger than any before.
  void resize(std::size_t count) {
    if (count <= capacity_) {
      size_ = count;
      return;
    }
    const std::size_t bytes = (count * sizeof(float) + kAlignment - 1) / kAlignment * kAlignment;
    void* memory = std::aligned_alloc(kAlignment, bytes);
    if (memory == nullptr) throw std::bad_alloc();
    std::memset(memory, 0, bytes);
    storage_.reset(static_cast<float*>(memory));
    capacity_ = bytes / sizeof(float);
    size_ = count;
  }
  float* data() { return storage_.get(); }
  const float* data() const { return storage_.get(); }
  std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(float* p) const { std::free(p); }
  };
  std::unique_ptr<float[], Free> storage_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace smplsynth
