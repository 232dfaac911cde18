#include "comm/participant.hpp"

#include <fastdds/rtps/transport/UDPTransportDescriptor.h>
#include <fastrtps/rtps/attributes/PropertyPolicy.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "comm/link_emulation.hpp"
#include "comm/stop_signal.hpp"
#include "core/error.hpp"

namespace wadc::comm {

namespace dds = eprosima::fastdds::dds;

std::string topic::PmuOfArea(int area_id) {
  return std::string(kPmu) + "/area-" + std::to_string(area_id);
}

std::string topic::CommandOf(const std::string& agent) {
  return std::string(kCommand) + "/" + agent;
}

std::string topic::ReportOf(const std::string& agent) { return std::string(kReport) + "/" + agent; }

bool topic::IsPmu(const std::string& name) { return name.rfind(std::string(kPmu) + "/", 0) == 0; }

void LoadProfiles(const std::string& xml_file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(xml_file) != 0) return;
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(xml_file) !=
      ReturnCode_t::RETCODE_OK) {
    throw InputError(xml_file +
                     ": Fast DDS could not load these XML profiles (its message "
                     "above says where)");
  }
  loaded.insert(xml_file);
}

namespace {

constexpr const char* kParticipantProfile = "wadc/participant";
constexpr const char* kSecureParticipantProfile = "wadc/participant/secure";

// A secure participant takes the files' secure profile where they have one (the loopback
// file's leaves shared memory out: docs/security.md), else the participant profile.
const char* ProfileFor(bool secure) {
  eprosima::fastrtps::ParticipantAttributes unused;
  const bool has_secure =
      secure && eprosima::fastrtps::xmlparser::XMLProfileManager::fillParticipantAttributes(
                    kSecureParticipantProfile, unused, false) ==
                    eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK;
  return has_secure ? kSecureParticipantProfile : kParticipantProfile;
}

dds::DomainParticipantQos ParticipantQos(const std::vector<std::string>& profile_files,
                                         bool secure = false) {
  for (const std::string& f : profile_files) LoadProfiles(f);
  dds::DomainParticipantQos qos;
  if (dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
          ProfileFor(secure), qos) != ReturnCode_t::RETCODE_OK) {
    std::string files;
    for (const std::string& f : profile_files) files += (files.empty() ? "" : ", ") + f;
    throw InputError("no participant profile 'wadc/participant' in " + files +
                     " (see scenarios/qos/participant-*.xml)");
  }
  return qos;
}

}  // namespace

bool ProfileEmulatesLinks(const std::vector<std::string>& profile_files) {
  const dds::DomainParticipantQos qos = ParticipantQos(profile_files);
  const std::string* mode = eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(
      qos.properties(), kLinkEmulationProperty);
  if (mode == nullptr) return false;
  if (*mode != "receive") {
    throw InputError(profile_files.front() + ": participant 'wadc/participant': property " +
                     kLinkEmulationProperty + ": expected receive, got '" + *mode + "'");
  }
  // The emulation wraps UDP: samples that took shared memory would pass it by.
  const auto& transports = qos.transport().user_transports;
  const bool udp_only =
      !transports.empty() && !qos.transport().use_builtin_transports &&
      std::all_of(transports.begin(), transports.end(), [](const auto& t) {
        return std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPTransportDescriptor>(t) !=
               nullptr;
      });
  if (!udp_only) {
    throw InputError(profile_files.front() + ": participant 'wadc/participant': property " +
                     kLinkEmulationProperty +
                     ": the links are emulated over UDP only; expected UDP user transports and "
                     "useBuiltinTransports false (shared memory would pass the emulation by)");
  }
  return true;
}

void RequireTopicProfiles(const std::vector<std::string>& topics, const std::string& file) {
  namespace xml = eprosima::fastrtps::xmlparser;
  for (const std::string& t : topics) {
    eprosima::fastrtps::PublisherAttributes writer;
    eprosima::fastrtps::SubscriberAttributes reader;
    const bool has_writer =
        xml::XMLProfileManager::fillPublisherAttributes(t, writer, false) == xml::XMLP_ret::XML_OK;
    const bool has_reader =
        xml::XMLProfileManager::fillSubscriberAttributes(t, reader, false) == xml::XMLP_ret::XML_OK;
    if (!has_writer || !has_reader) {
      throw InputError(file + ": no " + (has_writer ? "data_reader" : "data_writer") +
                       " profile '" + t +
                       "' (each topic needs a data_writer and a data_reader "
                       "profile named as the topic)");
    }
  }
}

namespace {

// The security properties join the profile's QoS here, in code, rather than in a profile:
// they name one identity's files, while a profile is shared by every process of a host.
void AddSecurity(const std::string& name, const SecureIdentity& security,
                 dds::DomainParticipantQos& qos) {
  const SecurityFiles files =
      SecurityFilesOf(security.dir, security.identity.empty() ? name : security.identity);
  CheckSecurityFiles(files);
  for (auto& [property, value] : SecurityProperties(files)) {
    qos.properties().properties().emplace_back(property, value);
  }
}

}  // namespace

Participant::Participant(const std::string& name, int domain_id,
                         const std::vector<std::string>& profile_files,
                         std::shared_ptr<LinkEmulation> links, const SecureIdentity& security,
                         dds::DomainParticipantListener* listener)
    : name_(name), links_(links) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos = ParticipantQos(profile_files, security.enabled());
  qos.name(name);
  if (links) {
    for (auto& transport : qos.transport().user_transports) {
      if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPTransportDescriptor>(transport)) {
        transport = WithLinkEmulation(transport, links);
      }
    }
  }
  if (security.enabled()) AddSecurity(name, security, qos);
  participant_ = factory->create_participant(domain_id, qos, listener, dds::StatusMask::none());
  if (participant_ == nullptr && security.enabled()) {
    throw InputError(
        name + ": Fast DDS refused the security files of " + security.dir +
        " (its message above says which; e.g. permissions that grant another subject)");
  }
  if (participant_ == nullptr)
    throw std::runtime_error(name + ": could not create the participant");
  if (security.enabled()) {
    spdlog::info("{}: DDS Security on, as identity '{}' of {}", name,
                 security.identity.empty() ? name : security.identity, security.dir);
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error(name + ": could not create the publisher and subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::FindOrCreateTopic(const std::string& name, dds::TypeSupport type) {
  const auto found = topics_.find(name);
  if (found != topics_.end()) return found->second;
  if (participant_->find_type(type.get_type_name()).empty()) type.register_type(participant_);
  dds::Topic* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error(name_ + ": could not create topic " + name);
  topics_.emplace(name, t);
  return t;
}

dds::DataWriter* Participant::CreateWriter(dds::Topic* topic, const std::string& profile) {
  dds::DataWriter* w = publisher_->create_datawriter_with_profile(topic, profile);
  if (w == nullptr) {
    throw std::runtime_error(name_ + ": no writer for " + topic->get_name() + " with profile '" +
                             profile + "' (is it in the loaded XML profiles?)");
  }
  return w;
}

dds::DataReader* Participant::CreateReader(dds::Topic* topic, const std::string& profile) {
  dds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(name_ + ": no data_reader profile '" + profile +
                             "' in the loaded XML profiles");
  }
  // Emulated links must see every sample in the transport (none by data sharing) and know
  // the PMU writers from the start.
  if (links_) qos.data_sharing().off();
  const bool pmu = links_ && topic::IsPmu(topic->get_name());
  dds::DataReader* r = subscriber_->create_datareader(
      topic, qos, pmu ? links_.get() : nullptr,
      pmu ? dds::StatusMask::subscription_matched() : dds::StatusMask::none());
  if (r == nullptr) {
    throw std::runtime_error(name_ + ": no reader for " + topic->get_name() + " with profile '" +
                             profile + "' (is it in the loaded XML profiles?)");
  }
  return r;
}

long Participant::PeakRssKib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

DataWaiter::DataWaiter() { wait_set_.attach_condition(StopCondition()); }

DataWaiter::~DataWaiter() { wait_set_.detach_condition(StopCondition()); }

void DataWaiter::Attach(dds::DataReader* reader) {
  dds::StatusCondition& condition = reader->get_statuscondition();
  condition.set_enabled_statuses(dds::StatusMask::data_available());
  wait_set_.attach_condition(condition);
}

bool DataWaiter::Wait(std::chrono::microseconds timeout) {
  dds::ConditionSeq active;
  const auto us = timeout.count();
  const eprosima::fastrtps::Duration_t duration(static_cast<int32_t>(us / 1000000),
                                                static_cast<uint32_t>((us % 1000000) * 1000));
  return wait_set_.wait(active, duration) == ReturnCode_t::RETCODE_OK;
}

void ThrowWriteFailed(const std::string& topic) {
  throw std::runtime_error("writing to " + topic + " failed");
}

HistoryRelease::HistoryRelease(dds::DataWriter& writer)
    : writer_(&writer),
      applies_(writer.get_qos().reliability().kind == dds::RELIABLE_RELIABILITY_QOS &&
               (writer.get_qos().durability().kind == dds::VOLATILE_DURABILITY_QOS ||
                !writer.get_type()->m_isGetKeyDefined)) {}

void HistoryRelease::BeforeWrite() {
  if (!applies_) return;
  dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  // Both counts: a reader that left and one that joined between two writes leave the
  // current count as it was.
  if (status.total_count != total_readers_ || status.current_count != readers_) {
    release_pending_ = true;
  }
  total_readers_ = status.total_count;
  readers_ = status.current_count;
  if (!release_pending_ || writer_->wait_for_acknowledgments(
                               eprosima::fastrtps::Duration_t(0, 0)) != ReturnCode_t::RETCODE_OK) {
    return;
  }
  std::size_t removed = 0;
  writer_->clear_history(&removed);
  release_pending_ = false;
  if (removed > 0) {
    spdlog::info("{}: readers changed; cleared {} acknowledged samples from the writer's history",
                 writer_->get_topic()->get_name(), removed);
  }
}

void AwaitDeliveryOf(dds::DataWriter& writer, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  dds::PublicationMatchedStatus status;
  while (writer.get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK &&
         status.current_count == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::max(deadline - std::chrono::steady_clock::now(), std::chrono::steady_clock::duration{}));
  writer.wait_for_acknowledgments(
      eprosima::fastrtps::Duration_t(static_cast<int32_t>(left.count() / 1000000000),
                                     static_cast<uint32_t>(left.count() % 1000000000)));
}

}  // namespace wadc::comm
