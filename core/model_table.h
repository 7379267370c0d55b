#pragma once
/// The machinery of the model tables (core/dynamics_models.h, core/coefficient_models.h). Each
/// model -- a platform's dynamics or a coefficient model -- has one entry, ModelTraits<Params>,
/// that names it and lists its parameters; config/ resolves, writes back and names models from
/// the entries alone and same_system compares them through them, so a model is described once.
///
/// An entry is a specialisation
///   template <> struct ModelTraits<P> {
///     static constexpr std::string_view kName = "...";            // the file's "model" / "kind"
///     static constexpr std::array<Param<P>, N> kParams{{          // every member of P
///         {"x", 0, [](auto& p) { return &p.x; }}, ...}};
///     ...                                                         // how it is built (per family)
///   };
/// The primary template is undefined, so a variant alternative without an entry does not compile,
/// and params_of() checks that kParams covers every member of P. A parameter's default is its
/// value in P{} (tests/config/model_schema_test.cc checks that the schema's defaults agree).

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>
#include <variant>

namespace otaform::core {

template <class P>
struct ModelTraits;

/// Whether a file may leave a parameter out.
enum class Presence {
  kDefaulted,  ///< the default is the value in P{}
  kRequired,   ///< the file must give it (P{}'s value is a placeholder)
};

/// One parameter of a model: the JSON field `name` and the double of P it fills.
template <class P>
struct Param {
  static constexpr int kNoDraw = -1;

  /// A dynamics parameter: `draw` is its per-agent draw index j, RandomStream(seed, kGain, 0, i, j)
  /// (config/agent_resolver.h). `field` is a captureless generic lambda returning the member's
  /// address, [](auto& p) { return &p.x; }, which serves P and const P alike.
  template <class Field>
  constexpr Param(const char* field_name, int draw_index, Field field)
      : name(field_name),
        draw(draw_index),
        presence(Presence::kDefaulted),
        member_(field),
        const_member_(field) {}
  /// A parameter without per-agent draws (coefficient models).
  template <class Field>
  constexpr Param(const char* field_name, Field field, Presence given = Presence::kDefaulted)
      : name(field_name), draw(kNoDraw), presence(given), member_(field), const_member_(field) {}

  const char* name;
  int draw;
  Presence presence;

  constexpr double& ref(P& params) const { return *member_(params); }
  constexpr const double& cref(const P& params) const { return *const_member_(params); }
  /// The default: the value in P{}.
  constexpr double default_value() const { return cref(P{}); }

 private:
  double* (*member_)(P&);
  const double* (*const_member_)(const P&);
};

/// The parameters of P's entry. Checks that they cover every member of P (all doubles), so a
/// member missing from the table -- never read, written back or compared -- does not compile.
template <class P>
constexpr const auto& params_of() {
  constexpr const auto& kParams = ModelTraits<P>::kParams;
  static_assert(sizeof(P) == kParams.size() * sizeof(double),
                "every member of a model's parameters must be a double listed in its kParams");
  return kParams;
}

namespace detail {

template <class P, std::size_t N, std::size_t M, std::size_t... I, std::size_t... J>
constexpr std::array<Param<P>, N + M> join(const std::array<Param<P>, N>& a,
                                           const std::array<Param<P>, M>& b,
                                           std::index_sequence<I...>, std::index_sequence<J...>) {
  return {{a[I]..., b[J]...}};
}

template <class... Ps>
constexpr std::array<std::string_view, sizeof...(Ps)> names(const std::variant<Ps...>*) {
  return {{ModelTraits<Ps>::kName...}};
}

template <class Variant, std::size_t... I>
std::optional<Variant> named(std::string_view name, std::index_sequence<I...>) {
  std::optional<Variant> out;
  const auto take = [&](auto index) {
    constexpr std::size_t kIndex = decltype(index)::value;
    if (name != ModelTraits<std::variant_alternative_t<kIndex, Variant>>::kName) return false;
    out.emplace(std::in_place_index<kIndex>);
    return true;
  };
  (take(std::integral_constant<std::size_t, I>()) || ...);
  return out;
}

template <class Variant, class F, std::size_t... I>
void for_each(F& f, std::index_sequence<I...>) {
  (f(std::variant_alternative_t<I, Variant>{}), ...);
}

}  // namespace detail

/// a's parameters, then b's: for entries that share parameters (the headway law).
template <class P, std::size_t N, std::size_t M>
constexpr std::array<Param<P>, N + M> join(const std::array<Param<P>, N>& a,
                                           const std::array<Param<P>, M>& b) {
  return detail::join(a, b, std::make_index_sequence<N>(), std::make_index_sequence<M>());
}

/// The names of the models of `Variant` (a std::variant of model parameters), in its order.
template <class Variant>
constexpr auto model_names() {
  return detail::names(static_cast<const Variant*>(nullptr));
}

/// The name of the model `spec` holds.
template <class Variant>
constexpr std::string_view model_name(const Variant& spec) {
  return model_names<Variant>()[spec.index()];
}

/// The model called `name` with its default parameters; nullopt when no entry has that name.
template <class Variant>
std::optional<Variant> default_model(std::string_view name) {
  return detail::named<Variant>(name, std::make_index_sequence<std::variant_size_v<Variant>>());
}

/// Calls f(P{}) for each alternative P of `Variant`, in order.
template <class Variant, class F>
void for_each_model(F&& f) {
  detail::for_each<Variant>(f, std::make_index_sequence<std::variant_size_v<Variant>>());
}

/// Equal parameters, compared through the table (a model with more than doubles, like a trace,
/// has its own overload next to its entry).
template <class P>
bool same_params(const P& a, const P& b) {
  for (const auto& param : params_of<P>()) {
    if (param.cref(a) != param.cref(b)) return false;
  }
  return true;
}

/// The same model with the same parameters.
template <class Variant>
bool same_model(const Variant& a, const Variant& b) {
  if (a.index() != b.index()) return false;
  return std::visit(
      [&b](const auto& x) { return same_params(x, std::get<std::decay_t<decltype(x)>>(b)); }, a);
}

}  // namespace otaform::core
