#include "cli/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

#include "core/errors.h"

namespace autocage::cli {

namespace {

std::vector<char*> c_strings(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (const std::string& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

}  // namespace

ChildProcess::ChildProcess(const std::string& program, const std::vector<std::string>& args,
                           const std::vector<std::string>& env, const std::string& stderr_path)
    : start_(std::chrono::steady_clock::now()) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::vector<char*> argv = c_strings(args), envp = c_strings(env);
  const int error =
      posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    pid_ = -1;
    throw Error(program + ": cannot start: " + std::strerror(error));
  }
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(other.pid_), start_(other.start_), exit_(other.exit_) {
  other.pid_ = -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ < 0 || exit_) return;
  ::kill(pid_, SIGKILL);
  int status;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

double ChildProcess::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::optional<ChildExit> ChildProcess::poll() {
  if (exit_ || pid_ < 0) return exit_;
  int status = 0;
  struct rusage usage {};
  const pid_t got = wait4(pid_, &status, WNOHANG, &usage);
  if (got != pid_) return std::nullopt;
  ChildExit e;
  e.seconds = seconds();
  if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  auto secs = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  e.cpu_seconds = secs(usage.ru_utime) + secs(usage.ru_stime);
  e.peak_memory_mb = usage.ru_maxrss / 1024.0;  // kilobytes on Linux
  exit_ = e;
  return exit_;
}

void ChildProcess::kill() {
  if (pid_ >= 0 && !exit_) ::kill(pid_, SIGKILL);
}

std::string describe_exit(const ChildExit& e) {
  if (e.signal != 0) {
    return "killed by signal " + std::to_string(e.signal) + " (" + strsignal(e.signal) + ")";
  }
  return "exit code " + std::to_string(e.code);
}

}  // namespace autocage::cli
