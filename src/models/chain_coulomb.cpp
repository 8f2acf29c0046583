// The belt_chain model with coulomb friction (set-valued, sticking contacts): every algorithm
// instantiated for it (model/model_impl.hpp), the integrator in contact modes.
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt_chain.hpp"
#include "stickslip/models/coulomb.hpp"

namespace stickslip::models {
Model make_chain_coulomb(int blocks) { return make_model<BeltChain<Coulomb>>(blocks); }
}  // namespace stickslip::models
