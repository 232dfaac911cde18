// A TCP byte stream cut into C37.118 frames: bytes go in as they arrive, whole frames whose
// SYNC, FRAMESIZE and CHK hold come out; what does not hold is counted by kind and skipped
// up to the next SYNC byte, so one bad frame costs that frame and no more.
#pragma once

#include <array>
#include <optional>

#include "c37118/frames.hpp"

namespace wadc::c37118 {

// Frames refused, by kind (FrameErrorKind's order).
struct RefusedFrames {
  std::array<long, 6> by_kind{};
  void Count(FrameErrorKind kind) { ++by_kind[static_cast<std::size_t>(kind)]; }
  long of(FrameErrorKind kind) const { return by_kind[static_cast<std::size_t>(kind)]; }
  long total() const;
};

class FrameStream {
 public:
  // A frame is at most 65535 bytes: with two of them the buffer holds any frame being read.
  static constexpr std::size_t kMaxBuffered = 2 * 65536;

  // Appends what arrived. Bytes beyond kMaxBuffered (a peer that sends faster than frames
  // are taken) are dropped and counted as truncation.
  void Append(ByteView bytes);
  // The next whole frame that holds, or none until more bytes arrive.
  std::optional<Bytes> Next();
  // The stream ended: an incomplete frame left is counted as truncated.
  void Finish();

  const RefusedFrames& refused() const { return refused_; }
  RefusedFrames& refused() { return refused_; }

 private:
  ByteView Pending() const { return ByteView(buffer_).subspan(start_); }
  void Drop(std::size_t n);
  // Skips to the next SYNC byte after a refused frame (counted once, not per byte).
  void Resync();

  Bytes buffer_;
  std::size_t start_ = 0;
  bool in_sync_ = true;
  RefusedFrames refused_;
};

}  // namespace wadc::c37118
