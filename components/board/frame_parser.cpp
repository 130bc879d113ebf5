#include "board/frame_parser.hpp"

#include <cstring>

#include "board/crc16.hpp"

namespace servoflow::board {

std::size_t FrameParser::write(const std::uint8_t* data, std::size_t size) noexcept {
  if (tail_ + size > kCapacity && head_ > 0) {  // compact: at most kCapacity bytes move
    std::memmove(buf_, buf_ + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
  }
  const std::size_t n = size < kCapacity - tail_ ? size : kCapacity - tail_;
  if (n > 0) std::memcpy(buf_ + tail_, data, n);
  tail_ += n;
  stats_.bytes_in += n;
  return n;
}

void FrameParser::discard(std::size_t n) noexcept {
  head_ += n;
  stats_.discarded_bytes += n;
  if (head_ == tail_) head_ = tail_ = 0;
}

bool FrameParser::next(FrameView& frame) noexcept {
  while (tail_ > head_) {
    const std::uint8_t* p = buf_ + head_;
    const std::size_t avail = tail_ - head_;
    if (p[0] != kSync0) {  // skip garbage up to the next possible start in one go
      const void* s = std::memchr(p, kSync0, avail);
      discard(s ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(s) - p) : avail);
      continue;
    }
    if (avail < 2) return false;
    if (p[1] != kSync1) {
      discard(1);
      continue;
    }
    if (avail < 4) return false;
    if (static_cast<std::uint8_t>(p[2] ^ p[3]) != 0xFF) {
      ++stats_.header_errors;
      discard(1);
      continue;
    }
    const std::size_t len = p[2];
    if (len > kMaxPayload) {
      ++stats_.oversize;
      discard(1);
      continue;
    }
    const std::size_t total = len + kFrameOverhead;
    if (avail < total) return false;
    const std::uint16_t crc = crc16_ccitt_false(p + 2, 3 + len);
    const std::uint16_t got = static_cast<std::uint16_t>(p[kHeaderSize + len] | (p[kHeaderSize + len + 1] << 8));
    if (crc != got) {
      ++stats_.crc_errors;
      discard(1);
      continue;
    }
    frame.type = p[4];
    frame.payload = p + kHeaderSize;
    frame.size = len;
    head_ += total;  // the view stays valid: bytes move only in write()
    ++stats_.frames;
    stats_.frame_bytes += total;
    return true;
  }
  head_ = tail_ = 0;
  return false;
}

void FrameParser::reset() noexcept { discard(tail_ - head_); }

}  // namespace servoflow::board
