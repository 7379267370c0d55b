#include "idl/profiles_file.h"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace otaform::idl {

std::string profiles_xml_error(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    return "line " + std::to_string(doc.ErrorLineNum()) + ": " + doc.ErrorStr();
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  constexpr std::array<const char*, 5> kRoots = {"dds", "profiles", "types", "log",
                                                 "library_settings"};
  const bool known = root != nullptr &&
                     std::any_of(kRoots.begin(), kRoots.end(),
                                 [&](const char* r) { return std::strcmp(root->Name(), r) == 0; });
  if (!known) {
    return std::string("root element <") + (root ? root->Name() : "") +
           ">, expected <dds>, <profiles>, <types>, <log> or <library_settings>";
  }
  using eprosima::fastdds::dds::DomainParticipantFactory;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return "Fast DDS refused its content (its log, above, says why)";
  }
  return "";
}

}  // namespace otaform::idl
