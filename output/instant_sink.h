#pragma once
/// Where a run's instants go as they are produced: RunRecorder (the output directory's files) or
/// a recording in memory (the Python module's arrays, python/otaform_module.cc).

#include "output/run_record.h"

namespace otaform::output {

class InstantSink {
 public:
  virtual ~InstantSink() = default;
  /// Instant k of the run, in order k = 0..K (the final one has no weights: no round follows).
  virtual void record(const InstantRecord& instant) = 0;
};

}  // namespace otaform::output
