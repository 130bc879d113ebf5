#pragma once
// A pseudo-terminal with the reference firmware on its master end, for single-threaded client
// tests: every wait is a bounded poll() on the pty, never a sleep.

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <board/board_client.hpp>
#include <board/board_firmware.hpp>

#include <functional>
#include <stdexcept>
#include <string>

namespace servoflow::board::test {

class Pty {
 public:
  Pty() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) throw std::runtime_error("posix_openpt");
    path_ = ptsname(master_);
  }
  ~Pty() { close(); }
  void close() {
    if (master_ >= 0) ::close(master_);
    master_ = -1;
  }
  int fd() const { return master_; }
  const std::string& path() const { return path_; }

 private:
  int master_ = -1;
  std::string path_;
};

// The board end: the firmware on the pty master, on a simulated clock.
struct Board {
  Board(Pty& pty, BoardCapabilities caps) : pty(pty), fw(caps) {}
  // Takes in whatever the host wrote (waiting up to 1 s for the first byte), runs the firmware at
  // now_us and writes its answers.
  void serve(std::uint64_t now_us, bool wait_for_input = true) {
    pollfd p{pty.fd(), POLLIN, 0};
    if (wait_for_input) ::poll(&p, 1, 1000);
    std::uint8_t buf[512];
    ssize_t n;
    while ((n = ::read(pty.fd(), buf, sizeof buf)) > 0) fw.receive(buf, static_cast<std::size_t>(n), now_us);
    fw.update(now_us);
    if (fw.feedback_due(now_us)) fw.send_feedback(sample, now_us);
    std::uint8_t frame[kMaxFrameSize];
    std::size_t size;
    while (fw.pop_frame(frame, sizeof frame, size)) ASSERT_EQ(::write(pty.fd(), frame, size), static_cast<ssize_t>(size));
  }
  Pty& pty;
  BoardFirmware fw;
  SensorSample sample;
};

// Polls the client until `done` (waiting on its line between polls), at most ~1 s.
inline bool poll_until(BoardClient& c, std::int64_t now_ns, const std::function<bool()>& done) {
  for (int i = 0; i < 50; ++i) {
    c.poll(now_ns);
    if (done()) return true;
    c.wait_readable(20);
  }
  return false;
}

inline ConfigMsg two_channels() {
  ConfigMsg c;
  c.channels = 2;
  c.feedback_hz = 1000;
  c.watchdog_ms = 50;
  return c;
}

}  // namespace servoflow::board::test
