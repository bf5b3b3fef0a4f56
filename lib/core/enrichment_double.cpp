// The evaluation chain of enrichment.hpp (evaluate, evaluate_core) for the
// double engine, compiled once for the whole library (see the end of enrichment.hpp).
#include "core/enrichment.hpp"

namespace enrich {
ENRICH_EVALUATE_INSTANCES(template, double)
ENRICH_EVALUATE_ENGINE_INSTANCE(template, double)
}  // namespace enrich
