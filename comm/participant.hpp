// One process's DDS participant and its typed endpoints. Everything about Fast DDS that the
// processes need goes through here: QoS comes from XML profiles by name (the topic's name
// for the project's topics, "wams/pmu[/<id>]" for the WAMS links), never from code.
// Included only by comm/ sources and the processes: it pulls in Fast DDS headers.
#pragma once

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "comm/security.hpp"

namespace wadc::comm {

// The topics (docs/architecture.md); their QoS profiles carry the same names in
// scenarios/qos/topics.xml. The PMU frames, the commands and the reports have a topic per
// sender (an area's WAMS stream, an agent's commands or report), so that a receiver
// subscribes to the senders it needs and a permission can name who may write what; those
// topics take the QoS of the profile named as their prefix (kCommand, kReport; the WAMS
// links' own profiles for kPmu).
namespace topic {
inline constexpr const char* kMeasurement = "wadc/plant/measurement";
inline constexpr const char* kPmu = "wadc/wams/pmu";
inline constexpr const char* kCommand = "wadc/control/command";
// "wadc/wams/pmu/area-<id>": the PMU frames of the case's area <id>.
std::string PmuOfArea(int area_id);
// "wadc/control/command/<agent>": the commands of agent <agent> ("area-3", "vsc-V1").
std::string CommandOf(const std::string& agent);
// Whether `name` is one of the PMU topics.
bool IsPmu(const std::string& name);
inline constexpr const char* kPolicy = "wadc/control/policy";
inline constexpr const char* kClock = "wadc/sim/clock";
inline constexpr const char* kStatus = "wadc/sim/status";
inline constexpr const char* kReport = "wadc/sim/report";
// "wadc/sim/report/<agent>": the end-of-run report of agent <agent>.
std::string ReportOf(const std::string& agent);
inline constexpr const char* kTrainSetup = "wadc/train/setup";
inline constexpr const char* kTrainRequest = "wadc/train/request";
inline constexpr const char* kTrainResult = "wadc/train/result";
inline constexpr const char* kRunCase = "wadc/experiment/case";
inline constexpr const char* kRunRequest = "wadc/experiment/run_request";
inline constexpr const char* kRunResult = "wadc/experiment/run_result";
}  // namespace topic

// Loads a Fast DDS XML profile file into this process (once per file). Throws InputError
// naming the file when Fast DDS cannot parse it.
void LoadProfiles(const std::string& xml_file);

class LinkEmulation;

// The topics every run's processes use (the WAMS links have profiles of their own).
inline const std::vector<std::string>& RunTopics() {
  static const std::vector<std::string> topics = {topic::kMeasurement, topic::kCommand,
                                                  topic::kPolicy,      topic::kClock,
                                                  topic::kStatus,      topic::kReport};
  return topics;
}

// Throws InputError naming `file` when, of the loaded profiles, a data_writer or data_reader
// profile named as one of `topics` is missing.
void RequireTopicProfiles(const std::vector<std::string>& topics, const std::string& file);

// Whether the participant profile "wadc/participant" of these files asks for the WAMS links
// to be emulated in the transport (link_emulation.hpp); loads the files.
bool ProfileEmulatesLinks(const std::vector<std::string>& profile_files);

// The participant of one process, from the participant profile "wadc/participant"
// (loopback and shared memory), with one publisher and one subscriber; `profile_files` are
// loaded first. With `links`, its UDP transports hold and drop PMU datagrams as the links do.
// With `listener`, Fast DDS tells it what discovery finds from the participant's start.
// With `security`, it authenticates as that identity and protects its traffic as the
// folder's governance says (security.hpp): it matches only participants of the same CA, and
// endpoints its permissions do not grant are refused.
class Participant {
 public:
  Participant(const std::string& name, int domain_id, const std::vector<std::string>& profile_files,
              std::shared_ptr<LinkEmulation> links = nullptr, const SecureIdentity& security = {},
              eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic `name` of type T (its PubSubType registered on first use).
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* TopicOf(const std::string& name);
  // The topic `name` of a type support made elsewhere (raw_samples.hpp).
  eprosima::fastdds::dds::Topic* TopicOf(const std::string& name,
                                         eprosima::fastdds::dds::TypeSupport type) {
    return FindOrCreateTopic(name, std::move(type));
  }
  // Endpoints with the QoS of the named profile; throws std::runtime_error naming both.
  eprosima::fastdds::dds::DataWriter* CreateWriter(eprosima::fastdds::dds::Topic* topic,
                                                   const std::string& profile);
  eprosima::fastdds::dds::DataReader* CreateReader(eprosima::fastdds::dds::Topic* topic,
                                                   const std::string& profile);
  const std::string& name() const { return name_; }

  // What this process has sent and taken, for the run's reports and the benchmarks.
  struct Traffic {
    long written = 0;
    long taken = 0;
  };
  Traffic& traffic() { return traffic_; }
  // The process's peak resident memory (getrusage), KiB.
  static long PeakRssKib();

 private:
  eprosima::fastdds::dds::Topic* FindOrCreateTopic(const std::string& name,
                                                   eprosima::fastdds::dds::TypeSupport type);

  std::string name_;
  std::shared_ptr<LinkEmulation> links_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  Traffic traffic_;
};

template <class PubSubType>
eprosima::fastdds::dds::Topic* Participant::TopicOf(const std::string& name) {
  return FindOrCreateTopic(name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
}

// A reliable writer whose readers changed clears its history, right before its next write,
// once its readers have acknowledged all of it: Fast DDS 2.9 can keep one change in such a
// writer's history for good when its readers change, and every heartbeat then carries a GAP
// over the hole behind it that each reader walks sample by sample, slowing the run by the
// step. Not a durable writer of a keyed topic: late joiners need every instance's last
// sample (of an unkeyed topic the write that follows is all they need, so a reader that
// matches between the check and the clear loses nothing).
class HistoryRelease {
 public:
  explicit HistoryRelease(eprosima::fastdds::dds::DataWriter& writer);
  // Before each write: notes a change of readers, clears the history when that is safe.
  void BeforeWrite();

 private:
  eprosima::fastdds::dds::DataWriter* writer_;
  bool applies_;
  int total_readers_ = 0;
  int readers_ = 0;
  bool release_pending_ = false;
};

// A typed DataWriter.
template <class Message, class PubSubType>
class Writer {
 public:
  Writer(Participant& participant, const std::string& topic, const std::string& profile)
      : writer_(participant.CreateWriter(participant.TopicOf<PubSubType>(topic), profile)),
        release_(*writer_),
        traffic_(&participant.traffic()) {}
  void Write(Message& m);
  int matched() const;
  // Before a process exits on a message it must not lose (a failure report): waits up to
  // `timeout` for a reader to match and for every matched reader to acknowledge. A reader
  // that matches only after the writer is gone never sees a durable sample. A reader of the
  // same participant counts too: a process that must reach others keeps none of its own.
  void AwaitDelivery(std::chrono::milliseconds timeout) const;

 private:
  eprosima::fastdds::dds::DataWriter* writer_;
  HistoryRelease release_;
  Participant::Traffic* traffic_;
};

// A typed DataReader; Take() returns every valid sample that arrived since the last call.
template <class Message, class PubSubType>
class Reader {
 public:
  Reader(Participant& participant, const std::string& topic, const std::string& profile)
      : reader_(participant.CreateReader(participant.TopicOf<PubSubType>(topic), profile)),
        traffic_(&participant.traffic()) {}
  std::vector<Message> Take();
  int matched() const;
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  eprosima::fastdds::dds::DataReader* reader_;
  Participant::Traffic* traffic_;
};

// Blocks until one of the attached readers has data, a stop is requested (stop_signal.hpp)
// or the timeout passes: one thread serves all of a process's readers, no listener threads.
class DataWaiter {
 public:
  DataWaiter();
  ~DataWaiter();
  DataWaiter(const DataWaiter&) = delete;
  DataWaiter& operator=(const DataWaiter&) = delete;

  // A typed reader (Reader) or a raw one (raw_samples.hpp).
  template <class AnyReader>
  void Attach(const AnyReader& reader) {
    Attach(reader.get());
  }
  // False on timeout; true once a stop is requested, at every call.
  bool Wait(std::chrono::microseconds timeout);

 private:
  void Attach(eprosima::fastdds::dds::DataReader* reader);
  eprosima::fastdds::dds::WaitSet wait_set_;
};

// How long a process that ends on a status the others must see (failed, stopped) waits for
// it to reach their readers.
inline constexpr std::chrono::milliseconds kLastStatusTimeout{2000};

void ThrowWriteFailed(const std::string& topic);
void AwaitDeliveryOf(eprosima::fastdds::dds::DataWriter& writer, std::chrono::milliseconds timeout);

template <class Message, class PubSubType>
void Writer<Message, PubSubType>::Write(Message& m) {
  release_.BeforeWrite();
  if (!writer_->write(&m)) ThrowWriteFailed(writer_->get_topic()->get_name());
  ++traffic_->written;
}

template <class Message, class PubSubType>
int Writer<Message, PubSubType>::matched() const {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

template <class Message, class PubSubType>
void Writer<Message, PubSubType>::AwaitDelivery(std::chrono::milliseconds timeout) const {
  AwaitDeliveryOf(*writer_, timeout);
}

template <class Message, class PubSubType>
std::vector<Message> Reader<Message, PubSubType>::Take() {
  std::vector<Message> out;
  Message m;
  eprosima::fastdds::dds::SampleInfo info;
  while (reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) out.push_back(m);
  }
  traffic_->taken += static_cast<long>(out.size());
  return out;
}

template <class Message, class PubSubType>
int Reader<Message, PubSubType>::matched() const {
  eprosima::fastdds::dds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace wadc::comm
