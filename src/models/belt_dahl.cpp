// The belt model with dahl friction: every algorithm instantiated for it (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/dahl.hpp"

namespace stickslip::models {
Model make_belt_dahl() { return make_model<Belt<Dahl>>(); }
}  // namespace stickslip::models
