// exodyn — version numbers.
#pragma once

#define EXODYN_VERSION_MAJOR 0
#define EXODYN_VERSION_MINOR 1
#define EXODYN_VERSION_PATCH 0
#define EXODYN_VERSION_STRING "0.1.0"
