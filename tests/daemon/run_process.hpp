#pragma once
// Runs an executable as a child process for the daemon tests: arguments, extra environment,
// stdout and stderr captured to files, exit status collected. Test support only.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace jointd::test {

class ChildProcess {
 public:
  ChildProcess(const std::string& exe, const std::vector<std::string>& args,
               const std::vector<std::string>& extra_env = {}) {
    const std::string base = "/tmp/jointd-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++);
    out_path_ = base + ".out";
    err_path_ = base + ".err";
    pid_ = ::fork();
    if (pid_ == 0) {
      std::FILE* out = std::freopen(out_path_.c_str(), "w", stdout);
      std::FILE* err = std::freopen(err_path_.c_str(), "w", stderr);
      if (!out || !err) _exit(126);
      for (const std::string& e : extra_env) ::putenv(const_cast<char*>(e.c_str()));
      std::vector<char*> argv{const_cast<char*>(exe.c_str())};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      _exit(127);
    }
  }
  ~ChildProcess() {
    if (!waited_) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    ::unlink(out_path_.c_str());
    ::unlink(err_path_.c_str());
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// The exit code, or 128 + signal number.
  int wait() {
    if (!waited_) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      waited_ = true;
    }
    return exit_code_;
  }
  /// The exit code (as wait()) if the process ends within `within`, else nullopt (still running).
  std::optional<int> wait_for(std::chrono::milliseconds within) {
    const auto until = std::chrono::steady_clock::now() + within;
    while (!waited_) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        waited_ = true;
      } else if (std::chrono::steady_clock::now() >= until) {
        return std::nullopt;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    return exit_code_;
  }
  std::string out() const { return slurp(out_path_); }
  std::string err() const { return slurp(err_path_); }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  static std::string slurp(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  pid_t pid_ = -1;
  bool waited_ = false;
  int exit_code_ = -1;
  std::string out_path_, err_path_;
};

}  // namespace jointd::test
