// The hardware batch paths: batch_kernel.hpp instantiated for double and long double.
#include "fast/batch_kernel.hpp"
#include "scene.hpp"

namespace enrich::fast {
static_assert(max_consistency == SceneLimits{}.max_consistency, "the batch covers every m a scene may have");
static_assert(max_fe_order == SceneLimits{}.max_order, "the batch covers every p a scene may have");
template class BatchEvaluatorOf<double>;
template class BatchEvaluatorOf<long double>;
}  // namespace enrich::fast
