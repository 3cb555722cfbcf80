#pragma once
// Overloaded{lambda...}: one visitor from several lambdas, for std::visit over a variant, one lambda per
// alternative (the compiler then says which alternative a visit forgot).

namespace blendmap::core {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace blendmap::core
