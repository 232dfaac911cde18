#include "comm/link_emulation.hpp"

#include <fastdds/rtps/transport/ChainingTransport.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <queue>
#include <thread>

#include "comm/participant.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"

namespace wadc::comm {
namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

// RTPS 2.x wire layout (OMG DDSI-RTPS 2.5, 8.3.3 and 9.4.5).
constexpr std::uint32_t kHeaderBytes = 20;  // "RTPS", version, vendor, guidPrefix
constexpr std::uint8_t kHeartbeat = 0x07;
constexpr std::uint8_t kGap = 0x08;
constexpr std::uint8_t kInfoSource = 0x0c;
constexpr std::uint8_t kData = 0x15;
constexpr std::uint8_t kLittleEndianFlag = 0x01;
constexpr std::uint8_t kInlineQosFlag = 0x02;
constexpr std::uint8_t kDataFlag = 0x04;
constexpr std::uint16_t kSentinelPid = 0x0001;

std::uint16_t U16(const std::uint8_t* p, bool little) {
  return little ? static_cast<std::uint16_t>(p[0] | (p[1] << 8))
                : static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

}  // namespace

LinkEmulation::LinkEmulation(const ChannelModel& channel, double step_s)
    : loss_(channel.loss_probability), counts_(channel.delay_steps.size()), rng_(channel.seed) {
  for (int h : channel.delay_steps) delay_s_.push_back(h * step_s);
}

void LinkEmulation::on_subscription_matched(
    eprosima::fastdds::dds::DataReader* /*reader*/,
    const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) {
  const GUID_t writer = eprosima::fastrtps::rtps::iHandle2GUID(info.last_publication_handle);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (info.current_count_change > 0) pmu_writers_.insert(writer);
  if (info.current_count_change < 0) {
    pmu_writers_.erase(writer);
    writer_links_.erase(writer);
  }
}

std::vector<LinkEmulation::LinkCount> LinkEmulation::counts() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::optional<double> LinkEmulation::HoldFor(const std::uint8_t* datagram, std::uint32_t size) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const int g = PmuGenerator(datagram, size);
  if (g < 0) return 0.0;
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < loss_[g]) {
    ++counts_[g].dropped;
    return std::nullopt;
  }
  ++counts_[g].delayed;
  return delay_s_[g];
}

// Walks the submessages; a malformed or foreign message counts as no PMU sample. A PMU
// writer's HEARTBEAT and GAP keep to its link's delay too: a reliable reader that heard of
// a sample before the sample would ask for it again, and again, while it is held.
int LinkEmulation::PmuGenerator(const std::uint8_t* m, std::uint32_t size) {
  if (size < kHeaderBytes || std::memcmp(m, "RTPS", 4) != 0 || pmu_writers_.empty()) return -1;
  GUID_t writer;
  std::memcpy(writer.guidPrefix.value, m + 8, 12);
  for (std::uint32_t at = kHeaderBytes; at + 4 <= size;) {
    const std::uint8_t id = m[at], flags = m[at + 1];
    const bool little = (flags & kLittleEndianFlag) != 0;
    const std::uint16_t length = U16(m + at + 2, little);
    const std::uint32_t body = at + 4;
    const std::uint32_t end = length == 0 ? size : std::min(size, body + length);
    if (id == kInfoSource && body + 20 <= end) {
      std::memcpy(writer.guidPrefix.value, m + body + 8, 12);
    } else if ((id == kHeartbeat || id == kGap) && body + 8 <= end) {
      std::memcpy(writer.entityId.value, m + body + 4, 4);
      const auto link = writer_links_.find(writer);
      if (link != writer_links_.end()) return link->second;
    } else if (id == kData && (flags & kDataFlag) != 0 && body + 20 <= end) {
      std::memcpy(writer.entityId.value, m + body + 8, 4);
      if (pmu_writers_.count(writer) == 0) return -1;
      std::uint32_t payload = body + 4 + U16(m + body + 2, little);
      if ((flags & kInlineQosFlag) != 0) {  // parameter list up to its sentinel
        while (payload + 4 <= end && U16(m + payload, little) != kSentinelPid) {
          payload += 4 + U16(m + payload + 2, little);
        }
        payload += 4;
      }
      // Encapsulation (scheme, options), then PmuFrame's first member: its stream key, an
      // int16, the SG's index (an area's frame, negative, is no SG's link: it passes).
      if (payload + 6 > end) return -1;
      const bool cdr_little = (m[payload + 1] & 0x01) != 0;
      const int g = static_cast<std::int16_t>(U16(m + payload + 4, cdr_little));
      if (g < 0 || g >= static_cast<int>(delay_s_.size())) return -1;
      writer_links_[writer] = g;
      return g;
    }
    if (length == 0) break;
    at = body + length;
  }
  return -1;
}

namespace {

struct LinkEmulationDescriptor final : public rtps::ChainingTransportDescriptor {
  LinkEmulationDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> low,
                          std::shared_ptr<LinkEmulation> e)
      : rtps::ChainingTransportDescriptor(std::move(low)), emulation(std::move(e)) {}
  rtps::TransportInterface* create_transport() const override;
  std::shared_ptr<LinkEmulation> emulation;
};

// Holds datagrams in a queue ordered by due time and delivers them from one thread.
class LinkEmulationTransport final : public rtps::ChainingTransport {
 public:
  explicit LinkEmulationTransport(const LinkEmulationDescriptor& d)
      : rtps::ChainingTransport(d),
        descriptor_(d),
        emulation_(d.emulation),
        thread_([this] { Deliver(); }) {}

  rtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  ~LinkEmulationTransport() override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low->send(buffer, size, begin, end, timeout);
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    const std::optional<double> hold = emulation_->HoldFor(buffer, size);
    if (!hold) return;
    if (*hold <= 0.0) {  // not a delayed link: at once, from this thread
      const std::lock_guard<std::mutex> delivering(delivery_mutex_);
      next->OnDataReceived(buffer, size, local, remote);
      return;
    }
    const auto due = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(*hold));
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      queue_.push(
          Held{due, sequence_++, std::vector<octet>(buffer, buffer + size), next, local, remote});
    }
    wake_.notify_one();
  }

  bool CloseInputChannel(const Locator_t& locator) override {
    {
      // Waits for a delivery in progress; nothing is delivered to the channel after.
      const std::lock_guard<std::mutex> delivering(delivery_mutex_);
      const std::lock_guard<std::mutex> lock(mutex_);
      std::priority_queue<Held> kept;
      for (; !queue_.empty(); queue_.pop()) {
        if (!(queue_.top().local == locator)) kept.push(queue_.top());
      }
      queue_.swap(kept);
    }
    return rtps::ChainingTransport::CloseInputChannel(locator);
  }

 private:
  struct Held {
    std::chrono::steady_clock::time_point due;
    std::uint64_t sequence;  // arrival order among equal due times
    std::vector<octet> datagram;
    rtps::TransportReceiverInterface* next;
    Locator_t local, remote;
    bool operator<(const Held& o) const {  // the top of the queue is the earliest
      return due != o.due ? due > o.due : sequence > o.sequence;
    }
  };

  // Fast DDS's receivers take one datagram at a time: every delivery holds delivery_mutex_
  // (taken before mutex_ wherever both are).
  void Deliver() {
    while (true) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (stop_) return;
        if (std::chrono::steady_clock::now() < queue_.top().due) {
          wake_.wait_until(lock, queue_.top().due);
          continue;
        }
      }
      const std::lock_guard<std::mutex> delivering(delivery_mutex_);
      std::unique_lock<std::mutex> lock(mutex_);
      if (queue_.empty() || std::chrono::steady_clock::now() < queue_.top().due) continue;
      const Held h = queue_.top();  // still due: CloseInputChannel did not take it
      queue_.pop();
      lock.unlock();
      h.next->OnDataReceived(h.datagram.data(), static_cast<uint32_t>(h.datagram.size()), h.local,
                             h.remote);
    }
  }

  LinkEmulationDescriptor descriptor_;
  std::shared_ptr<LinkEmulation> emulation_;
  std::mutex delivery_mutex_;
  std::mutex mutex_;  // the queue
  std::condition_variable wake_;
  std::priority_queue<Held> queue_;
  std::uint64_t sequence_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

rtps::TransportInterface* LinkEmulationDescriptor::create_transport() const {
  return new LinkEmulationTransport(*this);
}

}  // namespace

std::shared_ptr<rtps::TransportDescriptorInterface> WithLinkEmulation(
    std::shared_ptr<rtps::TransportDescriptorInterface> low,
    std::shared_ptr<LinkEmulation> emulation) {
  return std::make_shared<LinkEmulationDescriptor>(std::move(low), std::move(emulation));
}

std::shared_ptr<LinkEmulation> TransportLinks(const Scenario& s) {
  if (!ProfileEmulatesLinks(RunProfileFiles(s))) return nullptr;
  if (s.launch.mode != LaunchOptions::TimeMode::kRealtime) {
    throw InputError(s.file +
                     ": launch.mode: the participant profile emulates the links in the "
                     "transport (" +
                     std::string(kLinkEmulationProperty) +
                     "), which needs realtime; lockstep delays in simulation time");
  }
  return std::make_shared<LinkEmulation>(ScenarioLinks(s), s.step_s);
}

}  // namespace wadc::comm
