// The belt model with lugre_vd friction: every algorithm instantiated for it (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/lugre_vd.hpp"

namespace stickslip::models {
Model make_belt_lugre_vd() { return make_model<Belt<LuGreVd>>(); }
}  // namespace stickslip::models
