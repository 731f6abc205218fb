// Helpers shared by the X tests: reading files, parsing with diagnostics.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "asekit/core/file.h"
#include "asekit/x/parser.h"
#include "test_paths.h"

namespace asekit::test {

inline std::string read_all(const std::string& path) {
  FileBytes b;
  std::string err;
  if (!b.open(path, &err)) return {};
  return std::string(b.view());
}

struct Parsed {
  x::Document doc;
  Diagnostics diags;
};

inline Parsed parse_x(std::string_view bytes, const std::string& name = "mem.x") {
  Parsed p{{}, Diagnostics(name)};
  p.doc = x::parse(bytes, p.diags);
  return p;
}

inline std::string diag_text(const Diagnostics& d) {
  std::string s;
  for (const auto& e : d.entries()) s += format(e) + "\n";
  return s;
}

}  // namespace asekit::test
