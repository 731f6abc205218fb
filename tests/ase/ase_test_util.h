// Helpers shared by the ASE parser tests.
#pragma once

#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "asekit/ase/parser.h"
#include "asekit/core/diagnostics.h"

namespace asekit::test {

inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The first diagnostic with `code`, or nullptr.
inline const Diagnostic* find_diag(const Diagnostics& d, std::string_view code) {
  for (const auto& e : d.entries()) {
    if (e.code == code) return &e;
  }
  return nullptr;
}

inline std::size_t count_diag(const Diagnostics& d, std::string_view code) {
  std::size_t n = 0;
  for (const auto& e : d.entries()) n += e.code == code ? 1 : 0;
  return n;
}

inline std::string dump(const Diagnostics& d) {
  std::string s;
  for (const auto& e : d.entries()) s += format(e) + " [" + e.code + "]\n";
  return s;
}

}  // namespace asekit::test
