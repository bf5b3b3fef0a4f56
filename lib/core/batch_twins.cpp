// The fast twins: batch_kernel.hpp for MPFR (at the caller's precision) and
// exact rationals, in their own translation unit (they compile slowly).
#include "core/batch_kernel.hpp"

namespace enrich::core {
template class BatchEvaluatorOf<Mpfr>;
template class BatchEvaluatorOf<Rational>;
}  // namespace enrich::core
