#pragma once
// When buffered recording rows reach their files, for every recording format (the CSV recorder
// now, an MCAP writer later): the owner thread (the executor's loop) appends whole records to a
// buffer it owns; every `interval` a background thread asks for the buffers, the owner hands them
// over at its next service() call (a swap of two buffers per stream, no copy, no lock), and the
// thread writes them with plain write(2) calls. So the loop never waits on the disk (dirty-page
// throttling can block a write for tens of ms), a file only ever holds whole records, and a
// SIGKILL loses at most interval + one tick of rows. The owner calls service() once per tick;
// when it stops ticking, finish() writes the rest from the owner thread.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace servoflow {

struct FlushPolicy {
  // Rows older than this (wall time) are on their way to the file: at most interval + one loop
  // tick are lost to a SIGKILL. 50 ms keeps a 2x margin on the promised 100 ms.
  std::chrono::milliseconds interval{50};
  // A stream whose buffer grows past this hands it over at once (a lockstep run producing rows
  // faster than the interval); the owner waits only if the thread is still writing the last one.
  std::size_t hand_over_bytes = 4u << 20;
};

// What a format implements: its buffers, swapped and written under the flusher's protocol.
class FlushedSink {
 public:
  virtual ~FlushedSink() = default;
  // Owner thread, at a hand-over: move every stream's new records into its spare buffer (empty).
  virtual void hand_over() = 0;
  // Flusher thread (or the owner after finish()): write the spare buffers, whole records, then clear them.
  virtual void write_spares() = 0;
  // Owner thread: the largest buffer a stream holds now (bytes), for the early hand-over.
  virtual std::size_t largest_buffer() const = 0;
};

class RecordFlusher {
 public:
  RecordFlusher(FlushedSink& sink, FlushPolicy policy) : sink_(sink), policy_(policy) {}
  ~RecordFlusher() { finish(); }
  RecordFlusher(const RecordFlusher&) = delete;
  RecordFlusher& operator=(const RecordFlusher&) = delete;

  void start() {
    if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
  }
  // Owner thread, once per tick: one atomic load unless a hand-over is due.
  void service() {
    const int s = state_.load(std::memory_order_acquire);
    if (s == kRequested) {
      sink_.hand_over();
      state_.store(kHandedOver, std::memory_order_release);
    } else if (s == kIdle && sink_.largest_buffer() > policy_.hand_over_bytes) {
      sink_.hand_over();
      state_.store(kHandedOver, std::memory_order_release);
      wake_.notify_one();
    } else if (s == kHandedOver && sink_.largest_buffer() > 4 * policy_.hand_over_bytes) {
      // The thread is still writing the last hand-over: wait rather than grow without bound.
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [&] { return state_.load() != kHandedOver || !thread_.joinable(); });
    }
  }
  // Owner thread, after its last append: stops the thread and writes everything still buffered.
  void finish() {
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
      }
      wake_.notify_one();
      thread_.join();
    }
    sink_.write_spares();  // a hand-over the thread did not get to (oldest records first)
    sink_.hand_over();
    sink_.write_spares();
    state_.store(kIdle);
  }

 private:
  enum { kIdle = 0, kRequested = 1, kHandedOver = 2 };
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, policy_.interval, [&] { return stop_ || state_.load() == kHandedOver; });
      if (stop_) break;
      int expected = kIdle;
      state_.compare_exchange_strong(expected, kRequested);
      // The owner answers at its next tick; poll for it (a notify from the loop would cost it a syscall).
      while (!stop_ && state_.load(std::memory_order_acquire) != kHandedOver) {
        lock.unlock();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        lock.lock();
      }
      if (stop_) break;
      lock.unlock();
      sink_.write_spares();
      lock.lock();
      state_.store(kIdle, std::memory_order_release);
      done_.notify_all();
    }
  }

  FlushedSink& sink_;
  FlushPolicy policy_;
  std::atomic<int> state_{kIdle};
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace servoflow
