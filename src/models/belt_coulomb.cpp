// The belt model with coulomb friction (set-valued, sticking contacts): every algorithm
// instantiated for it (model/model_impl.hpp), the integrator in contact modes.
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/coulomb.hpp"

namespace stickslip::models {
Model make_belt_coulomb() { return make_model<Belt<Coulomb>>(); }
}  // namespace stickslip::models
