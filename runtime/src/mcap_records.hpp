#pragma once
// MCAP's record layer, shared by McapWriter and McapReader: opcodes, the magic, and the
// little-endian field encoders (https://mcap.dev/spec: every record is an opcode byte, a uint64
// content length, the content; strings, maps and arrays carry a uint32 byte length).

#include <cstdint>
#include <cstring>
#include <string_view>

#include "byte_buffer.hpp"
#include "mcap_writer.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the MCAP and CDR code copies little-endian integers as they are");

namespace servoflow::mcap {

enum class Op : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
// opcode, length, channel id, sequence, log time, publish time
constexpr std::size_t kMessageHeaderSize = 1 + 8 + 2 + 4 + 8 + 8;
constexpr std::size_t kFooterSize = 1 + 8 + 8 + 8 + 4;

inline void put_u8(ByteBuffer& b, std::uint8_t v) { *b.extend(1) = v; }
inline void put_u16(ByteBuffer& b, std::uint16_t v) { std::memcpy(b.extend(2), &v, 2); }
inline void put_u32(ByteBuffer& b, std::uint32_t v) { std::memcpy(b.extend(4), &v, 4); }
inline void put_u64(ByteBuffer& b, std::uint64_t v) { std::memcpy(b.extend(8), &v, 8); }
void put_string(ByteBuffer& b, std::string_view s);
void put_map(ByteBuffer& b, const McapMap& m);
// Opcode and a length placeholder; end_record patches the length. Returns the record's start.
std::size_t begin_record(ByteBuffer& b, Op op);
void end_record(ByteBuffer& b, std::size_t start);

inline void put_schema(ByteBuffer& b, std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) {
  std::size_t r = begin_record(b, Op::schema);
  put_u16(b, id);
  put_string(b, name);
  put_string(b, encoding);
  put_string(b, data);  // uint32-prefixed bytes
  end_record(b, r);
}

inline void put_channel(ByteBuffer& b, std::uint16_t id, std::uint16_t schema_id, std::string_view topic,
                        std::string_view encoding, const McapMap& metadata) {
  std::size_t r = begin_record(b, Op::channel);
  put_u16(b, id);
  put_u16(b, schema_id);
  put_string(b, topic);
  put_string(b, encoding);
  put_map(b, metadata);
  end_record(b, r);
}

}  // namespace servoflow::mcap
