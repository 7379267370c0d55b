/// Writes the wire seed corpus: every sample of fuzz/wire_samples.h serialized as a DataWriter
/// sends it, one file per sample (<type>_<name>.cdr), into the folder given.
///   otaform_fuzz_wire_seeds DIR

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz/wire_samples.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  int written = 0;
  otaform::fuzz::for_each_message_type([&](auto none) {
    using Msg = decltype(none);
    const std::string type(otaform::idl::topic_name(Msg::kTopic));
    for (const auto& [name, msg] : otaform::fuzz::sample_messages<Msg>()) {
      const auto bytes = otaform::fuzz::serialize_message(msg);
      std::string file = type + "_" + name + ".cdr";
      for (char& c : file) c = (c == '/') ? '_' : c;
      std::ofstream(dir / file, std::ios::binary)
          .write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
      ++written;
    }
  });
  std::printf("wrote %d wire seeds to %s\n", written, dir.c_str());
  return 0;
}
