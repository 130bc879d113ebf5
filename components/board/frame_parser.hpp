#pragma once

#include <cstddef>
#include <cstdint>

#include "board/protocol.hpp"

namespace servoflow::board {

// What a parser has seen. Every byte written is, eventually, in exactly one of: a delivered frame
// (frame_bytes), the discarded count, or still buffered:
//   bytes_in == frame_bytes + discarded_bytes + buffered()
struct ParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t frames = 0;           // CRC-checked frames delivered
  std::uint64_t frame_bytes = 0;
  std::uint64_t discarded_bytes = 0;  // garbage, and the first byte of every rejected candidate
  std::uint64_t crc_errors = 0;       // a complete candidate frame whose CRC did not match
  std::uint64_t header_errors = 0;    // LEN and ~LEN disagree
  std::uint64_t oversize = 0;         // LEN > kMaxPayload (with a consistent ~LEN)
};

// Incremental frame parser for A5 5A LEN ~LEN TYPE PAYLOAD CRC16 frames, fed byte chunks of any
// size and split. It never allocates: a fixed buffer of two maximum frames.
//
// Resynchronisation: a candidate starts at A5 5A. A LEN whose complement does not match, a LEN
// above kMaxPayload, or a bad CRC rejects the candidate: one byte (its A5) is discarded and the
// search restarts on the very next byte, inside the bytes already buffered, so a good frame that
// followed a torn or corrupted one is still found. The LEN check rejects a corrupted length at
// the 4th byte, so a bad length never holds back the frames behind it.
//
// Usage:   while (n > 0) { k = p.write(data, n); data += k; n -= k;
//                          while (p.next(frame)) handle(frame); }
// or feed(data, n, handler). A FrameView points into the buffer and is valid until the next
// write(), next() or reset().
class FrameParser {
 public:
  static constexpr std::size_t kCapacity = 2 * kMaxFrameSize;

  // Copies as many bytes as fit (at least kMaxFrameSize once next() has returned false); returns
  // the count taken.
  std::size_t write(const std::uint8_t* data, std::size_t size) noexcept;
  // The next complete, CRC-valid frame among the buffered bytes, if any.
  bool next(FrameView& frame) noexcept;

  template <class Handler>  // handler(const FrameView&)
  void feed(const std::uint8_t* data, std::size_t size, Handler&& handler) {
    FrameView f;
    while (size > 0) {
      const std::size_t k = write(data, size);
      data += k;
      size -= k;
      while (next(f)) handler(f);
    }
  }

  void reset() noexcept;  // drops buffered bytes (counted as discarded)
  std::size_t buffered() const noexcept { return tail_ - head_; }
  const ParserStats& stats() const noexcept { return stats_; }

 private:
  void discard(std::size_t n) noexcept;

  std::uint8_t buf_[kCapacity];
  std::size_t head_ = 0, tail_ = 0;
  ParserStats stats_;
};

}  // namespace servoflow::board
