// The belt model with elastoplastic friction: every algorithm instantiated for it (model/model_impl.hpp).
#include "factories.hpp"
#include "stickslip/model/model_impl.hpp"
#include "stickslip/models/belt.hpp"
#include "stickslip/models/elastoplastic.hpp"

namespace stickslip::models {
Model make_belt_elastoplastic() { return make_model<Belt<ElastoPlastic>>(); }
}  // namespace stickslip::models
