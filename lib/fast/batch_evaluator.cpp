// The double batch path: batch_kernel.hpp instantiated for double.
#include "fast/batch_kernel.hpp"

namespace enrich::fast {
template class BatchEvaluatorOf<double>;
}  // namespace enrich::fast
