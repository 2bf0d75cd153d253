#pragma once
// Test double of systemd's end of the notification protocol: a bound AF_UNIX datagram socket,
// on a fresh path in /tmp or on an abstract name, that the tests read messages from.

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

namespace jointd::testing {

class NotifySocket {
 public:
  enum class Kind { path, abstract };

  explicit NotifySocket(Kind kind = Kind::path) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket");
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    socklen_t bytes = 0;
    if (kind == Kind::path) {
      char dir[] = "/tmp/jointd-notify-XXXXXX";
      if (mkdtemp(dir) == nullptr) throw std::runtime_error("mkdtemp");
      dir_ = dir;
      name_ = dir_ + "/notify";
      std::memcpy(address.sun_path, name_.c_str(), name_.size() + 1);
      bytes = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size() + 1);
    } else {
      name_ = "@jointd-test-" + std::to_string(getpid());
      std::memcpy(address.sun_path + 1, name_.c_str() + 1, name_.size() - 1);
      bytes = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size());
    }
    if (bind(fd_, reinterpret_cast<const sockaddr*>(&address), bytes) != 0) throw std::runtime_error("bind");
  }

  ~NotifySocket() {
    close(fd_);
    if (!dir_.empty()) {
      unlink(name_.c_str());
      rmdir(dir_.c_str());
    }
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  /// As NOTIFY_SOCKET would name it.
  const std::string& name() const { return name_; }

  /// The next datagram, or nullopt if none arrives within `timeout` (zero: only if one is queued).
  std::optional<std::string> receive(std::chrono::milliseconds timeout) const {
    pollfd ready{fd_, POLLIN, 0};
    if (poll(&ready, 1, static_cast<int>(timeout.count())) != 1) return std::nullopt;
    char buffer[4096];
    const ssize_t bytes = recv(fd_, buffer, sizeof buffer, 0);
    if (bytes < 0) return std::nullopt;
    return std::string(buffer, static_cast<std::size_t>(bytes));
  }

 private:
  int fd_ = -1;
  std::string dir_;
  std::string name_;
};

}  // namespace jointd::testing
