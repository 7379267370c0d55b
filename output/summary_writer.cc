#include "output/summary_writer.h"

#include <fstream>
#include <stdexcept>

namespace otaform::output {

SummaryWriter::SummaryWriter(std::filesystem::path out_dir, nlohmann::json header)
    : out_dir_(std::move(out_dir)), doc_(std::move(header)) {
  doc_["runs"] = nlohmann::json::array();
  std::filesystem::create_directories(out_dir_);
  write();
}

void SummaryWriter::add_run(nlohmann::json run) {
  doc_["runs"].push_back(std::move(run));
  write();
}

void SummaryWriter::set(const std::string& key, nlohmann::json value) {
  doc_[key] = std::move(value);
  write();
}

void SummaryWriter::write() const {
  const std::filesystem::path tmp = path().string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
    f << doc_.dump(2) << '\n';
  }
  std::filesystem::rename(tmp, path());
}

}  // namespace otaform::output
