// The constructors of the library's models, one translation unit each (every one instantiates
// all algorithms for its model type: model/model_impl.hpp), used by the registry.
#pragma once

#include "stickslip/model/parameters.hpp"

namespace stickslip::models {
Model make_belt_lugre();
Model make_belt_lugre_vd();
Model make_belt_dahl();
Model make_belt_elastoplastic();
Model make_belt_coulomb();
Model make_chain_lugre(int blocks);
Model make_chain_lugre_vd(int blocks);
Model make_chain_dahl(int blocks);
Model make_chain_elastoplastic(int blocks);
Model make_chain_coulomb(int blocks);
}  // namespace stickslip::models
