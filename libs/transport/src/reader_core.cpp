#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <cstring>
#include <limits>

#include "clearance/transport/detail/endpoint_core.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "endpoint_status.hpp"
#include "participant_impl.hpp"

namespace clearance::transport::detail {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

class ReaderListener : public dds::DataReaderListener {
 public:
  explicit ReaderListener(std::function<void()> on_data_available)
      : on_data(std::move(on_data_available)) {}

  void on_data_available(dds::DataReader*) override {
    if (on_data) on_data();
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched.set(s.current_count);
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    counts.incompatible_qos = static_cast<std::uint64_t>(s.total_count);
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const dds::RequestedDeadlineMissedStatus& s) override {
    counts.deadlines_missed = static_cast<std::uint64_t>(s.total_count);
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    counts.samples_lost = static_cast<std::uint64_t>(s.total_count);
  }

  const std::function<void()> on_data;
  MatchCount matched;
  EventCounts counts;
};

eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds timeout) {
  constexpr std::int64_t kMaxSeconds = std::numeric_limits<std::int32_t>::max();
  const auto ns = std::max<std::int64_t>(0, timeout.count());
  return {static_cast<std::int32_t>(std::min(ns / 1000000000, kMaxSeconds)),
          static_cast<std::uint32_t>(ns % 1000000000)};
}

}  // namespace

struct ReaderCore::Impl {
  Impl(ParticipantImpl& p, std::string topic, std::function<void()> on_data)
      : participant(p), topic_name(std::move(topic)), listener(std::move(on_data)) {}
  ParticipantImpl& participant;
  std::string topic_name;
  ReaderListener listener;  // declared before the reader: it must outlive it
  dds::DataReader* reader = nullptr;
  bool last_foreign = false;  // the last taken change came from another participant's writer
  eprosima::fastrtps::rtps::GuidPrefix_t own_prefix;  // this participant's
};

ReaderCore::ReaderCore(Participant& participant, NewTopicDataType new_type,
                       const std::string& topic, const std::string& profile,
                       std::function<void()> on_data)
    : impl_(std::make_unique<Impl>(*participant.impl_, topic, std::move(on_data))) {
  auto& p = impl_->participant;
  impl_->own_prefix = p.participant->guid().guidPrefix;
  dds::Topic* dds_topic = p.topic(topic, new_type);
  impl_->reader = p.subscriber->create_datareader_with_profile(dds_topic, profile, &impl_->listener,
                                                               dds::StatusMask::all());
  if (!impl_->reader)
    throw StartupError("no data reader for topic " + topic + " from " + p.describeProfile(profile) +
                       ": the file lacks the profile or Fast DDS refused its QoS");
  // Enabled only now that the listener is attached and this object is complete: neither a match
  // nor data goes unnoticed, and the data callback never sees a half-built reader.
  if (impl_->reader->enable() != ReturnCode_t::RETCODE_OK) {
    p.subscriber->delete_datareader(impl_->reader);
    throw StartupError("Fast DDS would not enable the data reader of topic " + topic + " (" +
                       p.describeProfile(profile) + ")");
  }
  p.endpointCreated();
}

ReaderCore::~ReaderCore() {
  impl_->reader->set_listener(nullptr);
  impl_->participant.subscriber->delete_datareader(impl_->reader);
  impl_->participant.endpointDeleted();
}

ReaderCore::Taken ReaderCore::takeNext(void* sample, InstanceKey& instance) {
  dds::SampleInfo info;
  if (impl_->reader->take_next_sample(sample, &info) != ReturnCode_t::RETCODE_OK)
    return Taken::kNothing;
  std::memcpy(instance.data(), info.instance_handle.value, instance.size());
  impl_->last_foreign = info.sample_identity.writer_guid().guidPrefix != impl_->own_prefix;
  if (info.valid_data) return Taken::kData;
  if (info.instance_state == dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) return Taken::kDisposed;
  return Taken::kOtherChange;
}

bool ReaderCore::waitForData(std::chrono::nanoseconds timeout) {
  return impl_->reader->wait_for_unread_message(toDuration(timeout));
}

bool ReaderCore::lastFromOtherParticipant() const {
  return impl_->last_foreign;
}

int ReaderCore::matched() const {
  return impl_->listener.matched.get();
}

bool ReaderCore::waitForMatch(int count, std::chrono::nanoseconds timeout) const {
  return impl_->listener.matched.waitFor(count, timeout);
}

std::uint64_t ReaderCore::incompatibleQos() const {
  return impl_->listener.counts.incompatible_qos;
}

std::uint64_t ReaderCore::deadlinesMissed() const {
  return impl_->listener.counts.deadlines_missed;
}

std::uint64_t ReaderCore::samplesLost() const {
  return impl_->listener.counts.samples_lost;
}

const std::string& ReaderCore::topic() const {
  return impl_->topic_name;
}

}  // namespace clearance::transport::detail
