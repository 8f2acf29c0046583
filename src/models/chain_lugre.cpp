// The belt_chain model with lugre friction: every algorithm instantiated for it
// (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/lugre.hpp"

namespace stickslip::models {
Model make_chain_lugre(int blocks) { return make_model<BeltChain<LuGre>>(blocks); }
}  // namespace stickslip::models
