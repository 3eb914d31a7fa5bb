#include "towsim/io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "towsim/io/h5_file.hpp"
#include "towsim/io/run_output.hpp"

namespace towsim::io {

namespace {
// The path of the lock this process holds, for release_for_signal: a fixed buffer, so that a handler
// reads no object a signal might have interrupted in mid-change (held is set after the path is written).
char held_path[4096];
volatile std::sig_atomic_t held = 0;

std::string read_holder(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "a process that has not written its name yet" : s;
}
}  // namespace

OutputLock OutputLock::acquire(const std::string& output, const std::string& what) {
  const std::string path = lock_path(output);
  // Retry when the file we locked was unlinked by a holder that let go in between (its path then
  // names a new file, or none): only a lock on the file the path names counts.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    // Failing to create the lock file is failing to write the output (permission, no such directory, a
    // read-only file system): WriteError (exit 6), not LockError (exit 8, another towsim holds it).
    if (fd < 0) {
      const int err = errno;
      throw WriteError("cannot create the lock file '" + path + "': " + std::strerror(err));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw LockError("output '" + output + "' is in use by another towsim (" + read_holder(path) +
                        "); wait for it to end or stop it (lock file " + path + ")");
      throw LockError("cannot lock '" + path + "': " + std::strerror(err));
    }
    struct stat a{}, b{};
    if (::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
      char host[256] = {};
      ::gethostname(host, sizeof host - 1);
      const std::string who = "pid " + std::to_string(::getpid()) + " on " + host + ", since " + utc_now() +
                              ": " + what + "\n";
      if (::ftruncate(fd, 0) == 0) {
        [[maybe_unused]] const ssize_t n = ::pwrite(fd, who.data(), who.size(), 0);
      }
      if (path.size() < sizeof held_path) {
        std::memcpy(held_path, path.c_str(), path.size() + 1);
        held = 1;
      }
      return OutputLock(path, fd);
    }
    ::close(fd);
  }
  throw LockError("cannot lock '" + path + "': it keeps being replaced");
}

OutputLock::OutputLock(OutputLock&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  held = 0;
  ::unlink(path_.c_str());  // while still held: a waiting process then retries on a new file
  ::close(fd_);
}

void OutputLock::release_for_signal() noexcept {
  if (held) ::unlink(held_path);  // still held until the process ends, as in the destructor
}

}  // namespace towsim::io
