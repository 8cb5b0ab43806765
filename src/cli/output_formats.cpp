#include "output_formats.hpp"
