#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "clearance/transport/detail/endpoint_core.hpp"
#include "clearance/transport/topics.hpp"

namespace clearance::transport {

/// Publishes Msg on its topic (TopicTraits<Msg>) with a writer profile of the participant's file.
/// write() never throws: the real-time loops call it. With an ASYNCHRONOUS publish mode in the
/// profile (the cyclic topics' writers) Fast DDS's own thread sends and write() allocates nothing
/// on the caller's thread (tested). A SYNCHRONOUS writer sends from the caller's thread and
/// allocates there: about 3 blocks per RobotState over shared memory to another process
/// (SharedMemTransport::copy_to_shared_buffer), 1 to a reader of the same process.
template <class Msg>
class Writer {
 public:
  using Traits = TopicTraits<Msg>;

  /// On rt/clearance/<kName> with profile <kName>_writer. Throws StartupError naming the profile
  /// and file when the file lacks the profile.
  explicit Writer(Participant& participant)
      : Writer(participant, topicName(Traits::kName), writerProfile(Traits::kName)) {}
  /// Another topic name or profile (tests, bridges).
  Writer(Participant& participant, const std::string& topic, const std::string& profile)
      : core_(participant, &Traits::newType, topic, profile) {}

  /// False when Fast DDS refused the sample (e.g. a sequence beyond its IDL bound).
  bool write(const Msg& sample) { return core_.write(&sample); }
  /// Keyed topics: disposes the instance whose key `sample` holds (an obstacle's name); readers
  /// see it as removed.
  bool dispose(const Msg& sample) {
    static_assert(Traits::kKeyed, "dispose() is for keyed topics");
    return core_.dispose(&sample);
  }

  /// Reliable topics: waits until every matched reader acknowledged what was written (a process
  /// that writes and exits, like `clearance pub`); false on timeout.
  bool waitForAcknowledgments(std::chrono::nanoseconds timeout) {
    return core_.waitForAcknowledgments(timeout);
  }
  /// Readers currently matched.
  int matched() const { return core_.matched(); }
  /// Readers ever matched (a reader that left and one that joined count twice).
  int matchedTotal() const { return core_.matchedTotal(); }
  /// Waits until at least `count` readers are matched; false on timeout.
  bool waitForMatch(int count, std::chrono::nanoseconds timeout) const {
    return core_.waitForMatch(count, timeout);
  }
  /// Readers refused for incompatible QoS so far (their profile does not fit this one).
  std::uint64_t incompatibleQos() const { return core_.incompatibleQos(); }
  /// Deadline periods without a write so far (topics with a deadline).
  std::uint64_t deadlinesMissed() const { return core_.deadlinesMissed(); }
  const std::string& topic() const { return core_.topic(); }

 private:
  detail::WriterCore core_;
};

}  // namespace clearance::transport
