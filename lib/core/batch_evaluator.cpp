// The hardware batch paths: batch_kernel.hpp instantiated for double and
// long double, and for float128, the engine's last widening step (evaluate()).
#include "core/batch_kernel.hpp"

namespace enrich::core {
template class BatchEvaluatorOf<double>;
template class BatchEvaluatorOf<long double>;
template class BatchEvaluatorOf<Quad>;
}  // namespace enrich::core
