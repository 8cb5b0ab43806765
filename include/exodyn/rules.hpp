// exodyn — every element rule of docs/model.md, each written once (include/exodyn/rules/):
//   K1 frame.hpp · M1–M9 mass.hpp · C1, C2, V1–V15 velocity.hpp · G1 gravity.hpp · S1, S2 axial.hpp ·
//   D1–D6 (their partial derivatives, the inertial parameters) derivative.hpp
// The library's algorithms and `exosim equations` (on a symbolic scalar) both call these.
#pragma once

#include "exodyn/rules/axial.hpp"
#include "exodyn/rules/derivative.hpp"
#include "exodyn/rules/frame.hpp"
#include "exodyn/rules/gravity.hpp"
#include "exodyn/rules/mass.hpp"
#include "exodyn/rules/velocity.hpp"
