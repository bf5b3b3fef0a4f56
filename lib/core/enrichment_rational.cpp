// The evaluation chain of enrichment.hpp (evaluate, evaluate_core) for the
// Rational engine, compiled once for the whole library (see the end of enrichment.hpp).
#include "core/enrichment.hpp"

namespace enrich {
ENRICH_EVALUATE_INSTANCES(template, Rational)
}  // namespace enrich
