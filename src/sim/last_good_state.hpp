#pragma once
// The last state that passed the health check (sim/state_check.hpp), kept on
// disk so that a run which goes bad can still hand over a restartable
// snapshot of where it was last sound, without a second copy of the
// particles in memory.
//
// Every snapshot of the series is such a state. Between snapshots the run
// writes a checkpoint, `.last_good.h5` in the run folder (the snapshot layout,
// written and renamed atomically), at a synchronised step when at least
// `every` steps and `seconds` of wall time have passed since the last kept
// state; by default `seconds` is 50 times what the last checkpoint took to
// write, so keeping it costs at most ~2 % of the run. When the run fails, the
// checkpoint (if it is newer than the last snapshot) becomes the next
// snapshot of the series; a finished run removes it.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/output_file.hpp"
#include "sim/state_check.hpp"

namespace ksph {

class LastGoodState {
 public:
  // every: steps between checkpoints (0: none); seconds: wall time between them (< 0: automatic).
  // names_files: this process removes and renames the files and reports (rank 0 of several).
  LastGoodState(std::string folder, int every, double seconds, bool names_files = true)
      : path_((std::filesystem::path(folder) / ".last_good.h5").string()),
        every_(every),
        seconds_(seconds),
        names_files_(names_files) {
    since_ = Clock::now();
  }

  bool enabled() const { return every_ > 0; }
  bool empty() const { return steps_ < 0; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  long checkpoints() const { return writes_; }
  double checkpoint_seconds() const { return write_seconds_; }

  // A snapshot of the series was written at this state: it is the last good one.
  // A snapshot of the series is about to be written: the checkpoint gives its
  // disk space back first (the snapshot supersedes it; were the write to fail,
  // the run stops on the full disk and the snapshots before stay).
  void snapshot_coming() {
    discard();
    if (checkpoint_newest_) file_.clear(), steps_ = -1, checkpoint_newest_ = false;
  }
  void snapshot_written(const std::string& path, double time, long steps) {
    file_ = path, time_ = time, steps_ = steps, checkpoint_newest_ = false;
    since_ = Clock::now();
  }

  // Whether a synchronised, checked state at `steps` should be kept now.
  bool due(long steps) const {
    if (!enabled() || (!empty() && steps - steps_ < every_)) return false;
    const double wait = seconds_ >= 0.0 ? seconds_ : 50.0 * last_write_;
    return std::chrono::duration<double>(Clock::now() - since_).count() >= wait;
  }

  // Keeps the state through write(path): the checkpoint file, in the snapshot layout.
  // A checkpoint that cannot be written (a full disk) is no reason to stop a
  // run that is sound: it says so once and keeps no more checkpoints (the last
  // snapshot stays the last good state; the next snapshot meets the disk itself).
  template <class Write>
  void keep(double time, long steps, Write&& write) {
    const auto t0 = Clock::now();
    try {
      write(path_);
    } catch (const OutputError& e) {
      if (names_files_)
        std::fprintf(stderr, "ksph: warning: %s; no more checkpoints of the last good state\n", e.what());
      every_ = 0;  // an older checkpoint stays complete under its name (io/output_file.hpp)
      return;
    }
    last_write_ = std::chrono::duration<double>(Clock::now() - t0).count();
    write_seconds_ += last_write_, ++writes_;
    file_ = path_, time_ = time, steps_ = steps, checkpoint_newest_ = true;
    since_ = Clock::now();
  }

  // The file that holds the last good state, after the run failed: the
  // checkpoint renamed to `next_snapshot` (renamed = true), or the last snapshot.
  std::string hand_over(const std::string& next_snapshot, bool& renamed) {
    renamed = false;
    if (!checkpoint_newest_) {
      discard();  // an older checkpoint than the last snapshot
      return file_;
    }
    if (std::rename(path_.c_str(), next_snapshot.c_str()) != 0)
      throw std::runtime_error("cannot rename " + path_ + " to " + next_snapshot);
    renamed = true;
    file_ = next_snapshot, checkpoint_newest_ = false;
    return file_;
  }

  // The run finished: the checkpoint is not needed.
  void discard() const {
    if (names_files_) std::remove(path_.c_str());
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string path_, file_;
  int every_;
  double seconds_;
  double time_ = 0.0, last_write_ = 0.0, write_seconds_ = 0.0;
  long steps_ = -1, writes_ = 0;
  bool checkpoint_newest_ = false, names_files_;
  Clock::time_point since_;
};

// Thrown by the step loop when the state check finds a particle that went bad.
struct StateFailure : std::runtime_error {
  StateFault fault;
  StateFailure(const std::string& what, StateFault f) : std::runtime_error(what), fault(std::move(f)) {}
};

}  // namespace ksph
