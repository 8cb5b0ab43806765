// exosim — the equations of motion in symbols (`exosim equations`, docs/equations.md):
// every element of the paper's matrix form (13)–(15) in closed form, computed by the
// library's element rules (include/exodyn/rules/: M1–M9, V1–V15, C2, G1, S1–S2) on a
// symbolic scalar (symbolic.hpp), and printed as text, LaTeX, Markdown or a SymPy script.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "config.hpp"

namespace exosim {

/// The largest system `exosim equations` prints (docs/equations.md, "Command line").
constexpr int kEquationsMaxLinks = 50;

enum class EquationsFormat { Text, Latex, Markdown, Sympy };

/// "text", "latex", "markdown", "sympy"; false for anything else.
bool parseEquationsFormat(const std::string& name, EquationsFormat* format);

/// The gravity vector of the printed equations, in symbols (docs/equations.md, "Gravity").
struct SymbolicGravity {
  enum class Kind {
    None,    ///< no gravity terms (a config with gravity [0, 0, 0])
    Axis,    ///< g = sign · g · e_axis, one symbol g
    Vector,  ///< g = (g_x, g_y, g_z), three symbols
  };
  Kind kind = Kind::Axis;
  int axis = 2;   ///< 0: x, 1: y, 2: z (Kind::Axis)
  int sign = -1;  ///< +1 or −1 (Kind::Axis)
};

/// `--gravity` values: "-z" (the default), "+z" or "z", the same for x and y, "vector",
/// "none". False, with `error` set, for anything else.
bool parseGravityOption(const std::string& text, SymbolicGravity* gravity, std::string* error);

/// A config's gravity vector in symbols: along an axis (one nonzero component), none (all
/// zero), else the three components.
SymbolicGravity symbolicGravityOf(const Eigen::Vector3d& g);

/// What the equations are printed for: the topology and which terms exist.
struct EquationsSystem {
  std::vector<int> parents;         ///< per link (0-based): the parent link, or -1 (the base)
  std::vector<std::string> names;   ///< link names (from a config), or empty
  std::vector<bool> spring;         ///< link has an axial spring k_i (rule S1)
  std::vector<bool> damper;         ///< link has an axial damper c_i (rule S2)
  std::vector<bool> prescribed;     ///< link's length is imposed (docs/simulation.md §2.1)
  SymbolicGravity gravity;
  std::string origin;               ///< what it came from ("--links 3", a config file name)
  Eigen::Vector3d gravity_value = Eigen::Vector3d(0, 0, -9.81);  ///< shown for a config
  bool has_gravity_value = false;   ///< gravity_value is from a config

  int nlinks() const { return static_cast<int>(parents.size()); }
};

/// A chain of n links (link i's parent is i − 1), every link with a spring and a damper,
/// gravity along −z.
EquationsSystem chainSystem(int n);

/// `--parents P`: comma-separated 1-based parents, 0 for the base ("0,1,2,0,4,5"), each an
/// earlier link; at most kEquationsMaxLinks of them. Returns the 0-based parents (−1: the
/// base), or false with `error` set.
bool parseParentsOption(const std::string& text, std::vector<int>* parents, std::string* error);

/// The system of a loaded config: its topology and names, a spring on each link with
/// k ≠ 0, a damper on each with c ≠ 0 (neither on a prescribed link), its gravity direction.
EquationsSystem systemFromConfig(const Config& config, const std::string& origin);

/// The whole output in `format` (docs/equations.md). `latex_fragment`: LaTeX without the
/// document preamble (for \input).
std::string printEquations(const EquationsSystem& system, EquationsFormat format,
                           bool latex_fragment = false);

}  // namespace exosim
