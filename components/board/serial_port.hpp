#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace servoflow::board {

// Result of a non-blocking read or write: `size` bytes moved (0 = nothing to do right now);
// `hangup` = the other end is gone (USB unplugged, the pty's master closed); `error` = errno of
// any other failure (0 = none).
struct IoResult {
  std::size_t size = 0;
  bool hangup = false;
  int error = 0;
  bool ok() const { return !hangup && error == 0; }
};

// A serial line opened by device path and baud rate, in raw mode (8N1, no flow control, no echo,
// no line editing, no CR/LF translation), non-blocking: read() and write() return at once, so a
// control step that uses them never waits on the line. POSIX termios; works on /dev/ttyUSB*,
// /dev/ttyACM* (USB CDC ignores the baud rate) and pseudo-terminals.
//
// open() throws std::runtime_error naming the device and the reason (no such device, permission,
// unsupported baud rate with the valid list, already in use by another servoflow process: an
// advisory flock is taken so two runs cannot drive one board). Input and output queues are
// flushed on open, so bytes a board sent before we were listening are not taken as current.
// read/write/wait never throw or allocate.
class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  void open(const std::string& device, int baud);
  void close() noexcept;
  bool is_open() const noexcept { return fd_ >= 0; }

  IoResult read(std::uint8_t* data, std::size_t capacity) noexcept;
  IoResult write(const std::uint8_t* data, std::size_t size) noexcept;
  // Waits up to timeout_ms for input (or a hangup); false on timeout. For set-up code and tools,
  // never for a control step.
  bool wait_readable(int timeout_ms) noexcept;

  int fd() const noexcept { return fd_; }
  const std::string& device() const noexcept { return device_; }
  int baud() const noexcept { return baud_; }

  static bool baud_supported(int baud) noexcept;
  static std::vector<int> supported_bauds();
  // Raw 8N1 mode on any tty descriptor (used by the emulator on its pty); false with errno set.
  static bool make_raw(int fd, int baud) noexcept;

 private:
  int fd_ = -1;
  std::string device_;
  int baud_ = 0;
};

}  // namespace servoflow::board
