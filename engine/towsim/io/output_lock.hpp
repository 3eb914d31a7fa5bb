// An exclusive lock on an output path (a study file and its case folder), so that two processes can
// never write the same output. The lock is flock() on OUTPUT.lock: the kernel drops it when its holder
// ends in any way (kill -9 included), so a stale lock file never blocks a later run. The file holds the
// holder's pid, host, start time and command for the message a second process gets; it is removed when
// the holder lets go normally, or is ended by a signal whose handler calls release_for_signal.
#pragma once
#include <stdexcept>
#include <string>

namespace towsim::io {

// Another process holds the lock; the message names it.
class LockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputLock {
 public:
  /// Takes the lock on `output` at once or throws LockError naming the holder (WriteError when the lock
  /// file cannot be created: the output cannot be written there). `what` is recorded in
  /// the lock file (the command).
  static OutputLock acquire(const std::string& output, const std::string& what);
  static std::string lock_path(const std::string& output) { return output + ".lock"; }

  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&&) = delete;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

  /// For a signal handler about to end the process: removes the lock file of the lock this process holds
  /// (none: nothing), as a normal release would. Async-signal-safe (unlink(2) of a path kept aside).
  static void release_for_signal() noexcept;

 private:
  OutputLock(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
};

}  // namespace towsim::io
