// The point evaluator (evaluator.hpp) for the long double engine, compiled once for
// the whole library (see the end of evaluator.hpp).
#include "core/evaluator.hpp"

namespace enrich {
template class Evaluator<long double>;
template class Evaluator<Quad>;  // the last widening step
}  // namespace enrich
