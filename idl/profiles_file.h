#pragma once
/// Fast DDS's XML profiles file ($FASTRTPS_DEFAULT_PROFILES_FILE), checked before any
/// participant reads it: Fast DDS loads it silently (a malformed file leaves the defaults with
/// only a line in the process logs) and blocks on a FIFO. runtime::check_profiles_file refuses
/// what this finds, like every other input.

#include <string>

namespace otaform::idl {

/// The variable Fast DDS 2.9 reads its profiles file from.
inline constexpr const char* kProfilesFileVariable = "FASTRTPS_DEFAULT_PROFILES_FILE";

/// "" when the regular file `path` is a profiles file Fast DDS takes; else why not: an XML
/// error with its line ("line 4: XML_ERROR_MISMATCHED_ELEMENT ..."), a root element that is
/// none of Fast DDS's (dds, profiles, types, log, library_settings), or Fast DDS refusing its
/// content.
std::string profiles_xml_error(const std::string& path);

}  // namespace otaform::idl
