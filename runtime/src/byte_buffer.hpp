#pragma once
// A growable byte buffer for encoders on the recording path. The used size is kept apart from the
// allocation, so appending never zero-fills and, once the buffer has grown to its working size,
// never allocates: clear() keeps the memory.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

namespace servoflow {

class ByteBuffer {
 public:
  // Pointer to n new bytes at the end (uninitialised). Invalidates earlier pointers when it grows.
  std::uint8_t* extend(std::size_t n) {
    if (size_ + n > capacity_) grow(size_ + n);
    std::uint8_t* p = data_.get() + size_;
    size_ += n;
    return p;
  }
  void append(const void* p, std::size_t n) {
    if (n > 0) std::memcpy(extend(n), p, n);
  }
  void reserve(std::size_t n) {
    if (n > capacity_) grow(n);
  }
  void resize(std::size_t n) {  // shrink, or grow with uninitialised bytes
    if (n > capacity_) grow(n);
    size_ = n;
  }
  void clear() { size_ = 0; }
  std::uint8_t* data() { return data_.get(); }
  const std::uint8_t* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }

 private:
  void grow(std::size_t need) {
    std::size_t cap = capacity_ < 256 ? 256 : capacity_;
    while (cap < need) cap *= 2;
    std::unique_ptr<std::uint8_t[]> d(new std::uint8_t[cap]);
    if (size_ > 0) std::memcpy(d.get(), data_.get(), size_);
    data_ = std::move(d);
    capacity_ = cap;
  }
  std::unique_ptr<std::uint8_t[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace servoflow
