// The belt model with lugre friction: every algorithm instantiated for it (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre.hpp"

namespace stickslip::models {
Model make_belt_lugre() { return make_model<Belt<LuGre>>(); }
}  // namespace stickslip::models
