// exosim — the equations of motion in symbols (exosim equations). TODO: being written.
#pragma once
