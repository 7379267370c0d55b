#include "output/summary_writer.h"

#include "output/file_io.h"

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
  // Text that came from other processes (issuers of injections) may hold bytes that are not UTF-8:
  // replaced, never a reason to lose the summary.
  write_file_atomically(path(),
                        doc_.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n');
}

}  // namespace otaform::output
