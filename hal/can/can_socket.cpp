#include "hal/can/can_socket.hpp"

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <time.h>

#include <array>
#include <cassert>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hal/can/can_error.hpp"
#include "hal/can/hex_text.hpp"
#include "util/time_conversion.hpp"

namespace jointd::can {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

/// The interface's IFF_* flags, asked on a throw-away AF_UNIX socket so that a down interface
/// is reported as such even by a kernel without CAN. Precondition: a valid interface name.
short interface_flags(const std::string& interface) {
  ifreq request{};
  std::memcpy(request.ifr_name, interface.c_str(), interface.size() + 1);
  const int s = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  const int result = s < 0 ? -1 : ::ioctl(s, SIOCGIFFLAGS, &request);
  const int err = errno;
  if (s >= 0) ::close(s);
  if (result < 0) {
    throw CanError("cannot read the state of CAN interface '" + interface + "': " + errno_text(err));
  }
  return request.ifr_flags;
}

/// The interface's index, once it is known to exist and to be up.
int usable_interface_index(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw CanError("CAN interface name '" + interface + "' is not a valid interface name (1 to " +
                   std::to_string(IFNAMSIZ - 1) + " characters)");
  }
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    throw CanError("CAN interface '" + interface + "' does not exist (" + errno_text(errno) +
                   "); a virtual one is made with: ip link add dev " + interface + " type vcan && ip link set up " +
                   interface);
  }
  if ((interface_flags(interface) & IFF_UP) == 0) {
    throw CanError("CAN interface '" + interface + "' is down; bring it up with: ip link set up " + interface +
                   " (a real controller also needs its bitrate: ip link set " + interface +
                   " up type can bitrate 1000000)");
  }
  return static_cast<int>(index);
}

std::vector<can_filter> exact_filters(const std::string& interface, std::span<const std::uint16_t> cob_ids) {
  if (cob_ids.size() > CAN_RAW_FILTER_MAX) {
    throw CanError("too many COB-IDs for CAN interface '" + interface + "': " + std::to_string(cob_ids.size()) +
                   " (at most " + std::to_string(CAN_RAW_FILTER_MAX) + ")");
  }
  std::vector<can_filter> filters;
  filters.reserve(cob_ids.size());
  for (const std::uint16_t id : cob_ids) {
    if (id > kMaxCobId) {
      throw CanError("COB-ID " + hex(id) + " for CAN interface '" + interface +
                     "' is not an 11-bit identifier (at most " + hex(kMaxCobId) + ")");
    }
    // The EFF and RTR bits in the mask make the filter match only 11-bit data frames.
    filters.push_back({.can_id = id, .can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  return filters;
}

can_frame to_can_frame(const Frame& frame) noexcept {
  assert(frame.cob_id <= kMaxCobId && frame.dlc <= kMaxDataBytes);
  can_frame cf{};
  cf.can_id = frame.cob_id & CAN_SFF_MASK;
  cf.len = frame.dlc;
  std::memcpy(cf.data, frame.data.data(), frame.dlc);
  return cf;
}

/// std::nullopt for anything but a classic 11-bit data frame.
std::optional<Frame> from_can_frame(const can_frame& cf) noexcept {
  if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0 || cf.len > kMaxDataBytes) {
    return std::nullopt;
  }
  Frame frame{.cob_id = static_cast<std::uint16_t>(cf.can_id & CAN_SFF_MASK), .dlc = cf.len};
  std::memcpy(frame.data.data(), cf.data, cf.len);  // the rest stays zero, see Frame::data
  return frame;
}

/// Asks for the kernel's receive timestamp and drop count with every record; false when the
/// socket type has none (the caller decides whether that matters).
bool ask_for_receive_details(int fd) noexcept {
  const int on = 1;
  const bool stamped = ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
  ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);  // CAN_RAW has it; AF_UNIX ignores it
  return stamped;
}

}  // namespace

std::chrono::nanoseconds CanSocket::wall_now() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return std::chrono::seconds(t.tv_sec) + std::chrono::nanoseconds(t.tv_nsec);
}

CanSocket::CanSocket(int fd, std::string name) noexcept : fd_(fd), name_(std::move(name)) {}

CanSocket CanSocket::open(const std::string& interface, std::span<const std::uint16_t> cob_ids, OwnFrames own) {
  const int index = usable_interface_index(interface);
  const std::vector<can_filter> filters = exact_filters(interface, cob_ids);

  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    throw CanError("cannot open a CAN_RAW socket for '" + interface + "': " + errno_text(err) +
                   (err == EAFNOSUPPORT ? " (this kernel has no CAN support: load the can and can-raw modules, "
                                          "or run the command through tests/hil/with-vcan)"
                                        : ""));
  }
  CanSocket owner(fd, interface);  // closes fd when a step below throws

  const auto filter_bytes = static_cast<socklen_t>(filters.size() * sizeof(can_filter));
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(), filter_bytes) < 0) {
    throw CanError("cannot set the receive filter on '" + interface + "': " + errno_text(errno));
  }
  const can_err_mask_t error_classes = kErrorClasses;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_classes, sizeof error_classes) < 0) {
    throw CanError("cannot set the error filter on '" + interface + "': " + errno_text(errno));
  }
  if (own == OwnFrames::echoed) {
    const int on = 1;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) < 0)
      throw CanError("cannot ask for own frames back on '" + interface + "': " + errno_text(errno));
    owner.echoes_own_ = true;
  }
  if (!ask_for_receive_details(fd))
    throw CanError("cannot ask for receive timestamps on '" + interface + "': " + errno_text(errno));
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = index;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    throw CanError("cannot bind a CAN_RAW socket to '" + interface + "': " + errno_text(errno) +
                   " (is it a CAN interface?)");
  }
  return owner;
}

ReceiveDetails receive_details(const msghdr& message) noexcept {
  ReceiveDetails details;
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&message), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec t;
      std::memcpy(&t, CMSG_DATA(c), sizeof t);
      details.at = std::chrono::seconds(t.tv_sec) + std::chrono::nanoseconds(t.tv_nsec);
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::uint32_t dropped;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
      details.dropped = dropped;
    }
  }
  return details;
}

CanSocket CanSocket::adopt(int fd, std::string name) {
  if (fd < 0) throw CanError("cannot adopt an invalid file descriptor as CAN socket '" + name + "'");
  ask_for_receive_details(fd);  // a socket type without timestamps: receive() dates records itself
  return CanSocket(fd, std::move(name));
}

CanSocket CanSocket::duplicate(std::string name) const {
  const int fd = ::fcntl(fd_, F_DUPFD_CLOEXEC, 0);
  if (fd < 0) throw CanError("cannot duplicate CAN socket '" + name_ + "' for '" + name + "': " + errno_text(errno));
  return CanSocket(fd, std::move(name));
}

CanSocket::CanSocket(CanSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      name_(std::move(other.name_)),
      stats_(other.stats_),
      last_errno_(other.last_errno_),
      echoes_own_(other.echoes_own_) {}

CanSocket& CanSocket::operator=(CanSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    name_ = std::move(other.name_);
    stats_ = other.stats_;
    last_errno_ = other.last_errno_;
    echoes_own_ = other.echoes_own_;
  }
  return *this;
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) ::close(fd_);
}

TxStatus CanSocket::send(const Frame& frame) noexcept {
  const can_frame cf = to_can_frame(frame);
  for (;;) {
    // MSG_DONTWAIT instead of O_NONBLOCK: never blocks, whatever the fd's flags (adopted fds);
    // MSG_NOSIGNAL: a closed socketpair peer is an EPIPE status, not a SIGPIPE.
    const ssize_t n = ::send(fd_, &cf, sizeof cf, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n == static_cast<ssize_t>(sizeof cf)) {
      ++stats_.tx_frames;
      return TxStatus::sent;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
      last_errno_ = errno;
      ++stats_.tx_queue_full;
      return TxStatus::queue_full;
    }
    last_errno_ = n < 0 ? errno : EMSGSIZE;  // a datagram socket sends all or nothing
    ++stats_.tx_failed;
    return TxStatus::failed;
  }
}

Received CanSocket::receive(Clock::time_point deadline) noexcept {
  for (;;) {
    can_frame cf;
    // recvmsg, not recv: a longer record (a CAN FD frame, any datagram on an adopted fd) would be
    // cut to sizeof cf and look like a classic frame; MSG_TRUNC tells.
    iovec buffer{.iov_base = &cf, .iov_len = sizeof cf};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))> control;
    msghdr message{};
    message.msg_iov = &buffer;
    message.msg_iovlen = 1;
    message.msg_control = control.data();
    message.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &message, MSG_DONTWAIT);
    std::chrono::nanoseconds at{0};
    if (n > 0) {
      const ReceiveDetails details = receive_details(message);
      if (details.dropped) stats_.rx_dropped = *details.dropped;
      at = details.at.count() != 0 ? details.at : wall_now();
    }
    if (n > 0 && (message.msg_flags & MSG_TRUNC) != 0) {
      ++stats_.rx_ignored;
      continue;
    }
    if (n == static_cast<ssize_t>(sizeof cf)) {
      if ((cf.can_id & CAN_ERR_FLAG) != 0) {
        ++stats_.rx_error_frames;
        return Received{.status = RxStatus::error_frame, .error = decode_error_frame(cf), .at = at};
      }
      if (const std::optional<Frame> frame = from_can_frame(cf)) {
        ++stats_.rx_frames;
        return Received{
            .status = RxStatus::frame, .frame = *frame, .own = (message.msg_flags & MSG_CONFIRM) != 0, .at = at};
      }
      ++stats_.rx_ignored;
      continue;
    }
    if (n > 0) {  // a shorter record (CAN FD frames are not enabled on this socket)
      ++stats_.rx_ignored;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
      last_errno_ = n == 0 ? 0 : errno;  // 0: end of stream, the peer of an adopted fd closed
      ++stats_.rx_failed;
      return Received{.status = RxStatus::failed};
    }

    // Nothing queued: wait for the rest of the budget. ppoll takes a relative timeout, so it is
    // recomputed from the monotonic clock on every pass; an early wake-up just loops.
    const Clock::time_point now = Clock::now();
    if (now >= deadline) return Received{.status = RxStatus::timeout};
    const timespec budget = to_timespec(deadline - now);
    pollfd wait_for{.fd = fd_, .events = POLLIN, .revents = 0};
    if (::ppoll(&wait_for, 1, &budget, nullptr) < 0 && errno != EINTR) {
      last_errno_ = errno;
      ++stats_.rx_failed;
      return Received{.status = RxStatus::failed};
    }
  }
}

}  // namespace jointd::can
