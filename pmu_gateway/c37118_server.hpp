// One C37.118.2 stream served over TCP (docs/c37118.md): a listening socket and its
// connections, each answering the standard's commands (data on/off, send CFG-1/2/3, send
// header) and taking the data frames while its data is on. No DDS: the gateway hands it
// the frames. Bad input from a peer (frames refused by the codec, commands for another
// stream, more commands than kCommandsPerSecond) is counted and ignored; a peer that does
// not read its data is dropped once kMaxQueuedBytes wait for it.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "c37118/frame_stream.hpp"

namespace wadc::gateway {

class C37118Server {
 public:
  static constexpr double kCommandsPerSecond = 20.0;  // sustained; bursts of as many
  static constexpr std::size_t kMaxQueuedBytes = 4 << 20;
  static constexpr int kMaxConnections = 16;

  // What the server answers with: a configuration frame of a type, the header frame.
  struct Replies {
    std::function<c37118::Bytes(c37118::FrameType)> config;
    std::function<c37118::Bytes()> header;
  };

  struct Counts {
    long connections = 0;
    long commands = 0;
    long commands_ignored = 0;  // for another stream, over the rate, not answerable
    long data_frames_sent = 0;
    c37118::RefusedFrames refused;
  };

  // Listens on address:port (0: a port the system chooses, port() says which); throws
  // std::runtime_error naming them when it cannot.
  C37118Server(const std::string& address, int port, std::uint16_t idcode, Replies replies);
  ~C37118Server();
  C37118Server(const C37118Server&) = delete;
  C37118Server& operator=(const C37118Server&) = delete;

  // Accepts, reads and answers, sends what is queued; waits up to `timeout` for any of it.
  void Poll(std::chrono::milliseconds timeout);
  // Queues `frame` to every connection whose data is on.
  void SendData(const c37118::Bytes& frame);
  // Whether anything is still queued to a connection.
  bool Sending() const;
  const Counts& counts() const { return counts_; }
  int port() const { return port_; }

 private:
  struct Connection;
  void Accept();
  void Read(Connection& c);
  void Answer(Connection& c, const c37118::Bytes& frame);
  void Flush(Connection& c);

  int listener_ = -1;
  int port_ = 0;
  std::uint16_t idcode_;
  Replies replies_;
  std::vector<std::unique_ptr<Connection>> connections_;
  Counts counts_;
};

}  // namespace wadc::gateway
