// The point evaluator (evaluator.hpp) for the Mpfr engine, compiled once for
// the whole library (see the end of evaluator.hpp).
#include "core/evaluator.hpp"

namespace enrich {
template class Evaluator<Mpfr>;
}  // namespace enrich
