// The constructors of the library's models: one per structure and friction law, each in a
// translation unit of its own that src/CMakeLists.txt generates from structure_model.cpp.in for
// every law of STICKSLIP_FRICTION_LAWS (it compiles what stays per model type:
// model/model_impl.hpp), used by the registry.
#pragma once

#include "stickslip/model/parameters.hpp"

namespace stickslip::models {
/// The model of `Structure` (Belt, BeltChain) with friction law `Law`; `blocks` is the chain's
/// length (a Belt, one block, has no such option and ignores it).
template <template <class> class Structure, class Law>
Model make_structure(int blocks);
}  // namespace stickslip::models
