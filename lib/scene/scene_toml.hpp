// A scene and the tables of another reader from one parse of the TOML text:
// `enrich converge` and `enrich solve` read [converge], [problem] and [solve]
// from the same document as the scene, through the same TomlReader, so every
// error names `file: table.key = literal` the same way.
#pragma once

#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

#include <toml++/toml.h>

#include <string>

namespace enrich {

/// The TOML document; a syntax error is BadInput("origin:line:column", "(TOML)", why).
toml::table parse_toml(const std::string& text, const std::string& origin);

/// The scene of a parsed document (parse_scene reads text through this).
SceneSpec parse_scene(const TomlReader& in, const SceneOptions& options = {});

}  // namespace enrich
