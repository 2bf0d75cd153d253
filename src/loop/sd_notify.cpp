#include "loop/sd_notify.hpp"

#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

namespace jointd {

namespace {

std::optional<std::chrono::microseconds> watchdog_from_environment() {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (usec == nullptr) return std::nullopt;
  // WATCHDOG_PID guards against a child process inheriting its parent's watchdog.
  if (const char* pid = std::getenv("WATCHDOG_PID"); pid != nullptr && std::to_string(getpid()) != pid)
    return std::nullopt;
  const std::string_view text{usec};
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || value == 0 ||
      value > static_cast<std::uint64_t>(std::chrono::microseconds::max().count()))
    throw SystemdNotifyError("WATCHDOG_USEC='" + std::string(text) + "' is not a positive number of microseconds");
  return std::chrono::microseconds{static_cast<std::chrono::microseconds::rep>(value)};
}

}  // namespace

SystemdNotifier SystemdNotifier::from_environment() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  return SystemdNotifier(socket == nullptr ? std::string_view{} : std::string_view{socket},
                         watchdog_from_environment());
}

SystemdNotifier::SystemdNotifier(std::string_view notify_socket,
                                 std::optional<std::chrono::microseconds> watchdog_interval)
    : watchdog_interval_(watchdog_interval) {
  if (notify_socket.empty()) return;
  const bool abstract = notify_socket.front() == '@';
  if (!abstract && notify_socket.front() != '/')
    throw SystemdNotifyError("NOTIFY_SOCKET='" + std::string(notify_socket) +
                             "' is neither an absolute path nor an abstract '@' name");
  // A path needs room for its terminating NUL; an abstract name's leading NUL replaces the '@'.
  if (notify_socket.size() + (abstract ? 0 : 1) > sizeof address_.sun_path)
    throw SystemdNotifyError("NOTIFY_SOCKET='" + std::string(notify_socket) + "' is longer than " +
                             std::to_string(sizeof address_.sun_path - 1) + " bytes");
  address_.sun_family = AF_UNIX;
  std::memcpy(address_.sun_path, notify_socket.data(), notify_socket.size());
  if (abstract) address_.sun_path[0] = '\0';
  // An abstract name is exactly its bytes, so the length must not include any trailing NUL.
  address_bytes_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + notify_socket.size() + (abstract ? 0 : 1));
  fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0)
    throw SystemdNotifyError("cannot create the notification socket: " + std::generic_category().message(errno));
}

SystemdNotifier::~SystemdNotifier() {
  if (fd_ >= 0) close(fd_);
}

bool SystemdNotifier::ready() const noexcept { return send("READY=1"); }
bool SystemdNotifier::watchdog() const noexcept { return send("WATCHDOG=1"); }
bool SystemdNotifier::stopping() const noexcept { return send("STOPPING=1"); }

bool SystemdNotifier::status(std::string_view line) const noexcept {
  // A newline would start another assignment.
  return send("STATUS=", line.substr(0, line.find('\n')));
}

bool SystemdNotifier::send(std::string_view assignment, std::string_view value) const noexcept {
  if (fd_ < 0) return false;
  // Gathered from two pieces so that status() needs no buffer.
  iovec pieces[2] = {{const_cast<char*>(assignment.data()), assignment.size()},
                     {const_cast<char*>(value.data()), value.size()}};
  msghdr message{};
  message.msg_name = const_cast<sockaddr_un*>(&address_);
  message.msg_namelen = address_bytes_;
  message.msg_iov = pieces;
  message.msg_iovlen = value.empty() ? 1 : 2;
  const std::size_t bytes = assignment.size() + value.size();
  return sendmsg(fd_, &message, MSG_NOSIGNAL) == static_cast<ssize_t>(bytes);
}

}  // namespace jointd
