#include "service/control_client.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cerrno>
#include <cstring>

namespace jointd::service {

std::string connect_error_message(int err, const std::string& path) {
  switch (err) {
    case ENOENT: return "jointd is not running: no socket at " + path;
    case ECONNREFUSED: return "jointd is not running: nothing answers on " + path;
    case EACCES:
    case EPERM: return "permission denied on " + path + ": add your user to group jointd";
    default: return "cannot connect to " + path + ": " + std::strerror(err);
  }
}

ControlClient::ControlClient(const std::string& socket_path) : path_(socket_path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path_.empty() || path_.size() >= sizeof addr.sun_path)
    throw ClientError("socket path '" + path_ + "' must have 1 to " + std::to_string(sizeof addr.sun_path - 1) +
                      " bytes");
  std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
  fd_.reset(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd_) throw ClientError(std::string("cannot create a socket: ") + std::strerror(errno));
  if (::connect(fd_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    throw ClientError(connect_error_message(errno, path_));
}

void ControlClient::send_raw(const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_.get(), bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ClientError("jointd closed the connection on " + path_ + ": " + std::strerror(errno));
    sent += static_cast<std::size_t>(n);
  }
}

nlohmann::json ControlClient::read_reply(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const auto nl = in_.find('\n'); nl != std::string::npos) {
      nlohmann::json reply = nlohmann::json::parse(in_.substr(0, nl), nullptr, false);
      in_.erase(0, nl + 1);
      if (reply.is_discarded() || !reply.is_object())
        throw ClientError("jointd sent a reply that is not a JSON object");
      return reply;
    }
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) throw ClientError("no reply from jointd within " + std::to_string(timeout.count()) + " ms");
    pollfd p{fd_.get(), POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno != EINTR) throw ClientError(std::string("poll failed: ") + std::strerror(errno));
    if (ready <= 0) continue;
    char buffer[4096];
    const ssize_t n = ::recv(fd_.get(), buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    // ECONNRESET: the server closed while our unread request bytes were still queued to it.
    if (n == 0 || (n < 0 && errno == ECONNRESET)) throw ClientError("jointd closed the connection");
    if (n < 0) throw ClientError(std::string("reading from jointd failed: ") + std::strerror(errno));
    in_.append(buffer, static_cast<std::size_t>(n));
  }
}

nlohmann::json ControlClient::request(const Command& command, std::chrono::milliseconds timeout) {
  const std::uint64_t id = next_id_++;
  send_raw(request_line(id, command));
  for (;;) {
    nlohmann::json reply = read_reply(timeout);
    const auto it = reply.find("id");
    if (it == reply.end() || it->is_null() || (it->is_number_unsigned() && it->get<std::uint64_t>() == id))
      return reply;
  }
}

}  // namespace jointd::service
