// The explicit instantiations of CyclicBorderedSolver (declared extern in its header).
#include "stickslip/bifurcation/cyclic_solver.hpp"

namespace stickslip {

template class CyclicBorderedSolver<2, 2>;
template class CyclicBorderedSolver<3, 2>;
template class CyclicBorderedSolver<4, 2>;

}  // namespace stickslip
