#pragma once

#include <string>

namespace clearance::transport::detail {

/// Makes `path` (absolute) this process's QoS profile file, loaded into Fast DDS. Throws
/// StartupError when the file is missing, is not well-formed XML, has no participant profile
/// `participant_profile`, Fast DDS refuses it, or another file was loaded before.
void loadProfileFile(const std::string& path, const std::string& participant_profile);

}  // namespace clearance::transport::detail
