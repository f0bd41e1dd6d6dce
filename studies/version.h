#pragma once
namespace fesarm {
inline constexpr const char* kVersion = "0.1.0";
}
