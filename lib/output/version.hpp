// The tool's version, as every report, golden file and the Python module
// record it (CMakeLists.txt's project version).
#pragma once
namespace enrich {
inline constexpr const char* version = "0.1.0";
}
