#include <atomic>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "clearance/transport/detail/endpoint_core.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "endpoint_status.hpp"
#include "participant_impl.hpp"

namespace clearance::transport::detail {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

class WriterListener : public dds::DataWriterListener {
 public:
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched.set(s.current_count);
    total.store(s.total_count);
  }
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    counts.incompatible_qos = static_cast<std::uint64_t>(s.total_count);
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& s) override {
    counts.deadlines_missed = static_cast<std::uint64_t>(s.total_count);
  }

  MatchCount matched;
  std::atomic<int> total{0};  ///< matches ever made (PublicationMatchedStatus::total_count)
  EventCounts counts;
};

}  // namespace

struct WriterCore::Impl {
  Impl(ParticipantImpl& p, std::string topic) : participant(p), topic_name(std::move(topic)) {}
  ParticipantImpl& participant;
  std::string topic_name;
  WriterListener listener;  // declared before the writer: it must outlive it
  dds::DataWriter* writer = nullptr;
};

WriterCore::WriterCore(Participant& participant, NewTopicDataType new_type,
                       const std::string& topic, const std::string& profile)
    : impl_(std::make_unique<Impl>(*participant.impl_, topic)) {
  auto& p = impl_->participant;
  dds::Topic* dds_topic = p.topic(topic, new_type);
  impl_->writer = p.publisher->create_datawriter_with_profile(dds_topic, profile, &impl_->listener,
                                                              dds::StatusMask::all());
  if (!impl_->writer)
    throw StartupError("no data writer for topic " + topic + " from " + p.describeProfile(profile) +
                       ": the file lacks the profile or Fast DDS refused its QoS");
  // Enabled only now that the listener is attached: no match goes uncounted.
  if (impl_->writer->enable() != ReturnCode_t::RETCODE_OK) {
    p.publisher->delete_datawriter(impl_->writer);
    throw StartupError("Fast DDS would not enable the data writer of topic " + topic + " (" +
                       p.describeProfile(profile) + ")");
  }
  p.endpointCreated();
}

WriterCore::~WriterCore() {
  impl_->writer->set_listener(nullptr);
  impl_->participant.publisher->delete_datawriter(impl_->writer);
  impl_->participant.endpointDeleted();
}

bool WriterCore::write(const void* sample) {
  // Fast DDS only reads the sample; its API predates const.
  return impl_->writer->write(const_cast<void*>(sample));
}

bool WriterCore::dispose(const void* sample) {
  return impl_->writer->dispose(const_cast<void*>(sample), dds::HANDLE_NIL) ==
         ReturnCode_t::RETCODE_OK;
}

bool WriterCore::waitForAcknowledgments(std::chrono::nanoseconds timeout) {
  const auto ns = timeout.count();
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                         static_cast<std::uint32_t>(ns % 1000000000));
  return impl_->writer->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
}

int WriterCore::matched() const {
  return impl_->listener.matched.get();
}

int WriterCore::matchedTotal() const {
  return impl_->listener.total.load();
}

bool WriterCore::waitForMatch(int count, std::chrono::nanoseconds timeout) const {
  return impl_->listener.matched.waitFor(count, timeout);
}

std::uint64_t WriterCore::incompatibleQos() const {
  return impl_->listener.counts.incompatible_qos;
}

std::uint64_t WriterCore::deadlinesMissed() const {
  return impl_->listener.counts.deadlines_missed;
}

const std::string& WriterCore::topic() const {
  return impl_->topic_name;
}

}  // namespace clearance::transport::detail
