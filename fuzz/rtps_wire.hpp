// RTPS 2.3 messages as Fast DDS 2.9 sends them for a PMU writer (OMG DDSI-RTPS 8.3.3,
// 9.4.5): the seeds of the datagram fuzz target, and the writers that target tells its
// LinkEmulation are matched.
#pragma once

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "comm/link_emulation.hpp"

namespace wadc::fuzz::rtps {

using Bytes = std::vector<std::uint8_t>;

struct Guid {
  std::array<std::uint8_t, 12> prefix;
  std::array<std::uint8_t, 4> entity;
};

// Two matched PMU writers (the second reached through INFO_SRC) and one that is not.
inline constexpr Guid kFirstWriter{
    {0x01, 0x0f, 0x4e, 0x11, 0x20, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00},
    {0x00, 0x00, 0x01, 0x02}};
inline constexpr Guid kSecondWriter{
    {0x01, 0x0f, 0x4e, 0x11, 0x21, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00},
    {0x00, 0x00, 0x02, 0x02}};
inline constexpr Guid kForeignWriter{
    {0x01, 0x0f, 0x77, 0x77, 0x77, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00},
    {0x00, 0x00, 0x01, 0x02}};

// Tells `e` that its PMU reader matched `writer`, as Fast DDS's listener call does.
inline void MatchWriter(comm::LinkEmulation* e, const Guid& writer) {
  eprosima::fastrtps::rtps::GUID_t guid;
  std::memcpy(guid.guidPrefix.value, writer.prefix.data(), 12);
  std::memcpy(guid.entityId.value, writer.entity.data(), 4);
  eprosima::fastdds::dds::SubscriptionMatchedStatus status;
  status.last_publication_handle = eprosima::fastrtps::rtps::InstanceHandle_t(guid);
  status.current_count_change = 1;
  e->on_subscription_matched(nullptr, status);
}

inline void Append(Bytes* to, const std::uint8_t* from, std::size_t n) {
  to->insert(to->end(), from, from + n);
}
inline void Append(Bytes* to, const Bytes& from) {
  to->insert(to->end(), from.begin(), from.end());
}
inline void AppendU16(Bytes* to, std::uint16_t v, bool little) {
  const std::uint8_t lo = static_cast<std::uint8_t>(v), hi = static_cast<std::uint8_t>(v >> 8);
  Append(to, little ? Bytes{lo, hi} : Bytes{hi, lo});
}
inline void AppendZeros(Bytes* to, std::size_t n) { to->insert(to->end(), n, 0); }

inline Bytes Submessage(std::uint8_t id, std::uint8_t flags, const Bytes& body) {
  const bool little = (flags & 0x01) != 0;
  Bytes out{id, flags};
  AppendU16(&out, static_cast<std::uint16_t>(body.size()), little);
  Append(&out, body);
  return out;
}

inline Bytes Message(const Guid& sender, const std::vector<Bytes>& submessages) {
  Bytes out(20);
  const std::uint8_t header[8] = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  std::memcpy(out.data(), header, 8);
  std::memcpy(out.data() + 8, sender.prefix.data(), 12);
  for (const Bytes& s : submessages) Append(&out, s);
  return out;
}

inline Bytes InfoTimestamp() {
  return Submessage(0x09, 0x01, Bytes{0x10, 0x27, 0, 0, 0, 0, 0, 0x40});
}

inline Bytes InfoSource(const Guid& writer) {
  Bytes body{0, 0, 0, 0, 2, 3, 0x01, 0x0f};
  Append(&body, writer.prefix.data(), writer.prefix.size());
  return Submessage(0x0c, 0x01, body);
}

// DATA with the serialized `payload` (encapsulation and CDR); with `inline_qos`, a key hash
// and the sentinel before it.
inline Bytes Data(const Guid& writer, const Bytes& payload, bool inline_qos, bool little = true) {
  Bytes body;
  AppendZeros(&body, 2);         // extraFlags
  AppendU16(&body, 16, little);  // octetsToInlineQos
  AppendZeros(&body, 4);         // readerId: unknown
  Append(&body, writer.entity.data(), writer.entity.size());
  Append(&body,
         little ? Bytes{0, 0, 0, 0, 7, 0, 0, 0} : Bytes{0, 0, 0, 0, 0, 0, 0, 7});  // writerSN
  if (inline_qos) {
    AppendU16(&body, 0x0070, little);  // PID_KEY_HASH
    AppendU16(&body, 16, little);
    AppendZeros(&body, 16);
    AppendU16(&body, 0x0001, little);  // PID_SENTINEL
    AppendU16(&body, 0, little);
  }
  Append(&body, payload);
  const std::uint8_t flags =
      static_cast<std::uint8_t>((little ? 0x01 : 0) | 0x04 | (inline_qos ? 0x02 : 0));
  return Submessage(0x15, flags, body);
}

// HEARTBEAT and GAP: readerId (unknown), the writer's entity, then `rest`.
inline Bytes ToReaders(std::uint8_t id, const Guid& writer, const Bytes& rest) {
  Bytes body(4, 0);
  Append(&body, writer.entity.data(), writer.entity.size());
  Append(&body, rest);
  return Submessage(id, 0x01, body);
}

inline Bytes Heartbeat(const Guid& writer) {  // first SN 1, last SN 7, count 3
  return ToReaders(0x07, writer, {0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 7, 0, 0, 0, 3, 0, 0, 0});
}

inline Bytes Gap(const Guid& writer) {  // gap start SN 5, list base SN 6, no bits
  return ToReaders(0x08, writer, {0, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 6, 0, 0, 0, 0, 0, 0, 0});
}

}  // namespace wadc::fuzz::rtps
