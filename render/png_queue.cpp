#include "render/png_queue.hpp"

#include <algorithm>

#include "render/png.hpp"

namespace je::render {

PngQueue::PngQueue(int threads, int max_pending, int level)
    : max_pending_(std::max(1, max_pending)), level_(level) {
  for (int k = 0; k < std::max(1, threads); ++k) threads_.emplace_back([this] { worker(); });
}

PngQueue::~PngQueue() {
  {
    std::unique_lock<std::mutex> lock(m_);
    cv_idle_.wait(lock, [this] { return jobs_.empty() && busy_ == 0; });
    stop_ = true;
  }
  cv_work_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void PngQueue::rethrow_locked(std::unique_lock<std::mutex>&) {
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

void PngQueue::push(std::string path, Image img) {
  std::unique_lock<std::mutex> lock(m_);
  rethrow_locked(lock);
  cv_space_.wait(lock, [this] { return static_cast<int>(jobs_.size()) < max_pending_; });
  jobs_.push_back({std::move(path), std::move(img)});
  lock.unlock();
  cv_work_.notify_one();
}

void PngQueue::flush() {
  std::unique_lock<std::mutex> lock(m_);
  cv_idle_.wait(lock, [this] { return jobs_.empty() && busy_ == 0; });
  rethrow_locked(lock);
}

void PngQueue::worker() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(m_);
      cv_work_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stop_ and nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++busy_;
    }
    cv_space_.notify_one();
    std::exception_ptr err;
    try {
      write_png(job.path, job.img, level_);
    } catch (...) {
      err = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      --busy_;
      if (err && !error_) error_ = err;
    }
    cv_idle_.notify_all();
  }
}

}  // namespace je::render
