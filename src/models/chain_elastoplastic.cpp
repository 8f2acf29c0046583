// The belt_chain model with elastoplastic friction: every algorithm instantiated for it
// (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/elastoplastic.hpp"

namespace stickslip::models {
Model make_chain_elastoplastic(int blocks) { return make_model<BeltChain<ElastoPlastic>>(blocks); }
}  // namespace stickslip::models
