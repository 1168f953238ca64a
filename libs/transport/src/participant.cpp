#include "clearance/transport/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <filesystem>
#include <iostream>

#include "clearance/transport/error.hpp"
#include "participant_impl.hpp"
#include "profile_file.hpp"

namespace clearance::transport {
namespace dds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

namespace detail {

dds::Topic* ParticipantImpl::topic(const std::string& topic_name, NewTopicDataType new_type) {
  const std::lock_guard<std::mutex> lock(mutex);
  dds::TypeSupport type(new_type());
  const std::string type_name = type.get_type_name();
  if (const auto it = topics.find(topic_name); it != topics.end()) {
    if (it->second->get_type_name() != type_name)
      throw StartupError("topic " + topic_name + " is of type " + it->second->get_type_name() +
                         " in this process, not " + type_name);
    return it->second;
  }
  if (participant->find_type(type_name).empty() &&
      type.register_type(participant) != ReturnCode_t::RETCODE_OK)
    throw StartupError("Fast DDS would not register type " + type_name);
  dds::Topic* created = participant->create_topic(topic_name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!created) throw StartupError("Fast DDS would not create topic " + topic_name);
  topics.emplace(topic_name, created);
  return created;
}

void ParticipantImpl::endpointCreated() {
  const std::lock_guard<std::mutex> lock(mutex);
  ++endpoints;
}

void ParticipantImpl::endpointDeleted() {
  const std::lock_guard<std::mutex> lock(mutex);
  --endpoints;
}

std::string ParticipantImpl::describeProfile(const std::string& profile) const {
  return "profile '" + profile + "' of QoS profile file " + qos_profiles;
}

}  // namespace detail

Participant::Participant(const std::string& qos_profiles, int domain, const std::string& name)
    : impl_(std::make_unique<detail::ParticipantImpl>()) {
  auto& impl = *impl_;
  // Absolute and normalised: one file has one name in messages and in the one-file rule.
  impl.qos_profiles = fs::absolute(qos_profiles).lexically_normal().string();
  impl.domain = domain;
  impl.name = name;
  if (domain < 0 || domain > config::kMaxDomainId)
    throw StartupError("participant '" + name + "': DDS domain " + std::to_string(domain) +
                       " is not in [0, " + std::to_string(config::kMaxDomainId) + "]");
  detail::loadProfileFile(impl.qos_profiles, kProfile);

  auto* factory = dds::DomainParticipantFactory::get_instance();
  // The profile's QoS plus our name: create_participant_with_profile cannot set the name.
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kProfile, qos) != ReturnCode_t::RETCODE_OK)
    throw StartupError("QoS profile file " + impl.qos_profiles + " has no participant profile " +
                       kProfile);
  qos.name(name);
  impl.participant = factory->create_participant(static_cast<dds::DomainId_t>(domain), qos);
  if (!impl.participant)
    throw StartupError("Fast DDS would not create participant '" + name + "' on domain " +
                       std::to_string(domain) + " with " + impl.describeProfile(kProfile) +
                       " (its log above says why)");

  dds::PublisherQos publisher_qos = dds::PUBLISHER_QOS_DEFAULT;
  publisher_qos.entity_factory().autoenable_created_entities = false;
  impl.publisher = impl.participant->create_publisher(publisher_qos);
  dds::SubscriberQos subscriber_qos = dds::SUBSCRIBER_QOS_DEFAULT;
  subscriber_qos.entity_factory().autoenable_created_entities = false;
  impl.subscriber = impl.participant->create_subscriber(subscriber_qos);
  if (!impl.publisher || !impl.subscriber) {
    impl.participant->delete_contained_entities();
    factory->delete_participant(impl.participant);
    throw StartupError("Fast DDS would not create the publisher or subscriber of participant '" +
                       name + "'");
  }
}

Participant::Participant(const config::DdsConfig& dds, std::optional<int> cli_domain,
                         const std::string& name)
    : Participant(config::effectiveQosProfiles(dds), config::effectiveDomain(dds, cli_domain),
                  name) {}

Participant::~Participant() {
  auto& impl = *impl_;
  if (impl.endpoints != 0)
    std::cerr << "clearance::transport: participant '" << impl.name << "' destroyed with "
              << impl.endpoints << " writers or readers alive (destroy them first)\n";
  for (const auto& [topic_name, topic] : impl.topics)
    impl.participant->delete_topic(topic);
  impl.participant->delete_publisher(impl.publisher);
  impl.participant->delete_subscriber(impl.subscriber);
  dds::DomainParticipantFactory::get_instance()->delete_participant(impl.participant);
}

int Participant::domain() const {
  return impl_->domain;
}
const std::string& Participant::name() const {
  return impl_->name;
}
const std::string& Participant::qosProfiles() const {
  return impl_->qos_profiles;
}

}  // namespace clearance::transport
