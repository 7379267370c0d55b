#pragma once
/// std::visit helper: Overloaded{[](const A&) {...}, [](const B&) {...}} visits each alternative.

namespace otaform::core {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace otaform::core
