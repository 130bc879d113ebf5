#include "board/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace servoflow::board {
namespace {

struct BaudEntry {
  int baud;
  speed_t code;
};
constexpr BaudEntry kBauds[] = {
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
    {3500000, B3500000}, {4000000, B4000000},
};

bool speed_code(int baud, speed_t& code) {
  for (const auto& b : kBauds)
    if (b.baud == baud) {
      code = b.code;
      return true;
    }
  return false;
}

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), device_(std::move(o.device_)), baud_(o.baud_) {}

SerialPort& SerialPort::operator=(SerialPort&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    device_ = std::move(o.device_);
    baud_ = o.baud_;
  }
  return *this;
}

bool SerialPort::baud_supported(int baud) noexcept {
  speed_t c;
  return speed_code(baud, c);
}

std::vector<int> SerialPort::supported_bauds() {
  std::vector<int> v;
  for (const auto& b : kBauds) v.push_back(b.baud);
  return v;
}

bool SerialPort::make_raw(int fd, int baud) noexcept {
  speed_t code;
  if (!speed_code(baud, code)) {
    errno = EINVAL;
    return false;
  }
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // VMIN 1 with O_NONBLOCK: an empty line reads EAGAIN and a hung-up one reads 0 (end of file).
  // With VMIN 0 Linux returns 0 for "no data" too, and a hang-up could not be told apart.
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, code);
  cfsetospeed(&t, code);
  return tcsetattr(fd, TCSANOW, &t) == 0;
}

void SerialPort::open(const std::string& device, int baud) {
  close();
  if (!baud_supported(baud)) {
    std::string valid;
    for (int b : supported_bauds()) valid += (valid.empty() ? "" : ", ") + std::to_string(b);
    throw std::runtime_error("serial port " + device + ": baud rate " + std::to_string(baud) +
                             " is not supported; valid: " + valid);
  }
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    throw std::runtime_error("serial port " + device + ": cannot open: " + errno_text(e) +
                             (e == ENOENT ? " (is the board plugged in / the emulator running?)" : ""));
  }
  if (!isatty(fd)) {
    ::close(fd);
    throw std::runtime_error("serial port " + device + ": not a terminal device");
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("serial port " + device + ": " +
                             (e == EWOULDBLOCK ? std::string("in use by another process (flock)") : errno_text(e)));
  }
  if (!make_raw(fd, baud)) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("serial port " + device + ": cannot set raw mode at " + std::to_string(baud) +
                             " baud: " + errno_text(e));
  }
  tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  device_ = device;
  baud_ = baud;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
  fd_ = -1;
}

IoResult SerialPort::read(std::uint8_t* data, std::size_t capacity) noexcept {
  IoResult r;
  if (fd_ < 0) {
    r.error = EBADF;
    return r;
  }
  const ssize_t n = ::read(fd_, data, capacity);
  if (n > 0) {
    r.size = static_cast<std::size_t>(n);
  } else if (n == 0) {
    // Idle reads give EAGAIN (VMIN 1, O_NONBLOCK): 0 is end of file, the line hung up.
    r.hangup = capacity > 0;
  } else if (errno == EAGAIN || errno == EINTR) {
    // nothing yet
  } else if (errno == EIO || errno == ENODEV || errno == ENXIO) {
    r.hangup = true;
    r.error = errno;
  } else {
    r.error = errno;
  }
  return r;
}

IoResult SerialPort::write(const std::uint8_t* data, std::size_t size) noexcept {
  IoResult r;
  if (fd_ < 0) {
    r.error = EBADF;
    return r;
  }
  const ssize_t n = ::write(fd_, data, size);
  if (n >= 0) {
    r.size = static_cast<std::size_t>(n);
  } else if (errno == EAGAIN || errno == EINTR) {
    // the output queue is full: the caller keeps the bytes
  } else if (errno == EIO || errno == ENODEV || errno == ENXIO || errno == EPIPE) {
    r.hangup = true;
    r.error = errno;
  } else {
    r.error = errno;
  }
  return r;
}

bool SerialPort::wait_readable(int timeout_ms) noexcept {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  int rc;
  do {
    rc = ::poll(&p, 1, timeout_ms);
  } while (rc < 0 && errno == EINTR);
  return rc > 0;
}

}  // namespace servoflow::board
