// CRC, message layouts and the incremental frame parser.

#include <gtest/gtest.h>

#include <board/crc16.hpp>
#include <board/frame_parser.hpp>
#include <board/protocol.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>


namespace {

using namespace servoflow::board;
using Bytes = std::vector<std::uint8_t>;

// A second, bit-by-bit CRC-16/CCITT-FALSE (the textbook shift register), against the table.
std::uint16_t crc_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint16_t crc = 0xFFFF;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= static_cast<std::uint16_t>(p[i] << 8);
    for (int b = 0; b < 8; ++b) crc = static_cast<std::uint16_t>(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

template <class Msg> Bytes frame_of(const Msg& m) {
  Bytes b(kMaxFrameSize);
  b.resize(encode(m, b.data(), b.size()));
  return b;
}

std::vector<Bytes> parse_all(FrameParser& p, const Bytes& stream, std::size_t chunk) {
  std::vector<Bytes> out;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - i);
    p.feed(stream.data() + i, n, [&](const FrameView& f) {
      Bytes b;
      b.push_back(f.type);
      b.insert(b.end(), f.payload, f.payload + f.size);
      out.push_back(b);
    });
  }
  return out;
}

template <class Msg> Msg round_trip(const Msg& m) {
  Bytes b = frame_of(m);
  EXPECT_GT(b.size(), 0u);
  FrameParser p;
  Msg out{};
  int frames = 0;
  p.feed(b.data(), b.size(), [&](const FrameView& f) {
    ++frames;
    EXPECT_EQ(decode(f, out), DecodeStatus::ok);
  });
  EXPECT_EQ(frames, 1);
  return out;
}

void expect_invariant(const FrameParser& p) {
  const ParserStats& s = p.stats();
  EXPECT_EQ(s.bytes_in, s.frame_bytes + s.discarded_bytes + p.buffered());
}

TEST(Crc16, CheckValueOfTheCatalogue) {
  const char* text = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(text);
  EXPECT_EQ(crc16_ccitt_false(p, 9), 0x29B1);
  EXPECT_EQ(crc16_ccitt_false(p, 0), 0xFFFF);
  EXPECT_EQ(crc16_ccitt_false(p + 4, 5, crc16_ccitt_false(p, 4)), 0x29B1);  // continues across buffers
}

TEST(Crc16, TableMatchesShiftRegister) {
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    Bytes b(static_cast<std::size_t>(rng() % 300));
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(crc16_ccitt_false(b.data(), b.size()), crc_bitwise(b.data(), b.size()));
  }
}

// The documented example frame (docs/board-protocol.md): COMMAND seq 7, duties +0.25 and -1.
TEST(Protocol, CommandFrameBytesAsDocumented) {
  CommandMsg c;
  c.seq = 7;
  c.channels = 2;
  c.duty[0] = duty_to_wire(0.25);
  c.duty[1] = duty_to_wire(-1.0);
  Bytes b = frame_of(c);
  const Bytes head = {0xA5, 0x5A, 0x09, 0xF6, 0x02, 0x07, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x09, 0xF0, 0xD8};
  ASSERT_EQ(b.size(), head.size() + 2);
  EXPECT_TRUE(std::equal(head.begin(), head.end(), b.begin()));
  const std::uint16_t crc = crc_bitwise(b.data() + 2, b.size() - 4);
  EXPECT_EQ(b[b.size() - 2], crc & 0xFF);
  EXPECT_EQ(b[b.size() - 1], crc >> 8);
  EXPECT_EQ(crc, 0xCA3A) << std::hex << crc;  // the value printed in the spec
}

TEST(Protocol, DutyConversionRoundsAndSaturates) {
  EXPECT_EQ(duty_to_wire(0.15), 1500);
  EXPECT_EQ(duty_to_wire(-0.00004), 0);
  EXPECT_EQ(duty_to_wire(0.00005), 1);
  EXPECT_EQ(duty_to_wire(1.7), 10000);
  EXPECT_EQ(duty_to_wire(-3), -10000);
  EXPECT_EQ(duty_to_wire(std::nan("")), 0);
  EXPECT_DOUBLE_EQ(duty_from_wire(-2500), -0.25);
}

TEST(Protocol, RoundTripOfEveryMessageType) {
  ConfigMsg cfg;
  cfg.channels = 6;
  cfg.load_cells = 3;
  cfg.feedback_hz = 500;
  cfg.watchdog_ms = 75;
  cfg.overload = 120.5f;
  cfg.config_id = 0xDEADBEEF;
  for (int i = 0; i < 3; ++i) {
    cfg.load_cell_offset[i] = -1000 * (i + 1);
    cfg.load_cell_scale[i] = 0.001f * (i + 1);
  }
  ConfigMsg c2 = round_trip(cfg);
  EXPECT_EQ(c2.channels, 6);
  EXPECT_EQ(c2.load_cells, 3);
  EXPECT_EQ(c2.feedback_hz, 500);
  EXPECT_EQ(c2.watchdog_ms, 75);
  EXPECT_EQ(c2.overload, 120.5f);
  EXPECT_EQ(c2.config_id, 0xDEADBEEFu);
  EXPECT_EQ(c2.load_cell_offset[2], -3000);
  EXPECT_EQ(c2.load_cell_scale[1], 0.002f);
  EXPECT_EQ(c2.load_cell_scale[3], 0.0f);  // only the declared cells travel

  ConfigAckMsg ack{1, 16, 4, 42, 1000, 50, 0x00010203, {}};
  ack.counts_per_rev[0] = 2400;  // not in a version-1 ACK
  ConfigAckMsg a2 = round_trip(ack);
  EXPECT_EQ(a2.board_channels, 16);
  EXPECT_EQ(a2.board_load_cells, 4);
  EXPECT_EQ(a2.config_id, 42u);
  EXPECT_EQ(a2.firmware_id, 0x00010203u);
  EXPECT_EQ(a2.counts_per_rev[0], 0u);
  std::uint8_t frame[kMaxFrameSize];
  EXPECT_EQ(encode(ack, frame, sizeof frame), 16u + kFrameOverhead);
  ack.version = 2;  // version 2: 4 bytes of counts per revolution per board channel
  ack.counts_per_rev[15] = 4096;
  EXPECT_EQ(encode(ack, frame, sizeof frame), 16u + 64u + kFrameOverhead);
  a2 = round_trip(ack);
  EXPECT_EQ(a2.version, 2);
  EXPECT_EQ(a2.counts_per_rev[0], 2400u);
  EXPECT_EQ(a2.counts_per_rev[15], 4096u);
  ack.version = 3;  // newer than this host: a board never answers so
  const std::size_t n3 = encode(ack, frame, sizeof frame);
  ASSERT_GT(n3, 0u);
  ConfigAckMsg a3;
  EXPECT_EQ(decode(FrameView{frame[4], frame + kHeaderSize, n3 - kFrameOverhead}, a3), DecodeStatus::bad_field);

  CommandMsg cmd;
  cmd.seq = 0xFFFFFFFE;
  cmd.channels = 16;
  for (int i = 0; i < 16; ++i) cmd.duty[i] = static_cast<std::int16_t>(-10000 + 1250 * i);
  CommandMsg m2 = round_trip(cmd);
  EXPECT_EQ(m2.seq, cmd.seq);
  EXPECT_EQ(m2.duty, cmd.duty);

  FeedbackMsg fb;
  fb.time_us = 0x0123456789ABCDEFull;
  fb.last_command_seq = 99;
  fb.status = status::kConfigured | status::kWatchdogTripped;
  fb.channels = 16;
  fb.load_cells = 16;
  fb.counter = 65535;
  for (int i = 0; i < 16; ++i) {
    fb.encoder[i] = (i % 2 ? -1 : 1) * (2147483647 - i);
    fb.applied[i] = static_cast<std::int16_t>(625 * i - 5000);
    fb.load_cell[i] = -8388608 + i;
  }
  FeedbackMsg f2 = round_trip(fb);
  EXPECT_EQ(f2.time_us, fb.time_us);
  EXPECT_EQ(f2.status, fb.status);
  EXPECT_EQ(f2.counter, 65535);
  EXPECT_EQ(f2.encoder, fb.encoder);
  EXPECT_EQ(f2.applied, fb.applied);
  EXPECT_EQ(f2.load_cell, fb.load_cell);
  EXPECT_EQ(frame_of(fb).size(), feedback_payload_size(16, 16) + kFrameOverhead);

  PingMsg ping{0xCAFEF00D};
  EXPECT_EQ(round_trip(ping).token, 0xCAFEF00Du);

  HeartbeatMsg hb;
  hb.token = 5;
  hb.time_us = 123456789;
  hb.status = status::kOverload;
  hb.rx_frames = 1;
  hb.rx_crc_errors = 2;
  hb.rx_header_errors = 3;
  hb.rx_discarded_bytes = 4;
  hb.watchdog_trips = 5;
  hb.commands_rejected = 6;
  HeartbeatMsg h2 = round_trip(hb);
  EXPECT_EQ(h2.time_us, 123456789u);
  EXPECT_EQ(h2.rx_crc_errors, 2u);
  EXPECT_EQ(h2.commands_rejected, 6u);

  ErrorMsg e = make_error(ErrorCode::duty_out_of_range, 0x02, 77, "channel %d: %d", 3, 12000);
  ErrorMsg e2 = round_trip(e);
  EXPECT_EQ(e2.code, static_cast<std::uint8_t>(ErrorCode::duty_out_of_range));
  EXPECT_EQ(e2.detail, 77u);
  EXPECT_STREQ(e2.text.data(), "channel 3: 12000");
}

TEST(Protocol, DecodeChecksTypeLengthAndFields) {
  CommandMsg cmd;
  cmd.channels = 2;
  Bytes b = frame_of(cmd);
  FrameView f{b[4], b.data() + kHeaderSize, b[2]};
  FeedbackMsg fb;
  EXPECT_EQ(decode(f, fb), DecodeStatus::wrong_type);
  f.size -= 1;  // one duty byte short of what `channels` says
  CommandMsg c2;
  EXPECT_EQ(decode(f, c2), DecodeStatus::bad_length);

  FeedbackMsg bad;
  bad.channels = 1;
  bad.applied[0] = 10001;  // outside the duty range: a board must never report it
  Bytes fbytes = frame_of(bad);
  FrameView ff{fbytes[4], fbytes.data() + kHeaderSize, fbytes[2]};
  EXPECT_EQ(decode(ff, fb), DecodeStatus::bad_field);

  ErrorMsg e;
  e.text_size = kMaxErrorText + 1;
  Bytes out(kMaxFrameSize);
  EXPECT_EQ(encode(e, out.data(), out.size()), 0u);
  CommandMsg too_many;
  too_many.channels = kMaxBoardChannels + 1;
  EXPECT_EQ(encode(too_many, out.data(), out.size()), 0u);
  EXPECT_EQ(encode(cmd, out.data(), 10), 0u);  // does not fit
}

TEST(Protocol, LineBudget) {
  // One motor's FEEDBACK (31 bytes) at 1 kHz is 310 kbit/s: 31 % of 1 Mbaud, too much for 115200.
  const std::size_t one = feedback_payload_size(1, 0) + kFrameOverhead;
  EXPECT_EQ(one, 31u);
  EXPECT_NEAR(line_load(1000, one, 1000000), 0.31, 1e-12);
  EXPECT_GT(line_load(1000, one, 115200), 1.0);
  EXPECT_NEAR(wire_time_us(one, 1000000), 310.0, 1e-9);
}

TEST(FrameParser, ResynchronisesAfterRandomBytes) {
  std::mt19937 rng(1234);
  Bytes stream;
  std::vector<std::uint32_t> sent;
  for (int k = 0; k < 300; ++k) {
    const int garbage = static_cast<int>(rng() % 40);
    for (int i = 0; i < garbage; ++i) {
      std::uint8_t g = static_cast<std::uint8_t>(rng());
      if (rng() % 8 == 0) g = kSync0;  // plenty of false starts
      stream.push_back(g);
    }
    CommandMsg c;
    c.seq = static_cast<std::uint32_t>(k);
    c.channels = static_cast<std::uint8_t>(1 + rng() % 16);
    for (int i = 0; i < c.channels; ++i) c.duty[i] = static_cast<std::int16_t>(static_cast<int>(rng() % 20001) - 10000);
    Bytes f = frame_of(c);
    stream.insert(stream.end(), f.begin(), f.end());
    sent.push_back(c.seq);
  }
  FrameParser p;
  std::vector<std::uint32_t> got;
  p.feed(stream.data(), stream.size(), [&](const FrameView& f) {
    CommandMsg c;
    if (f.type == static_cast<std::uint8_t>(MsgType::command) && decode(f, c) == DecodeStatus::ok) got.push_back(c.seq);
  });
  EXPECT_EQ(got, sent);  // every frame found, in order, none invented
  EXPECT_EQ(p.stats().frames, sent.size());
  EXPECT_GT(p.stats().discarded_bytes, 3000u);
  expect_invariant(p);
}

TEST(FrameParser, TornFramesAcrossEveryChunkSize) {
  Bytes stream;
  for (int k = 0; k < 5; ++k) {
    FeedbackMsg m;
    m.channels = static_cast<std::uint8_t>(k + 1);
    m.load_cells = static_cast<std::uint8_t>(k);
    m.counter = static_cast<std::uint16_t>(k);
    Bytes f = frame_of(m);
    stream.insert(stream.end(), f.begin(), f.end());
    PingMsg p{static_cast<std::uint32_t>(k)};
    Bytes g = frame_of(p);
    stream.insert(stream.end(), g.begin(), g.end());
  }
  FrameParser reference;
  const auto expected = parse_all(reference, stream, stream.size());
  ASSERT_EQ(expected.size(), 10u);
  for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
    FrameParser p;
    EXPECT_EQ(parse_all(p, stream, chunk), expected) << "chunk " << chunk;
    EXPECT_EQ(p.stats().discarded_bytes, 0u);
    expect_invariant(p);
  }
}

TEST(FrameParser, OversizeLengthRejectedAtOnce) {
  // LEN = 245 > 240 with a consistent complement: rejected at the 4th byte, and the frame right
  // behind it is delivered without waiting for 245 more bytes.
  Bytes stream = {kSync0, kSync1, 245, static_cast<std::uint8_t>(~245u), 0x02};
  Bytes ping = frame_of(PingMsg{9});
  stream.insert(stream.end(), ping.begin(), ping.end());
  FrameParser p;
  auto frames = parse_all(p, stream, stream.size());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0][0], static_cast<std::uint8_t>(MsgType::ping));
  EXPECT_EQ(p.stats().oversize, 1u);
  EXPECT_EQ(p.stats().discarded_bytes, 5u);
  EXPECT_EQ(p.buffered(), 0u);
}

TEST(FrameParser, CorruptedLengthDoesNotSwallowTheNextFrame) {
  Bytes a = frame_of(PingMsg{1});
  a[2] = 200;  // LEN corrupted; ~LEN no longer matches
  Bytes b = frame_of(PingMsg{2});
  FrameParser p;
  std::vector<std::uint32_t> got;
  auto handler = [&](const FrameView& f) {
    PingMsg m;
    if (decode(f, m) == DecodeStatus::ok) got.push_back(m.token);
  };
  p.feed(a.data(), a.size(), handler);
  p.feed(b.data(), b.size(), handler);
  EXPECT_EQ(got, std::vector<std::uint32_t>{2});
  EXPECT_EQ(p.stats().header_errors, 1u);
  EXPECT_EQ(p.buffered(), 0u);  // nothing held back
  expect_invariant(p);
}

TEST(FrameParser, CrcErrorThenRescanFindsFrameInsideTheBadOne) {
  // A frame whose CRC is wrong, carrying a complete valid frame in its payload: after rejecting the
  // outer candidate the parser rescans the buffered bytes and finds the inner one.
  Bytes inner = frame_of(PingMsg{77});
  ErrorMsg e;
  e.text_size = static_cast<std::uint8_t>(inner.size());
  std::memcpy(e.text.data(), inner.data(), inner.size());
  Bytes outer = frame_of(e);
  outer[outer.size() - 1] ^= 0x01;
  FrameParser p;
  auto frames = parse_all(p, outer, 3);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0][0], static_cast<std::uint8_t>(MsgType::ping));
  EXPECT_EQ(p.stats().crc_errors, 1u);
  expect_invariant(p);
}

TEST(FrameParser, EverySingleByteCorruptionIsCaught) {
  const Bytes good = frame_of(FeedbackMsg{});
  for (std::size_t pos = 0; pos < good.size(); ++pos) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = good;
      bad[pos] ^= static_cast<std::uint8_t>(1u << bit);
      FrameParser p;
      EXPECT_TRUE(parse_all(p, bad, bad.size()).empty()) << pos << ":" << bit;
      expect_invariant(p);
    }
  }
}

}  // namespace
