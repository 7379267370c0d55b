#pragma once
/// The table of coefficient models: how the coefficient xi_ij in (0, 1] of an active link j -> i
/// is drawn in round k (docs/channels.md). For each model its parameters (the struct, whose member
/// initialisers are the defaults) and its entry ModelTraits<Params>: the scenario file's "kind",
/// its fields, whether it reads positions, and its draw (defined in core/fading.cc). Every draw
/// is a pure function of (seed, round, i, j) (and the positions). Fading power gains g have unit
/// mean and map into (0, 1] as xi = min(1, max(floor, g / saturation)). Adding a model:
/// docs/channels.md ("Adding a fading model").

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/model_table.h"
#include "core/types.h"

namespace otaform::core {

/// Link j -> i in round k, as a draw sees it.
struct LinkDraw {
  std::uint64_t seed = 1;
  int round = 0;
  int i = 0;  ///< receiver
  int j = 0;  ///< transmitter
  /// Every agent's position (only models with kNeedsPositions read them).
  const std::vector<Vec2>* positions = nullptr;
};

/// Entries of drawn coefficient models also have
///   static constexpr bool kNeedsPositions;                   // reads LinkDraw::positions
///   static double draw(const P&, const LinkDraw& link);      // xi of the link, in (0, 1]
/// which core::draw_coefficients calls (a missing definition does not link).

/// xi ~ U(xi_min, 1], i.i.d. per link and round (the paper's).
struct UniformCoefficients {
  double xi_min = 0.0;
};
template <>
struct ModelTraits<UniformCoefficients> {
  static constexpr std::string_view kName = "uniform";
  static constexpr std::array<Param<UniformCoefficients>, 1> kParams{{
      {"xi_min", [](auto& c) { return &c.xi_min; }},
  }};
  static constexpr bool kNeedsPositions = false;
  static double draw(const UniformCoefficients& c, const LinkDraw& link);
};

/// xi ~ U(xi_min, 1] drawn once per link (keyed by round 0), held every round.
struct StaticCoefficients {
  double xi_min = 0.0;
};
template <>
struct ModelTraits<StaticCoefficients> {
  static constexpr std::string_view kName = "static";
  static constexpr std::array<Param<StaticCoefficients>, 1> kParams{{
      {"xi_min", [](auto& c) { return &c.xi_min; }},
  }};
  static constexpr bool kNeedsPositions = false;
  static double draw(const StaticCoefficients& c, const LinkDraw& link);
};

/// g = |h|^2, h ~ CN(0, 1): power gain of unit mean, block fading per round.
struct RayleighCoefficients {
  double saturation = 3.0;  ///< the power gain mapped to xi = 1
  double floor = 1e-3;      ///< smallest xi of an active link
};
template <>
struct ModelTraits<RayleighCoefficients> {
  static constexpr std::string_view kName = "rayleigh";
  static constexpr std::array<Param<RayleighCoefficients>, 2> kParams{{
      {"saturation", [](auto& c) { return &c.saturation; }},
      {"floor", [](auto& c) { return &c.floor; }},
  }};
  static constexpr bool kNeedsPositions = false;
  static double draw(const RayleighCoefficients& c, const LinkDraw& link);
};

/// h = sqrt(K/(K+1)) + CN(0, 1/(K+1)): unit mean power, K = LOS power / scattered power.
struct RicianCoefficients {
  double k_factor = 0.0;  ///< K, required in a file
  double saturation = 3.0;
  double floor = 1e-3;
};
template <>
struct ModelTraits<RicianCoefficients> {
  static constexpr std::string_view kName = "rician";
  static constexpr std::array<Param<RicianCoefficients>, 3> kParams{{
      {"k_factor", [](auto& c) { return &c.k_factor; }, Presence::kRequired},
      {"saturation", [](auto& c) { return &c.saturation; }},
      {"floor", [](auto& c) { return &c.floor; }},
  }};
  static constexpr bool kNeedsPositions = false;
  static double draw(const RicianCoefficients& c, const LinkDraw& link);
};

/// g = (d0 / max(d, d0))^eta 10^(X/10), X ~ N(0, sigma^2) dB per link and round, d = ||p_i - p_j||
/// of the actual positions; xi = min(1, max(floor, g)).
struct PathLossCoefficients {
  double exponent = 3.0;            ///< eta
  double reference_distance = 1.0;  ///< d0 > 0
  double shadowing_db = 4.0;        ///< sigma, dB
  double floor = 1e-3;
};
template <>
struct ModelTraits<PathLossCoefficients> {
  static constexpr std::string_view kName = "path_loss";
  static constexpr std::array<Param<PathLossCoefficients>, 4> kParams{{
      {"exponent", [](auto& c) { return &c.exponent; }},
      {"reference_distance", [](auto& c) { return &c.reference_distance; }},
      {"shadowing_db", [](auto& c) { return &c.shadowing_db; }},
      {"floor", [](auto& c) { return &c.floor; }},
  }};
  static constexpr bool kNeedsPositions = true;
  static double draw(const PathLossCoefficients& c, const LinkDraw& link);
};

/// xi[i][j] per round: coefficient from transmitter j to receiver i (0 = no link). A round may
/// also carry its half-duplex groups (n indices: they set that round's assignment) and the total
/// noise added to each receiver's sums (n x kSlots: it replaces the drawn noise), so that a run
/// replays exactly and an independent implementation can check it (docs/channels.md).
struct CoefficientTrace {
  int n = 0;
  std::vector<Matrix> rounds;
  std::vector<std::vector<int>> groups;  ///< per round (empty: not given); empty: none given
  std::vector<Matrix> noise;             ///< per round (0 x 0: not given); empty: none given
  const std::vector<int>* groups_of(int round) const {
    const auto k = static_cast<std::size_t>(round);
    return k < groups.size() && !groups[k].empty() ? &groups[k] : nullptr;
  }
  const Matrix* noise_of(int round) const {
    const auto k = static_cast<std::size_t>(round);
    return k < noise.size() && noise[k].size() != 0 ? &noise[k] : nullptr;
  }
};

/// A recorded trace, replayed: round k's matrix is the graph and the coefficients at once. The
/// one special model: its parameter is a file (resolved relative to the scenario file and loaded
/// by config/), so its entry has no kParams and config/ and core/ treat it by name.
struct TraceCoefficients {
  std::string path;                               ///< the file, as resolved
  std::shared_ptr<const CoefficientTrace> trace;  ///< its contents
};
template <>
struct ModelTraits<TraceCoefficients> {
  static constexpr std::string_view kName = "trace";
  static constexpr const char* kFileField = "file";
  static constexpr bool kNeedsPositions = false;
};
inline bool same_params(const TraceCoefficients& a, const TraceCoefficients& b) {
  return a.path == b.path && a.trace == b.trace;
}

/// One alternative per entry above; the order is the schema's enum order. The default, uniform
/// with xi_min = 0, is the paper's.
using CoefficientSpec = std::variant<UniformCoefficients, StaticCoefficients, RayleighCoefficients,
                                     RicianCoefficients, PathLossCoefficients, TraceCoefficients>;
static_assert(model_names<CoefficientSpec>().size() == std::variant_size_v<CoefficientSpec>);

/// Does drawing `spec` read the agents' positions?
inline bool needs_positions(const CoefficientSpec& spec) {
  return std::visit(
      [](const auto& c) { return ModelTraits<std::decay_t<decltype(c)>>::kNeedsPositions; }, spec);
}

}  // namespace otaform::core
