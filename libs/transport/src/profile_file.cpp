#include "profile_file.hpp"

#include <tinyxml2.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstring>
#include <filesystem>
#include <mutex>

#include "clearance/transport/error.hpp"

namespace clearance::transport::detail {
namespace {

namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

/// Fast DDS keeps every profile it loads in one registry per process and, on a second file
/// defining the same names, logs an error per profile but keeps the first file's and reports
/// success. A process therefore uses one file; this is it.
std::mutex g_mutex;
std::string g_loaded_file;

bool hasParticipantProfile(const tinyxml2::XMLElement* profiles, const std::string& name) {
  for (auto* p = profiles->FirstChildElement("participant"); p;
       p = p->NextSiblingElement("participant"))
    if (const char* n = p->Attribute("profile_name"); n && name == n) return true;
  return false;
}

/// Checks in the file itself, not in Fast DDS's registry, which may hold another file's profiles.
void checkFile(const std::string& path, const std::string& participant_profile) {
  const std::string expected =
      "; expected Fast DDS XML profiles with participant profile " + participant_profile;
  if (!fs::is_regular_file(path))
    throw StartupError("QoS profile file " + path + ": no such file" + expected);
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw StartupError("QoS profile file " + path + ":" + std::to_string(doc.ErrorLineNum()) +
                       ": not well-formed XML (" + doc.ErrorStr() + ")" + expected);
  // Fast DDS takes <dds><profiles>...</profiles></dds> or <profiles> at the top.
  const tinyxml2::XMLElement* root = doc.RootElement();
  const tinyxml2::XMLElement* profiles =
      root && std::strcmp(root->Name(), "profiles") == 0
          ? root
          : (root ? root->FirstChildElement("profiles") : nullptr);
  if (!profiles || !hasParticipantProfile(profiles, participant_profile))
    throw StartupError("QoS profile file " + path + " has no participant profile " +
                       participant_profile);
}

}  // namespace

void loadProfileFile(const std::string& path, const std::string& participant_profile) {
  checkFile(path, participant_profile);
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_loaded_file.empty()) {
    if (g_loaded_file == path) return;
    throw StartupError("QoS profile file " + path + ": this process already uses " + g_loaded_file +
                       " (Fast DDS would keep that file's profile " + participant_profile +
                       " and the others of the same names)");
  }
  if (eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(
          path) != ReturnCode_t::RETCODE_OK)
    throw StartupError("QoS profile file " + path + ": Fast DDS refused it (its log above says " +
                       "why); profile " + participant_profile + " not loaded");
  g_loaded_file = path;
}

}  // namespace clearance::transport::detail
