#pragma once
// A progress line on stderr: step, t / t_end, dt, particle-steps/s, ETA.
// On a terminal it redraws one line every `interval` seconds; otherwise it
// prints a full line at most every 10 intervals, so logs stay short.
#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace ksph {

class Progress {
 public:
  Progress(double t_end, std::size_t particles, double interval_s)
      : t_end_(t_end),
        n_(particles),
        tty_(isatty(STDERR_FILENO) == 1),
        interval_(tty_ ? interval_s : 10.0 * interval_s),
        start_(clock::now()),
        last_(start_) {}

  void update(long step, double t, double dt) {
    if (interval_ <= 0) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    steps_done_ = step - first_step_;
    const double rate = wall > 0 ? n_ * steps_done_ / wall : 0;
    const double eta = t > t0_ ? wall * (t_end_ - t) / (t - t0_) : 0;
    std::fprintf(stderr, "%sstep %ld  t %.5g / %.5g (%4.1f%%)  dt %.3g  %.3g particle-steps/s  ETA %.0f s%s",
                 tty_ ? "\r" : "", step, t, t_end_, 100.0 * t / t_end_, dt, rate, eta, tty_ ? "   " : "\n");
    std::fflush(stderr);
    printed_ = true;
  }
  void start(long step, double t) { first_step_ = step, t0_ = t; }
  void finish() {
    if (printed_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  double t_end_;
  std::size_t n_;
  bool tty_;
  double interval_;
  clock::time_point start_, last_;
  long first_step_ = 0, steps_done_ = 0;
  double t0_ = 0;
  bool printed_ = false;
};

}  // namespace ksph
