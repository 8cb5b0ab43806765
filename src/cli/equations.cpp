#include "equations.hpp"
