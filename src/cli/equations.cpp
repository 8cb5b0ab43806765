// exosim — `exosim equations` (equations.hpp): the options, the system printed, and the
// output; its parts are listed in equations_internal.hpp.
#include "equations.hpp"

#include <cstdlib>
#include <utility>

#include <exodyn/inputs.hpp>

#include "equations_internal.hpp"

namespace exosim {

bool parseEquationsFormat(const std::string& name, EquationsFormat* format) {
  static const std::pair<const char*, EquationsFormat> names[] = {{"text", EquationsFormat::Text},
                                                                  {"latex", EquationsFormat::Latex},
                                                                  {"markdown", EquationsFormat::Markdown},
                                                                  {"sympy", EquationsFormat::Sympy}};
  for (const auto& [n, f] : names)
    if (name == n) {
      *format = f;
      return true;
    }
  return false;
}

bool parseGravityOption(const std::string& text, SymbolicGravity* gravity, std::string* error) {
  if (text == "vector") {
    gravity->kind = SymbolicGravity::Kind::Vector;
    return true;
  }
  if (text == "none") {
    gravity->kind = SymbolicGravity::Kind::None;
    return true;
  }
  std::string t = text;
  int sign = +1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    sign = t[0] == '-' ? -1 : +1;
    t = t.substr(1);
  }
  if (t.size() == 1 && (t[0] == 'x' || t[0] == 'y' || t[0] == 'z')) {
    gravity->kind = SymbolicGravity::Kind::Axis;
    gravity->axis = t[0] - 'x';
    gravity->sign = sign;
    return true;
  }
  *error = "--gravity must be an axis (-z, +z, -x, +x, -y, +y), 'vector' or 'none', found '" + text + "'";
  return false;
}

SymbolicGravity symbolicGravityOf(const Eigen::Vector3d& g) {
  SymbolicGravity s;
  int nonzero = 0, axis = 0;
  for (int k = 0; k < 3; ++k)
    if (g[k] != 0.0) {
      ++nonzero;
      axis = k;
    }
  if (nonzero == 0) {
    s.kind = SymbolicGravity::Kind::None;
  } else if (nonzero == 1) {
    s.kind = SymbolicGravity::Kind::Axis;
    s.axis = axis;
    s.sign = g[axis] < 0 ? -1 : +1;
  } else {
    s.kind = SymbolicGravity::Kind::Vector;
  }
  return s;
}

EquationsSystem chainSystem(int n) {
  EquationsSystem s;
  for (int i = 0; i < n; ++i) s.parents.push_back(i - 1);
  s.spring.assign(static_cast<std::size_t>(n), true);
  s.damper.assign(static_cast<std::size_t>(n), true);
  s.prescribed.assign(static_cast<std::size_t>(n), false);
  s.origin = "--links " + std::to_string(n);
  return s;
}

bool parseParentsOption(const std::string& text, std::vector<int>* parents, std::string* error) {
  parents->clear();
  std::size_t start = 0;
  int link = 1;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 4) {
      *error = "--parents: item " + std::to_string(link) + " is '" + item +
               "', expected the parent of link " + std::to_string(link) +
               " as a whole number (0 = the base, k = link k), e.g. --parents 0,1,2,0,4,5";
      return false;
    }
    const int p = std::atoi(item.c_str());
    if (p >= link) {
      *error = "--parents: link " + std::to_string(link) + " has parent " + std::to_string(p) +
               ", which is not an earlier link (0 = the base" +
               (link > 1 ? ", or 1.." + std::to_string(link - 1) : std::string()) + ")";
      return false;
    }
    if (link > kEquationsMaxLinks) {
      *error = "--parents: more than " + std::to_string(kEquationsMaxLinks) + " links";
      return false;
    }
    parents->push_back(p - 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
    ++link;
  }
  return true;
}

EquationsSystem systemFromConfig(const Config& config, const std::string& origin) {
  EquationsSystem s;
  const exodyn::Model& m = config.model;
  for (int i = 0; i < m.nlinks(); ++i) {
    const exodyn::Link& L = m.link(i);
    // A rigid link is a prescribed one with delta = 0.
    const bool prescribed = exodyn::lengthImposed(config.inputs[static_cast<std::size_t>(i)].length_mode);
    s.parents.push_back(m.parent(i));
    s.spring.push_back(L.stiffness != 0.0 && !prescribed);
    s.damper.push_back(L.damping != 0.0 && !prescribed);
    s.prescribed.push_back(prescribed);
  }
  s.names = config.names;
  s.gravity = symbolicGravityOf(m.gravity());
  s.gravity_value = m.gravity();
  s.has_gravity_value = true;
  s.origin = origin;
  return s;
}

std::string printEquations(const EquationsSystem& system, EquationsFormat format, bool latex_fragment) {
  using namespace equations_detail;
  const Equations eq = buildEquations(system);
  switch (format) {
    case EquationsFormat::Text: return writeText(system, eq);
    case EquationsFormat::Latex: return writeTex(system, eq, false, latex_fragment);
    case EquationsFormat::Markdown: return writeTex(system, eq, true, false);
    case EquationsFormat::Sympy: return writeSympy(system, eq);
  }
  return "";
}

}  // namespace exosim
