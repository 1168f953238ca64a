#pragma once

#include <memory>
#include <optional>
#include <string>

#include "clearance/config/deployment.hpp"

namespace clearance::transport {

namespace detail {
struct ParticipantImpl;
class WriterCore;
class ReaderCore;
}  // namespace detail

/// The process's DDS participant: one per process (Fast DDS's profile registry is per process, so
/// a process loads one profile file). Owns the publisher, the subscriber and the topics its
/// writers and readers use; those writers and readers must be destroyed before it.
class Participant {
 public:
  /// The participant profile every profile file provides.
  static constexpr const char* kProfile = "clearance_participant";

  /// Loads the Fast DDS XML profile file `qos_profiles` and joins DDS domain `domain` with the
  /// participant profile kProfile, under `name` (what discovery tools show). Throws StartupError
  /// naming the file and the profile when the file is missing, Fast DDS refuses it, it lacks the
  /// profile, or the participant cannot be created.
  Participant(const std::string& qos_profiles, int domain, const std::string& name);
  /// From a deployment's dds: section and a service's --domain option (config::effectiveDomain;
  /// its ConfigError passes through).
  Participant(const config::DdsConfig& dds, std::optional<int> cli_domain, const std::string& name);
  /// Deletes the topics, the publisher, the subscriber and the participant, in that order.
  ~Participant();

  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain() const;
  const std::string& name() const;
  /// The profile file, as an absolute path.
  const std::string& qosProfiles() const;

 private:
  friend class detail::WriterCore;
  friend class detail::ReaderCore;
  std::unique_ptr<detail::ParticipantImpl> impl_;
};

}  // namespace clearance::transport
