#include "pmu_gateway/c37118_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace wadc::gateway {

using c37118::Bytes;
using c37118::Command;
using c37118::FrameType;
using SteadyClock = std::chrono::steady_clock;

struct C37118Server::Connection {
  int fd = -1;
  bool data_on = false;
  bool closed = false;
  c37118::FrameStream in;
  Bytes out;
  double command_tokens = kCommandsPerSecond;
  SteadyClock::time_point refilled = SteadyClock::now();

  ~Connection() {
    if (fd >= 0) ::close(fd);
  }
  // The command rate limit: a token a command, kCommandsPerSecond tokens a second.
  bool TakeCommandToken() {
    const auto now = SteadyClock::now();
    command_tokens =
        std::min(kCommandsPerSecond,
                 command_tokens +
                     kCommandsPerSecond * std::chrono::duration<double>(now - refilled).count());
    refilled = now;
    if (command_tokens < 1.0) return false;
    command_tokens -= 1.0;
    return true;
  }
};

namespace {

void SetNonBlocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

std::runtime_error SocketError(const std::string& what, const std::string& address, int port) {
  return std::runtime_error("pmu_gateway: " + what + " " + address + ":" + std::to_string(port) +
                            ": " + std::strerror(errno));
}

}  // namespace

C37118Server::C37118Server(const std::string& address, int port, std::uint16_t idcode,
                           Replies replies)
    : port_(port), idcode_(idcode), replies_(std::move(replies)) {
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &at.sin_addr) != 1) {
    throw std::runtime_error("pmu_gateway: c37118.address '" + address +
                             "' is not an IPv4 address");
  }
  listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener_ < 0) throw SocketError("cannot make a socket for", address, port);
  const int yes = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  if (::bind(listener_, reinterpret_cast<sockaddr*>(&at), sizeof at) != 0 ||
      ::listen(listener_, kMaxConnections) != 0) {
    const auto error = SocketError("cannot listen on", address, port);
    ::close(listener_);
    throw error;
  }
  SetNonBlocking(listener_);
  socklen_t size = sizeof at;
  if (::getsockname(listener_, reinterpret_cast<sockaddr*>(&at), &size) == 0) {
    port_ = ntohs(at.sin_port);  // the one the system chose for port 0
  }
}

C37118Server::~C37118Server() {
  if (listener_ >= 0) ::close(listener_);
}

void C37118Server::Poll(std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds = {{listener_, POLLIN, 0}};
  for (const auto& c : connections_) {
    fds.push_back({c->fd, static_cast<short>(POLLIN | (c->out.empty() ? 0 : POLLOUT)), 0});
  }
  if (::poll(fds.data(), fds.size(), static_cast<int>(timeout.count())) <= 0) return;
  if (fds[0].revents & POLLIN) Accept();
  for (std::size_t i = 1; i < fds.size(); ++i) {
    Connection& c = *connections_[i - 1];
    if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) Read(c);
    if (!c.closed) Flush(c);
  }
  std::erase_if(connections_, [](const auto& c) { return c->closed; });
}

void C37118Server::Accept() {
  while (true) {
    const int fd = ::accept(listener_, nullptr, nullptr);
    if (fd < 0) return;
    if (static_cast<int>(connections_.size()) >= kMaxConnections) {
      ::close(fd);
      continue;
    }
    SetNonBlocking(fd);
    auto c = std::make_unique<Connection>();
    c->fd = fd;
    connections_.push_back(std::move(c));
    ++counts_.connections;
  }
}

void C37118Server::Read(Connection& c) {
  std::uint8_t buffer[4096];
  bool ended = false;
  while (true) {
    const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      ended = true;
      break;
    }
    if (n < 0) break;
    c.in.Append(c37118::ByteView(buffer, static_cast<std::size_t>(n)));
    while (auto frame = c.in.Next()) Answer(c, *frame);
  }
  if (ended) {  // the frames that came with the end were answered (or refused) above
    c.in.Finish();
    c.closed = true;
  }
  for (std::size_t k = 0; k < c.in.refused().by_kind.size(); ++k) {
    counts_.refused.by_kind[k] += c.in.refused().by_kind[k];
  }
  c.in.refused() = {};
}

void C37118Server::Answer(Connection& c, const Bytes& frame) {
  c37118::CommandFrame command;
  try {
    command = c37118::ParseCommand(frame);
  } catch (const c37118::FrameError& e) {
    counts_.refused.Count(e.kind());
    return;
  }
  ++counts_.commands;
  if (command.idcode != idcode_ || !c.TakeCommandToken()) {
    ++counts_.commands_ignored;
    return;
  }
  Bytes reply;
  switch (command.command) {
    case Command::kDataOff:
      c.data_on = false;
      return;
    case Command::kDataOn:
      c.data_on = true;
      return;
    case Command::kSendHeader:
      reply = replies_.header();
      break;
    case Command::kSendConfig1:
      reply = replies_.config(FrameType::kConfig1);
      break;
    case Command::kSendConfig2:
      reply = replies_.config(FrameType::kConfig2);
      break;
    case Command::kSendConfig3:
      reply = replies_.config(FrameType::kConfig3);
      break;
    case Command::kExtended:
      ++counts_.commands_ignored;
      return;
  }
  c.out.insert(c.out.end(), reply.begin(), reply.end());
}

void C37118Server::Flush(Connection& c) {
  while (!c.out.empty()) {
    const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) c.closed = true;
      return;
    }
    c.out.erase(c.out.begin(), c.out.begin() + n);
  }
}

void C37118Server::SendData(const Bytes& frame) {
  for (const auto& c : connections_) {
    if (!c->data_on || c->closed) continue;
    if (c->out.size() + frame.size() > kMaxQueuedBytes) {
      c->closed = true;  // a peer that does not read: dropped, not waited for
      continue;
    }
    c->out.insert(c->out.end(), frame.begin(), frame.end());
    ++counts_.data_frames_sent;
    Flush(*c);
  }
}

bool C37118Server::Sending() const {
  return std::any_of(connections_.begin(), connections_.end(),
                     [](const auto& c) { return !c->out.empty() && !c->closed; });
}

}  // namespace wadc::gateway
