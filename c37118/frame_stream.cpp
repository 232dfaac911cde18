#include "c37118/frame_stream.hpp"

#include <algorithm>
#include <numeric>

namespace wadc::c37118 {

long RefusedFrames::total() const { return std::accumulate(by_kind.begin(), by_kind.end(), 0L); }

void FrameStream::Append(ByteView bytes) {
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  const std::size_t room = kMaxBuffered - std::min(kMaxBuffered, buffer_.size() - start_);
  if (bytes.size() > room) refused_.Count(FrameErrorKind::kTruncated);
  const ByteView kept = bytes.first(std::min(room, bytes.size()));
  buffer_.insert(buffer_.end(), kept.begin(), kept.end());
}

void FrameStream::Drop(std::size_t n) { start_ += std::min(n, buffer_.size() - start_); }

void FrameStream::Resync() {
  const ByteView pending = Pending();
  const auto sync =
      std::find(pending.begin() + (pending.empty() ? 0 : 1), pending.end(), kSyncByte);
  Drop(static_cast<std::size_t>(sync - pending.begin()));
}

std::optional<Bytes> FrameStream::Next() {
  while (true) {
    ByteView pending = Pending();
    if (pending.empty()) return std::nullopt;
    if (pending[0] != kSyncByte) {
      if (in_sync_) refused_.Count(FrameErrorKind::kBadSync);
      in_sync_ = false;
      Resync();
      if (Pending().empty() || Pending()[0] != kSyncByte) return std::nullopt;
      continue;
    }
    if (pending.size() < 4) return std::nullopt;
    const std::size_t size = static_cast<std::size_t>(pending[2] << 8 | pending[3]);
    if (size < kMinFrameBytes) {
      refused_.Count(FrameErrorKind::kBadSize);
      in_sync_ = false;
      Resync();
      continue;
    }
    if (pending.size() < size) return std::nullopt;
    const ByteView frame = pending.first(size);
    try {
      ParseCommonHeader(frame);
    } catch (const FrameError& e) {
      if (in_sync_) refused_.Count(e.kind());
      in_sync_ = false;
      Resync();
      continue;
    }
    in_sync_ = true;
    Bytes whole(frame.begin(), frame.end());
    Drop(size);
    return whole;
  }
}

void FrameStream::Finish() {
  if (!Pending().empty()) refused_.Count(FrameErrorKind::kTruncated);
  Drop(Pending().size());
}

}  // namespace wadc::c37118
