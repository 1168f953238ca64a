#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "clearance/transport/detail/endpoint_core.hpp"
#include "clearance/transport/topics.hpp"

namespace clearance::transport {

/// What Reader::takeNext found.
enum class Change {
  kNone,      ///< nothing left to take
  kData,      ///< a sample (a new instance or an update, on keyed topics)
  kDisposed,  ///< an instance was disposed (an obstacle removed); the sample is its last data
};

/// Receives Msg from its topic (TopicTraits<Msg>) with a reader profile of the participant's file.
///
/// Taking does not block and goes into a sample the caller owns. Fast DDS deserialises into it
/// with fastcdr, which resize()s each sequence: a flat bounded sequence whose capacity already
/// reaches its bound (reserveToBounds) is filled without allocating, so taking a RobotState or a
/// JointCommand into a reserved sample allocates nothing (tested). Strings are fixed-size
/// (bounded IDL strings) and never allocate. A sequence of structs that hold sequences
/// (ProximityFrame.pairs[].gradient) allocates when its length grows, as new elements start
/// empty.
template <class Msg>
class Reader {
 public:
  using Traits = TopicTraits<Msg>;
  /// Called from Fast DDS's reception thread when samples arrive (also for a disposal). It must
  /// be short and must not block: signal a thread, or take and hand over.
  using DataCallback = std::function<void()>;

  /// On rt/clearance/<kName> with profile <kName>_reader. Throws StartupError naming the profile
  /// and file when the file lacks the profile.
  explicit Reader(Participant& participant, DataCallback on_data = {})
      : Reader(participant, topicName(Traits::kName), readerProfile(Traits::kName),
               std::move(on_data)) {}
  /// Another topic name or profile (tests, bridges).
  Reader(Participant& participant, const std::string& topic, const std::string& profile,
         DataCallback on_data = {})
      : core_(participant, &Traits::newType, topic, profile, std::move(on_data)) {}

  /// Unkeyed topics: takes the oldest sample into `sample`; false when there is none.
  bool take(Msg& sample) {
    static_assert(!Traits::kKeyed, "keyed topics report disposals: use takeNext()");
    detail::InstanceKey instance;
    for (;;) {
      switch (core_.takeNext(&sample, instance)) {
        case Core::Taken::kData:
          return true;
        case Core::Taken::kNothing:
          return false;
        default:
          continue;  // a change without data: nothing to hand over
      }
    }
  }

  /// Any topic: the next change; the changes of one instance come in order, Fast DDS chooses
  /// the order across instances. On keyed topics a disposal comes back as
  /// kDisposed with the instance's last sample (so its key names what was removed). The reader
  /// keeps the last sample of each live instance for that (Fast DDS 2.9 cannot give the key of a
  /// disposed instance): a new instance allocates, an update reuses the stored copy. A disposal
  /// of an instance this reader never delivered is skipped.
  Change takeNext(Msg& sample) {
    detail::InstanceKey instance;
    for (;;) {
      switch (core_.takeNext(&sample, instance)) {
        case Core::Taken::kNothing:
          return Change::kNone;
        case Core::Taken::kData:
          if constexpr (Traits::kKeyed) last_[instance] = sample;
          return Change::kData;
        case Core::Taken::kDisposed:
          if constexpr (Traits::kKeyed) {
            const auto it = last_.find(instance);
            if (it == last_.end()) continue;
            sample = std::move(it->second);
            last_.erase(it);
            return Change::kDisposed;
          }
          continue;
        case Core::Taken::kOtherChange:
          continue;  // e.g. the writers of an instance left: the instance stays
      }
    }
  }

  /// Whether the change takeNext() returned last came from another participant's writer (not
  /// one of this process's own).
  bool lastFromOtherParticipant() const { return core_.lastFromOtherParticipant(); }

  /// Waits until an untaken sample is there; false on timeout.
  bool waitForData(std::chrono::nanoseconds timeout) { return core_.waitForData(timeout); }

  /// Writers currently matched.
  int matched() const { return core_.matched(); }
  /// Waits until at least `count` writers are matched; false on timeout.
  bool waitForMatch(int count, std::chrono::nanoseconds timeout) const {
    return core_.waitForMatch(count, timeout);
  }
  /// Writers refused for incompatible QoS so far.
  std::uint64_t incompatibleQos() const { return core_.incompatibleQos(); }
  /// Deadline periods without a sample so far (topics with a deadline).
  std::uint64_t deadlinesMissed() const { return core_.deadlinesMissed(); }
  /// Samples Fast DDS knows were lost (best-effort topics).
  std::uint64_t samplesLost() const { return core_.samplesLost(); }
  const std::string& topic() const { return core_.topic(); }

 private:
  using Core = detail::ReaderCore;
  std::map<detail::InstanceKey, Msg> last_;  // keyed topics only
  Core core_;  // last: destroyed first, so no callback runs into a half-destroyed reader
};

}  // namespace clearance::transport
