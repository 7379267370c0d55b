#pragma once
/// Trace files the scenario and channel-command targets place next to their inputs, so that an
/// input naming one (e.g. {"coefficients": {"kind": "trace", "file": "trace6.json"}}) reaches the
/// trace replay: trace2.json, trace3.json (n = 2, 3; 4 rounds) and trace6.json (n = 6, 301
/// rounds: the 300 of scenarios/paper.json's first run, and one more).

#include <string>

#include "fuzz/fuzz_target.h"

namespace otaform::fuzz {

/// {"n": n, "rounds": [...]}: diagonal 1, off the diagonal 0.5, 0 (no links), 0.25 in turn.
inline std::string sample_trace_text(int n, int rounds) {
  std::string text = "{\"n\": " + std::to_string(n) + ", \"rounds\": [";
  const char* off[] = {"0.5", "0", "0.25"};
  for (int k = 0; k < rounds; ++k) {
    text += k ? ", {\"xi\": [" : "{\"xi\": [";
    for (int i = 0; i < n; ++i) {
      text += i ? ", [" : "[";
      for (int j = 0; j < n; ++j) text += std::string(j ? ", " : "") + (i == j ? "1" : off[k % 3]);
      text += "]";
    }
    text += "]}";
  }
  return text + "]}";
}

inline void write_sample_traces(const ScratchDir& dir) {
  dir.write("trace2.json", sample_trace_text(2, 4));
  dir.write("trace3.json", sample_trace_text(3, 4));
  dir.write("trace6.json", sample_trace_text(6, 301));
}

}  // namespace otaform::fuzz
