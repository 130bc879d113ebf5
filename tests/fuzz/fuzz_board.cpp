// libFuzzer target for the board protocol: the incremental parser against a slow reference
// scanner (differential), chunking independence, canonical re-encoding of every decoded message,
// and the reference firmware fed the same bytes (it never drives an out-of-range duty, never
// drives anything while tripped, and never emits a frame a host could not decode).
//
// Input: a script. Byte 0 picks the chunk size; then ops: 0 = garbage (n raw bytes), 1 = a valid
// frame built from the next bytes (type, length, payload, correct CRC), 2 = the same with one
// byte damaged, 3 = advance the firmware's clock. Raw mode (byte 0 odd and >= 0x80): the rest is
// fed as it is.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "board/board_firmware.hpp"
#include "board/crc16.hpp"
#include "board/frame_parser.hpp"
#include "board/protocol.hpp"

using namespace servoflow::board;
using Bytes = std::vector<std::uint8_t>;

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

struct Cursor {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
};

// The obviously-correct scanner the parser must agree with: at each offset, a frame starts there
// iff sync, header check, size bound, completeness and CRC all hold; then skip it, else move on
// by one. An incomplete candidate at the end stops the scan (the parser holds those bytes).
std::vector<Bytes> reference_scan(const Bytes& s) {
  std::vector<Bytes> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] != kSync0) { ++i; continue; }
    if (i + 1 >= s.size()) break;
    if (s[i + 1] != kSync1) { ++i; continue; }
    if (i + 3 >= s.size()) break;
    if (static_cast<std::uint8_t>(s[i + 2] ^ s[i + 3]) != 0xFF || s[i + 2] > kMaxPayload) { ++i; continue; }
    const std::size_t total = s[i + 2] + kFrameOverhead;
    if (i + total > s.size()) break;
    const std::uint16_t crc = crc16_ccitt_false(&s[i + 2], 3 + s[i + 2]);
    if ((s[i + total - 2] | (s[i + total - 1] << 8)) != crc) { ++i; continue; }
    out.emplace_back(s.begin() + static_cast<long>(i), s.begin() + static_cast<long>(i + total));
    i += total;
  }
  return out;
}

template <class Msg> void canonical(const FrameView& f) {
  Msg a{};
  if (decode(f, a) != DecodeStatus::ok) return;
  std::uint8_t b1[kMaxFrameSize], b2[kMaxFrameSize];
  const std::size_t n1 = encode(a, b1, sizeof b1);
  check(n1 > 0);
  FrameView g{b1[4], b1 + kHeaderSize, n1 - kFrameOverhead};
  Msg b{};
  check(decode(g, b) == DecodeStatus::ok);
  const std::size_t n2 = encode(b, b2, sizeof b2);
  check(n1 == n2 && std::memcmp(b1, b2, n1) == 0);
  check(n1 == f.size + kFrameOverhead);
}

void decode_all(const FrameView& f) {
  canonical<ConfigMsg>(f);
  canonical<ConfigAckMsg>(f);
  canonical<CommandMsg>(f);
  canonical<FeedbackMsg>(f);
  canonical<PingMsg>(f);
  canonical<HeartbeatMsg>(f);
  canonical<ErrorMsg>(f);
}

void append_frame(Cursor& in, Bytes& s, bool damage) {
  std::uint8_t type = in.u8();
  const std::uint8_t sel = in.u8();
  if (sel & 1) type = static_cast<std::uint8_t>(0x01 + (sel >> 1) % 3);  // often a host-to-board type
  const std::size_t len = in.u8() % (kMaxPayload + 1);
  std::uint8_t f[kMaxFrameSize];
  f[0] = kSync0;
  f[1] = kSync1;
  f[2] = static_cast<std::uint8_t>(len);
  f[3] = static_cast<std::uint8_t>(~len);
  f[4] = type;
  for (std::size_t i = 0; i < len; ++i) f[kHeaderSize + i] = in.u8();
  const std::uint16_t crc = crc16_ccitt_false(f + 2, 3 + len);
  f[kHeaderSize + len] = static_cast<std::uint8_t>(crc);
  f[kHeaderSize + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  const std::size_t total = len + kFrameOverhead;
  if (damage) f[in.u8() % total] ^= static_cast<std::uint8_t>(in.u8() | 1);
  s.insert(s.end(), f, f + total);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Cursor in{data, size};
  const std::uint8_t head = in.u8();
  const std::size_t chunk = 1 + head % 61;
  Bytes stream;
  std::vector<std::pair<std::size_t, std::uint64_t>> clock;  // stream offset -> firmware time step
  if ((head & 0x81) == 0x81) {
    stream.assign(in.p, in.p + in.n);
  } else {
    while (!in.empty() && stream.size() < 8192) {
      switch (in.u8() % 4) {
        case 0: {
          const std::size_t n = in.u8() % 64;
          for (std::size_t i = 0; i < n && !in.empty(); ++i) stream.push_back(in.u8());
          break;
        }
        case 1: append_frame(in, stream, false); break;
        case 2: append_frame(in, stream, true); break;
        case 3: clock.emplace_back(stream.size(), 1000u * in.u8()); break;
      }
    }
  }

  // Differential: the parser, fed in chunks, finds exactly the reference's frames.
  const std::vector<Bytes> expected = reference_scan(stream);
  FrameParser p;
  std::vector<Bytes> got;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    const std::size_t n = stream.size() - i < chunk ? stream.size() - i : chunk;
    p.feed(stream.data() + i, n, [&](const FrameView& f) {
      check(f.size <= kMaxPayload);
      got.emplace_back(f.payload - kHeaderSize, f.payload + f.size + kCrcSize);
      decode_all(f);
    });
  }
  check(got == expected);
  const ParserStats& st = p.stats();
  check(st.bytes_in == stream.size());
  check(st.bytes_in == st.frame_bytes + st.discarded_bytes + p.buffered());
  check(p.buffered() < kMaxFrameSize);

  // The firmware on the same bytes, with the script's clock.
  BoardCapabilities caps;
  caps.channels = 4;
  caps.load_cells = 2;
  BoardFirmware fw(caps);
  FrameParser out;
  std::uint64_t t = 0;
  std::size_t at = 0, next_clock = 0;
  SensorSample sample;
  while (at < stream.size() || next_clock < clock.size()) {
    std::size_t until = stream.size();
    if (next_clock < clock.size()) until = clock[next_clock].first;
    if (until > at) {
      fw.receive(stream.data() + at, until - at, t);
      at = until;
    }
    if (next_clock < clock.size() && clock[next_clock].first <= at) t += clock[next_clock++].second;
    fw.update(t);
    if (fw.feedback_due(t)) fw.send_feedback(sample, t);
    for (int i = 0; i < kMaxBoardChannels; ++i) {
      const int d = fw.outputs()[static_cast<std::size_t>(i)];
      check(d >= -kDutyFullScale && d <= kDutyFullScale);
      if (fw.status() & (status::kWatchdogTripped | status::kOverload) || !fw.configured()) check(d == 0);
    }
    std::uint8_t frame[kMaxFrameSize];
    std::size_t n;
    while (fw.pop_frame(frame, sizeof frame, n)) {
      std::size_t frames = 0;
      out.feed(frame, n, [&](const FrameView& f) {
        ++frames;
        bool ok = false;
        switch (static_cast<MsgType>(f.type)) {
          case MsgType::config_ack: { ConfigAckMsg m; ok = decode(f, m) == DecodeStatus::ok; break; }
          case MsgType::feedback: { FeedbackMsg m; ok = decode(f, m) == DecodeStatus::ok; break; }
          case MsgType::heartbeat: { HeartbeatMsg m; ok = decode(f, m) == DecodeStatus::ok; break; }
          case MsgType::error: { ErrorMsg m; ok = decode(f, m) == DecodeStatus::ok; break; }
          default: break;
        }
        check(ok);
      });
      check(frames == 1);
    }
  }
  return 0;
}
