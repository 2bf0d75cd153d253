#pragma once
// A client of systemd's service notification protocol (sd_notify(3)): "VAR=value" assignments,
// one datagram each, sent to the AF_UNIX socket that $NOTIFY_SOCKET names, either a file-system
// path or, written with a leading '@', an abstract socket. Without NOTIFY_SOCKET (not started by
// systemd, or not Type=notify) the notifier is disabled and every send does nothing.
//
// Construction reads the environment and opens the socket (start-up, may throw). The sends are
// noexcept, allocation-free and thread-safe (one sendmsg each on a socket that never changes),
// but they are system calls: not for the RT loop. The RT loop proves it is alive through a
// Heartbeat that the WatchdogSupervisor turns into WATCHDOG=1 (watchdog_supervisor.hpp).

#include <sys/socket.h>
#include <sys/un.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace jointd {

/// The notification environment is malformed, or the socket cannot be opened.
class SystemdNotifyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SystemdNotifier {
 public:
  /// From NOTIFY_SOCKET, and WATCHDOG_USEC when WATCHDOG_PID is unset or names this process.
  /// Not copyable or movable (the supervisor refers to it): returned by guaranteed elision.
  static SystemdNotifier from_environment();

  /// notify_socket: empty (disabled), "/path" or "@abstract-name". watchdog_interval: the
  /// service's WatchdogSec=, nullopt if it has none.
  explicit SystemdNotifier(std::string_view notify_socket,
                           std::optional<std::chrono::microseconds> watchdog_interval = std::nullopt);
  ~SystemdNotifier();
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  bool enabled() const noexcept { return fd_ >= 0; }
  /// The time within which systemd expects WATCHDOG=1; send it about every half of that.
  std::optional<std::chrono::microseconds> watchdog_interval() const noexcept { return watchdog_interval_; }

  // Each returns true if the datagram was sent; false when disabled or sendmsg failed.
  bool ready() const noexcept;                        ///< READY=1: start-up finished
  bool status(std::string_view line) const noexcept;  ///< STATUS=line, up to its first newline
  bool watchdog() const noexcept;                     ///< WATCHDOG=1: the service is alive
  bool stopping() const noexcept;                     ///< STOPPING=1: shutting down

 private:
  bool send(std::string_view assignment, std::string_view value = {}) const noexcept;

  int fd_ = -1;
  sockaddr_un address_{};
  socklen_t address_bytes_ = 0;
  std::optional<std::chrono::microseconds> watchdog_interval_;
};

}  // namespace jointd
