#pragma once
namespace enrich {
inline constexpr const char* version = "0.1.0";
}
