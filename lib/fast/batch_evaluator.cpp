// The hardware batch paths: batch_kernel.hpp instantiated for double and long double.
#include "fast/batch_kernel.hpp"

namespace enrich::fast {
template class BatchEvaluatorOf<double>;
template class BatchEvaluatorOf<long double>;
}  // namespace enrich::fast
