// A child process of the batch converter: its own process group, a memory limit, its stderr
// read through a pipe, killed with its whole group on a timeout or when the batch ends.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace delone::cli {

struct ChildLimits {
  uint64_t address_space_bytes = 0; // RLIMIT_AS; 0 = none
};

// How a child ended.
struct ChildExit {
  bool exited = false; // true: `code` is its exit code; false: killed by `signal`
  int code = 0;
  int signal = 0;
  long peak_rss_kb = 0; // ru_maxrss of the child
};

class ChildProcess {
public:
  // Starts `argv[0]` with `argv`; the child's stderr goes to a pipe (read with read_stderr),
  // its stdout to /dev/null. The child dies with its parent (PR_SET_PDEATHSIG), so a batch
  // killed with SIGKILL leaves no job running behind it. Throws std::runtime_error.
  ChildProcess(const std::vector<std::string>& argv, const ChildLimits& limits);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  int stderr_fd() const { return err_fd_; }
  // Reads what is available on the child's stderr and appends complete lines to `lines`;
  // returns false at end of file.
  bool read_stderr(std::vector<std::string>& lines);
  // Signals the child's whole process group.
  void signal_group(int sig) const;
  // Non-blocking: true once the child has ended, with `exit` filled.
  bool poll_exit(ChildExit& exit);

private:
  pid_t pid_ = -1;
  int err_fd_ = -1;
  bool reaped_ = false;
  std::string partial_;
};

} // namespace delone::cli
