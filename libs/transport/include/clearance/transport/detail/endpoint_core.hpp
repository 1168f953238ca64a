#pragma once
// The untyped halves of Writer<Msg> and Reader<Msg>: everything that touches Fast DDS lives in
// src/, behind these two classes, so that the typed templates stay a few lines each.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace eprosima::fastdds::dds {
class TopicDataType;
}

namespace clearance::transport {
class Participant;
}

namespace clearance::transport::detail {

using NewTopicDataType = eprosima::fastdds::dds::TopicDataType* (*)();

/// A DDS instance handle's bytes: which instance of a keyed topic a sample belongs to.
using InstanceKey = std::array<std::uint8_t, 16>;

class WriterCore {
 public:
  WriterCore(Participant& participant, NewTopicDataType new_type, const std::string& topic,
             const std::string& profile);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  bool write(const void* sample);
  bool dispose(const void* sample);
  bool waitForAcknowledgments(std::chrono::nanoseconds timeout);
  int matched() const;
  int matchedTotal() const;
  bool waitForMatch(int count, std::chrono::nanoseconds timeout) const;
  std::uint64_t incompatibleQos() const;
  std::uint64_t deadlinesMissed() const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class ReaderCore {
 public:
  enum class Taken {
    kNothing,      ///< no sample left
    kData,         ///< a sample, in the caller's object
    kDisposed,     ///< an instance was disposed (the caller's object is untouched)
    kOtherChange,  ///< any other sample without data (an instance's writers left)
  };

  ReaderCore(Participant& participant, NewTopicDataType new_type, const std::string& topic,
             const std::string& profile, std::function<void()> on_data);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Takes the oldest sample into `sample`; `instance` receives its instance's key.
  Taken takeNext(void* sample, InstanceKey& instance);
  /// Whether the change takeNext() took last came from a writer of another participant.
  bool lastFromOtherParticipant() const;
  bool waitForData(std::chrono::nanoseconds timeout);
  int matched() const;
  bool waitForMatch(int count, std::chrono::nanoseconds timeout) const;
  std::uint64_t incompatibleQos() const;
  std::uint64_t deadlinesMissed() const;
  std::uint64_t samplesLost() const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clearance::transport::detail
