// exosim — the trajectory formats of exosim run. TODO: being written.
#pragma once
