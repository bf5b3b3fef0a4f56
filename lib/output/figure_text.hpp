// A figure of a printed table: three significant digits, or "-" where there is none.
#pragma once

#include <iomanip>
#include <optional>
#include <sstream>
#include <string>

namespace enrich {

inline std::string figure_text(const std::optional<double>& v) {
  if (!v) return "-";
  std::ostringstream os;
  os << std::setprecision(3) << *v;
  return os.str();
}

}  // namespace enrich
