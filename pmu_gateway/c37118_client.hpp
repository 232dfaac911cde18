// The client's side of a C37.118.2 stream over TCP (docs/c37118.md, "The client"): connects,
// asks for CFG-2 and takes it, turns data on, then gives each data frame as it comes. No
// DDS: `pmu_gateway --connect` publishes what it gives. Frames the codec refuses and data
// frames that do not fit the configuration are counted and skipped.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "c37118/frame_stream.hpp"

namespace wadc::gateway {

class C37118Client {
 public:
  // Connects to host:port (an IPv4 address), retrying for up to `connect_timeout`, and
  // takes the stream's CFG-2 (IDCODE `idcode`); throws std::runtime_error naming the peer
  // when it cannot connect or no configuration comes within `connect_timeout`.
  C37118Client(const std::string& host, int port, std::uint16_t idcode,
               std::chrono::milliseconds connect_timeout);
  ~C37118Client();
  C37118Client(const C37118Client&) = delete;
  C37118Client& operator=(const C37118Client&) = delete;

  const c37118::Config& config() const { return config_; }
  // The next data frame, waiting up to `timeout`; none on timeout or once the peer closed.
  std::optional<c37118::DataFrame> Next(std::chrono::milliseconds timeout);
  bool ended() const { return ended_; }
  const c37118::RefusedFrames& refused() const { return in_.refused(); }

 private:
  void Send(c37118::Command command);
  // Reads what arrived within `timeout` into the frame stream; false once the peer closed.
  bool Receive(std::chrono::milliseconds timeout);

  int fd_ = -1;
  std::string peer_;
  std::uint16_t idcode_;
  c37118::Config config_;
  c37118::FrameStream in_;
  bool ended_ = false;
};

}  // namespace wadc::gateway
