#pragma once

#include <cstddef>
#include <cstdint>

namespace servoflow::board {

// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no input or output reflection, no
// final XOR. Check value: crc16_ccitt_false("123456789") = 0x29B1. Table-driven, no allocation.
// Pass the previous result as `crc` to continue over several buffers.
constexpr std::uint16_t kCrc16Init = 0xFFFF;
std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t size,
                                std::uint16_t crc = kCrc16Init) noexcept;

}  // namespace servoflow::board
