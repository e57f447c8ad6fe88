#pragma once
// PngQueue: encodes frames on background threads so the simulation (or the next render)
// runs while zlib compresses. PNG is ~half of a 1024x768 frame's cost (about 12 of 25 ms,
// docs/rendering.md), so one encoder thread roughly doubles the frame rate of
// a render-bound loop. push() takes the image by value (2.4 MB move, no copy) and blocks
// when `max_pending` frames wait, bounding memory to max_pending * 3 B/pixel.
// Files appear atomically (write_png's tmp + rename); order of completion is not fixed,
// file contents are. The first encoding error is rethrown by flush() or the next push().
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/image.hpp"

namespace je::render {

class PngQueue {
 public:
  explicit PngQueue(int threads = 1, int max_pending = 4, int level = 1);
  ~PngQueue();  // waits for all pending frames (errors then are dropped: call flush())
  PngQueue(const PngQueue&) = delete;
  PngQueue& operator=(const PngQueue&) = delete;

  void push(std::string path, Image img);
  void flush();  // waits until every pushed frame is on disk; rethrows the first error

 private:
  struct Job { std::string path; Image img; };
  void worker();
  void rethrow_locked(std::unique_lock<std::mutex>& lock);

  std::mutex m_;
  std::condition_variable cv_work_, cv_space_, cv_idle_;
  std::deque<Job> jobs_;
  int busy_ = 0, max_pending_, level_;
  bool stop_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace je::render
