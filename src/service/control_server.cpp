#include "service/control_server.hpp"

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <spdlog/spdlog.h>

namespace jointd::service {

namespace {

using std::chrono::steady_clock;

std::string errno_text(int err) { return std::strerror(err); }

sockaddr_un address_of(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path)
    throw ServiceError("control socket path '" + path + "' must have 1 to " + std::to_string(sizeof addr.sun_path - 1) +
                       " bytes");
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

// An existing socket file is either a live jointd (refuse) or left over from one that died (remove).
void clear_stale_socket(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw ServiceError("cannot inspect control socket path " + path + ": " + errno_text(errno));
  }
  if (!S_ISSOCK(st.st_mode))
    throw ServiceError(path + " exists and is not a socket; remove it or set service.socket_path to another path");
  UniqueFd probe(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!probe) throw ServiceError("cannot create a socket: " + errno_text(errno));
  const sockaddr_un addr = address_of(path);
  if (::connect(probe.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0)
    throw ServiceError("another process answers on " + path + " (is jointd already running?); not starting");
  if (errno != ECONNREFUSED) throw ServiceError("cannot check the existing socket " + path + ": " + errno_text(errno));
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    throw ServiceError("cannot remove the stale socket " + path + ": " + errno_text(errno));
  spdlog::info("removed the stale control socket {} (nothing answered on it)", path);
}

void set_group(const std::string& path, const std::string& group) {
  std::vector<char> buffer(16384);
  struct group entry {};
  struct group* found = nullptr;
  const int err = ::getgrnam_r(group.c_str(), &entry, buffer.data(), buffer.size(), &found);
  if (found == nullptr) {
    spdlog::warn("group '{}' {}; the control socket {} keeps the process's group", group,
                 err == 0 ? "does not exist" : "cannot be looked up: " + errno_text(err), path);
    return;
  }
  if (::chown(path.c_str(), static_cast<uid_t>(-1), found->gr_gid) != 0)
    spdlog::warn("cannot give the control socket {} group '{}': {}; it keeps the process's group", path, group,
                 errno_text(errno));
}

std::string peer_text(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0) return "unknown peer";
  return "pid " + std::to_string(cred.pid) + ", uid " + std::to_string(cred.uid);
}

}  // namespace

ControlServer::ControlServer(const ServiceSettings& settings, CommandHandler& handler, Clock clock)
    : settings_(settings), handler_(handler), clock_(std::move(clock)), read_buffer_(8192) {
  const std::string& path = settings_.socket_path;
  const sockaddr_un addr = address_of(path);
  clear_stale_socket(path);
  listener_.reset(::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!listener_) throw ServiceError("cannot create the control socket: " + errno_text(errno));
  if (::bind(listener_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    const std::string dir = std::filesystem::path(path).parent_path().string();
    if (err == ENOENT)
      throw ServiceError("cannot create the control socket " + path + ": directory " + dir +
                         " does not exist (jointd.service creates /run/jointd with RuntimeDirectory=)");
    throw ServiceError("cannot create the control socket " + path + ": " + errno_text(err));
  }
  struct stat st {};
  if (::chmod(path.c_str(), settings_.socket_mode) != 0 || ::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    ::unlink(path.c_str());
    throw ServiceError("cannot set the mode of the control socket " + path + ": " + errno_text(err));
  }
  socket_dev_ = st.st_dev;
  socket_ino_ = st.st_ino;
  set_group(path, settings_.socket_group);
  if (::listen(listener_.get(), 16) != 0) {
    const int err = errno;
    ::unlink(path.c_str());
    throw ServiceError("cannot listen on the control socket " + path + ": " + errno_text(err));
  }
  wake_fd_.reset(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC));
  if (!wake_fd_) {
    const int err = errno;
    ::unlink(path.c_str());
    throw ServiceError("cannot create an eventfd: " + errno_text(err));
  }
  clients_.reserve(settings_.max_clients);
}

ControlServer::~ControlServer() {
  // Never remove a socket that a newer jointd has bound at the same path since.
  struct stat st {};
  if (::lstat(settings_.socket_path.c_str(), &st) == 0 && st.st_dev == socket_dev_ && st.st_ino == socket_ino_)
    ::unlink(settings_.socket_path.c_str());
}

void ControlServer::wake() noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_.get(), &one, sizeof one);
}

ServerCounters ControlServer::counters() const noexcept {
  auto get = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  return {get(counters_.requests_served),  get(counters_.requests_refused), get(counters_.bad_requests),
          get(counters_.clients_accepted), get(counters_.clients_refused),  get(counters_.clients_timed_out),
          get(counters_.clients_dropped)};
}

void ControlServer::run(std::stop_token stop) {
  std::stop_callback on_stop(stop, [this] { wake(); });
  while (!stop.stop_requested()) {
    try {
      serve_once(std::chrono::seconds(1));
    } catch (const std::exception& e) {  // std::bad_alloc: keep serving the others
      spdlog::error("control socket: {}", e.what());
    }
  }
}

std::chrono::milliseconds ControlServer::next_deadline_in(std::chrono::milliseconds cap) const {
  const auto now = clock_();
  const auto idle =
      std::chrono::duration_cast<steady_clock::duration>(std::chrono::duration<double>(settings_.idle_timeout_s));
  auto wait = std::chrono::duration_cast<steady_clock::duration>(cap);
  for (const Client& c : clients_) wait = std::min(wait, (c.closing ? c.closing_since : c.last_request) + idle - now);
  if (accept_paused_until_ > now) wait = std::min(wait, accept_paused_until_ - now);
  wait = std::max(wait, steady_clock::duration::zero());
  return std::chrono::ceil<std::chrono::milliseconds>(wait);
}

void ControlServer::serve_once(std::chrono::milliseconds max_wait) {
  std::vector<pollfd> fds;
  fds.reserve(2 + clients_.size());
  fds.push_back({wake_fd_.get(), POLLIN, 0});
  const bool accepting = clock_() >= accept_paused_until_;
  fds.push_back({accepting ? listener_.get() : -1, POLLIN, 0});  // poll skips a negative fd
  for (const Client& c : clients_)
    fds.push_back({c.fd.get(), static_cast<short>((c.closing ? 0 : POLLIN) | (c.out.empty() ? 0 : POLLOUT)), 0});
  const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(next_deadline_in(max_wait).count()));
  if (ready < 0 && errno != EINTR) throw ServiceError("poll on the control socket failed: " + errno_text(errno));
  if (ready > 0 && (fds[0].revents & POLLIN)) {
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd_.get(), &count, sizeof count);
  }
  const std::size_t polled = clients_.size();
  for (std::size_t i = 0; ready > 0 && i < polled; ++i) {
    Client& c = clients_[i];
    const short revents = fds[2 + i].revents;
    if (!c.closing && (revents & (POLLIN | POLLHUP | POLLERR))) read_from(c);
    if (!c.dropped && !c.out.empty()) flush(c);
  }
  for (Client& c : clients_)
    if (!c.dropped) expire(c);
  std::erase_if(clients_, [](const Client& c) { return c.dropped || (c.closing && c.out.empty()); });
  if (ready > 0 && (fds[1].revents & POLLIN)) accept_clients();
}

void ControlServer::accept_clients() {
  // Bounded, so that a crowd at the door cannot keep this round from ending.
  for (std::size_t attempt = 0; attempt < settings_.max_clients + 16; ++attempt) {
    UniqueFd fd(::accept4(listener_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (!fd) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        // EMFILE and the like: the connection stays queued and the listener readable, so waiting
        // on it again at once would spin. Retry in a second.
        spdlog::warn("control socket: accept failed: {}; accepting again in 1 s", errno_text(errno));
        accept_paused_until_ = clock_() + std::chrono::seconds(1);
      }
      return;
    }
    if (clients_.size() >= settings_.max_clients) {
      counters_.clients_refused.fetch_add(1, std::memory_order_relaxed);
      const std::string line = error_reply(
          std::nullopt, {ErrorCode::too_many_clients,
                         std::to_string(settings_.max_clients) + " clients are connected; allowed: at most that many"});
      [[maybe_unused]] const ssize_t n = ::send(fd.get(), line.data(), line.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
      spdlog::warn("control socket: refused a client ({}): {} are connected", peer_text(fd.get()),
                   settings_.max_clients);
      continue;
    }
    counters_.clients_accepted.fetch_add(1, std::memory_order_relaxed);
    spdlog::debug("control socket: client connected ({})", peer_text(fd.get()));
    Client c;
    c.fd = std::move(fd);
    c.last_request = c.refilled = clock_();
    c.tokens = static_cast<double>(settings_.request_burst);
    clients_.push_back(std::move(c));
  }
}

void ControlServer::read_from(Client& c) {
  const ssize_t n = ::recv(c.fd.get(), read_buffer_.data(), read_buffer_.size(), MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
    drop(c, errno_text(errno));
    return;
  }
  if (n == 0) {  // the client is done sending: answer what it sent, then close
    c.closing = true;
    c.closing_since = clock_();
    return;
  }
  c.in.append(read_buffer_.data(), static_cast<std::size_t>(n));
  std::size_t start = 0;
  for (std::size_t nl; !c.closing && !c.dropped && (nl = c.in.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string_view line(c.in.data() + start, nl - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    handle_line(c, line);
  }
  c.in.erase(0, start);
  if (!c.closing && !c.dropped && c.in.size() > kMaxRequestBytes) {
    counters_.bad_requests.fetch_add(1, std::memory_order_relaxed);
    close_after(c, error_reply(std::nullopt,
                               {ErrorCode::line_too_long, "a line of more than " + std::to_string(kMaxRequestBytes) +
                                                              " bytes; allowed: at most " +
                                                              std::to_string(kMaxRequestBytes) + " bytes per line"}));
  }
}

void ControlServer::handle_line(Client& c, std::string_view line) {
  c.last_request = clock_();
  const bool within_rate = take_token(c);
  const ParsedRequest request = parse_request(line);
  if (const auto* error = std::get_if<ProtocolError>(&request.body)) {
    counters_.bad_requests.fetch_add(1, std::memory_order_relaxed);
    if (error->code == ErrorCode::line_too_long)
      close_after(c, error_reply(request.id, *error));
    else
      queue_reply(c, error_reply(request.id, *error));
    return;
  }
  if (!within_rate) {
    counters_.requests_refused.fetch_add(1, std::memory_order_relaxed);
    queue_reply(c, error_reply(request.id,
                               {ErrorCode::busy,
                                "more than " + std::to_string(settings_.request_burst) + " requests at once or " +
                                    fmt::format("{}", settings_.max_requests_per_s) + " per second; allowed: slower"}));
    return;
  }
  counters_.requests_served.fetch_add(1, std::memory_order_relaxed);
  const CommandResult result = dispatch(handler_, std::get<Command>(request.body));
  if (const auto* error = std::get_if<ProtocolError>(&result))
    queue_reply(c, error_reply(request.id, *error));
  else
    queue_reply(c, ok_reply(request.id, std::get<nlohmann::json>(result)));
}

bool ControlServer::take_token(Client& c) {
  const auto now = clock_();
  const double elapsed_s = std::chrono::duration<double>(now - c.refilled).count();
  c.refilled = now;
  c.tokens = std::min(static_cast<double>(settings_.request_burst),
                      c.tokens + std::max(0.0, elapsed_s) * settings_.max_requests_per_s);
  if (c.tokens < 1.0) return false;
  c.tokens -= 1.0;
  return true;
}

void ControlServer::queue_reply(Client& c, const std::string& line) {
  if (c.out.size() + line.size() > settings_.max_output_bytes) {
    drop(c, "it left more than " + std::to_string(settings_.max_output_bytes) + " bytes of replies unread");
    return;
  }
  c.out += line;
}

void ControlServer::flush(Client& c) {
  while (!c.out.empty()) {
    const ssize_t n = ::send(c.fd.get(), c.out.data(), c.out.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n > 0) {
      c.out.erase(0, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) drop(c, errno_text(errno));
      return;
    }
  }
}

void ControlServer::close_after(Client& c, const std::string& last_line) {
  queue_reply(c, last_line);
  c.closing = true;
  c.closing_since = clock_();
}

void ControlServer::drop(Client& c, const std::string& why) {
  if (c.dropped) return;
  c.dropped = true;
  counters_.clients_dropped.fetch_add(1, std::memory_order_relaxed);
  spdlog::warn("control socket: dropped a client: {}", why);
}

void ControlServer::expire(Client& c) {
  const auto now = clock_();
  const auto idle = std::chrono::duration<double>(settings_.idle_timeout_s);
  if (c.closing) {
    // Its last reply was not read within the idle timeout either.
    if (!c.out.empty() && now - c.closing_since >= idle) drop(c, "it did not read its last reply");
    return;
  }
  if (now - c.last_request >= idle) {
    counters_.clients_timed_out.fetch_add(1, std::memory_order_relaxed);
    close_after(c, error_reply(std::nullopt, {ErrorCode::idle_timeout,
                                              "no request for " + fmt::format("{}", settings_.idle_timeout_s) +
                                                  " s; allowed: at most that long between requests"}));
    flush(c);
  }
}

}  // namespace jointd::service
