// The belt_chain model with dahl friction: every algorithm instantiated for it
// (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/dahl.hpp"

namespace stickslip::models {
Model make_chain_dahl(int blocks) { return make_model<BeltChain<Dahl>>(blocks); }
}  // namespace stickslip::models
