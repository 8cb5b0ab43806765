// exodyn — everything: #include <exodyn/exodyn.hpp>
#pragma once

#include "exodyn/axial.hpp"
#include "exodyn/coriolis.hpp"
#include "exodyn/data.hpp"
#include "exodyn/dynamics.hpp"
#include "exodyn/energy.hpp"
#include "exodyn/gravity.hpp"
#include "exodyn/inputs.hpp"
#include "exodyn/kinematics.hpp"
#include "exodyn/mass_matrix.hpp"
#include "exodyn/mass_solve.hpp"
#include "exodyn/matrix_form.hpp"
#include "exodyn/model.hpp"
#include "exodyn/rod_jacobian.hpp"
#include "exodyn/rules.hpp"
#include "exodyn/validate.hpp"
#include "exodyn/version.hpp"
