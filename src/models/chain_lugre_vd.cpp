// The belt_chain model with lugre_vd friction: every algorithm instantiated for it
// (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/lugre_vd.hpp"

namespace stickslip::models {
Model make_chain_lugre_vd(int blocks) { return make_model<BeltChain<LuGreVd>>(blocks); }
}  // namespace stickslip::models
