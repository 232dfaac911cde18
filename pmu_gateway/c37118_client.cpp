#include "pmu_gateway/c37118_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace wadc::gateway {

using SteadyClock = std::chrono::steady_clock;

namespace {

int ConnectOnce(const sockaddr_in& at) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at) == 0) return fd;
  ::close(fd);
  return -1;
}

}  // namespace

C37118Client::C37118Client(const std::string& host, int port, std::uint16_t idcode,
                           std::chrono::milliseconds connect_timeout)
    : peer_(host + ":" + std::to_string(port)), idcode_(idcode) {
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &at.sin_addr) != 1) {
    throw std::runtime_error("pmu_gateway --connect " + peer_ + ": not an IPv4 address");
  }
  const auto until = SteadyClock::now() + connect_timeout;
  while ((fd_ = ConnectOnce(at)) < 0) {
    if (SteadyClock::now() > until) {
      throw std::runtime_error("pmu_gateway --connect " + peer_ + ": " + std::strerror(errno));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Send(c37118::Command::kSendConfig2);
  while (SteadyClock::now() < until && Receive(std::chrono::milliseconds(50))) {
    while (auto frame = in_.Next()) {
      if (c37118::ParseCommonHeader(*frame).type != c37118::FrameType::kConfig2) continue;
      try {
        config_ = c37118::ParseConfig(*frame);
      } catch (const c37118::FrameError& e) {
        throw std::runtime_error("pmu_gateway --connect " + peer_ + ": its CFG-2: " + e.what());
      }
      Send(c37118::Command::kDataOn);
      return;
    }
  }
  throw std::runtime_error("pmu_gateway --connect " + peer_ + ": no CFG-2 came");
}

C37118Client::~C37118Client() {
  if (fd_ >= 0) ::close(fd_);
}

void C37118Client::Send(c37118::Command command) {
  c37118::CommandFrame c;
  c.idcode = idcode_;
  c.command = command;
  const c37118::Bytes frame = c37118::EncodeCommand(c);
  if (::send(fd_, frame.data(), frame.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(frame.size())) {
    throw std::runtime_error("pmu_gateway --connect " + peer_ +
                             ": cannot send a command: " + std::strerror(errno));
  }
}

bool C37118Client::Receive(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return true;
  std::uint8_t buffer[65536];
  const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
  if (n <= 0) {
    in_.Finish();
    ended_ = true;
    return false;
  }
  in_.Append(c37118::ByteView(buffer, static_cast<std::size_t>(n)));
  return true;
}

std::optional<c37118::DataFrame> C37118Client::Next(std::chrono::milliseconds timeout) {
  const auto until = SteadyClock::now() + timeout;
  while (true) {
    while (auto frame = in_.Next()) {
      try {
        if (c37118::ParseCommonHeader(*frame).type != c37118::FrameType::kData) continue;
        return c37118::ParseData(*frame, config_);
      } catch (const c37118::FrameError& e) {
        in_.refused().Count(e.kind());
      }
    }
    if (ended_ || SteadyClock::now() >= until) return std::nullopt;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(until - SteadyClock::now());
    if (!Receive(left)) return std::nullopt;
  }
}

}  // namespace wadc::gateway
