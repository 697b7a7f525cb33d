// A child process of the command: started with its own arguments and environment, its stderr
// kept in a file, polled without blocking, stopped when it overruns.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace autocage::cli {

/// How a child ended.
struct ChildExit {
  int code = -1;              // its exit code, -1 if a signal ended it
  int signal = 0;             // the signal that ended it, 0 if it exited
  double seconds = 0;         // wall clock from start to end
  double cpu_seconds = 0;     // user + system
  double peak_memory_mb = 0;  // largest resident set
};

class ChildProcess {
 public:
  /// Runs `program` with `args` (args[0] its name) and `env` ("NAME=value"), stdin and stdout on
  /// /dev/null, stderr into `stderr_path`. Raises autocage::Error if it cannot be started.
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::vector<std::string>& env, const std::string& stderr_path);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  /// A child still running is killed and waited for.
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  double seconds() const;
  /// How it ended, if it has (without waiting); then again the same answer.
  std::optional<ChildExit> poll();
  /// Sends SIGKILL (once it has ended, nothing).
  void kill();

 private:
  pid_t pid_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::optional<ChildExit> exit_;
};

/// "killed by signal 11 (Segmentation fault)", or "exit code 3".
std::string describe_exit(const ChildExit& exit);

}  // namespace autocage::cli
