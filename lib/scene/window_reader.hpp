// The window of a scene: `TABLE.window` (the family's name) and its
// parameters in [window], for the 1D scenes ([particles]) and the point
// clouds ([cloud]) alike.
#pragma once

#include "model/window.hpp"
#include "scene/toml_reader.hpp"

#include <string>

namespace enrich {

/// Throws BadInput naming "TABLE.window" or "window.KEY" and the value.
Window read_window(const TomlReader& in, const std::string& table);

}  // namespace enrich
