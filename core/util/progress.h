// Progress reporting and cooperative cancellation for long core operations.
// A core function takes a `const Progress&`; it calls report() now and then and stops
// with furrow::Cancelled when cancelled() turns true. The UI's job runner owns the flag.
#pragma once
#include <atomic>
#include <functional>
#include <string>

#include "core/util/error.h"

namespace furrow {

class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

class Progress {
 public:
  using Callback = std::function<void(double fraction, const std::string& stage)>;

  Progress() = default;  // reports nowhere, never cancelled
  Progress(Callback callback, const std::atomic<bool>* cancel_flag = nullptr)
      : callback_(std::move(callback)), cancel_flag_(cancel_flag) {}

  // fraction in [0, 1] of the whole operation.
  void report(double fraction, const std::string& stage = {}) const {
    if (callback_) callback_(fraction, stage);
  }
  bool cancelled() const { return cancel_flag_ && cancel_flag_->load(std::memory_order_relaxed); }
  // Throws Cancelled when the user asked to stop; call between units of work.
  void check() const {
    if (cancelled()) throw Cancelled();
  }
  // A view onto the sub-range [begin, end) of this progress, for nested steps.
  Progress sub(double begin, double end) const {
    if (!callback_) return Progress({}, cancel_flag_);
    auto parent = callback_;
    return Progress([parent, begin, end](double f, const std::string& s) { parent(begin + (end - begin) * f, s); },
                    cancel_flag_);
  }

 private:
  Callback callback_;
  const std::atomic<bool>* cancel_flag_ = nullptr;
};

}  // namespace furrow
